//! The CSV form of a train request: one row per sample, rows of a record contiguous.
//!
//! Header (any order): `record,motion,wind_speed,time,displacement` plus either
//! `lift,moment` or `cl,cm`, optionally `velocity,acceleration`. `time` must advance
//! uniformly within a record (its step is the record's dt). Section and training options
//! come as query parameters (`width`, `air_density`, `neurons`, `regularization`, `seed`,
//! `folds`).

use super::dto::{AutoOr, AutoWord, TrainRequest, TrainingDto};
use super::error::Problem;
use crate::aero::records::{RecordInput, Section};
use std::collections::HashMap;

fn bad(line: usize, detail: impl Into<String>) -> Problem {
    Problem::invalid("", format!("CSV line {line}: {}", detail.into()))
}

fn query_number(q: &HashMap<String, String>, name: &str) -> Result<Option<f64>, Problem> {
    q.get(name)
        .map(|v| {
            v.parse::<f64>().map_err(|_| {
                Problem::invalid(format!("/query/{name}"), format!("{v:?} is not a number"))
            })
        })
        .transpose()
}

fn auto_or<T: std::str::FromStr>(
    q: &HashMap<String, String>,
    name: &str,
) -> Result<Option<AutoOr<T>>, Problem> {
    match q.get(name).map(String::as_str) {
        None => Ok(None),
        Some("auto") => Ok(Some(AutoOr::Word(AutoWord::Auto))),
        Some(v) => v.parse::<T>().map(|x| Some(AutoOr::Value(x))).map_err(|_| {
            Problem::invalid(
                format!("/query/{name}"),
                format!("{v:?} is neither a number nor \"auto\""),
            )
        }),
    }
}

/// Parses a CSV train body with its query parameters.
pub fn parse(text: &str, query: &HashMap<String, String>) -> Result<TrainRequest, Problem> {
    let width = query_number(query, "width")?
        .ok_or_else(|| Problem::invalid("/query/width", "required for CSV bodies"))?;
    let air_density = query_number(query, "air_density")?
        .ok_or_else(|| Problem::invalid("/query/air_density", "required for CSV bodies"))?;
    let parse_int = |name: &str| -> Result<Option<u64>, Problem> {
        query
            .get(name)
            .map(|v| {
                v.parse::<u64>().map_err(|_| {
                    Problem::invalid(
                        format!("/query/{name}"),
                        format!("{v:?} is not an integer >= 0"),
                    )
                })
            })
            .transpose()
    };
    let training = TrainingDto {
        neurons: auto_or::<usize>(query, "neurons")?,
        regularization: auto_or::<f64>(query, "regularization")?,
        seed: parse_int("seed")?,
        folds: parse_int("folds")?.map(|f| f as usize),
        ..TrainingDto::default()
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad(1, "empty body: expected a header line"))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| cols.iter().position(|c| *c == name);
    let need =
        |name: &str| find(name).ok_or_else(|| bad(1, format!("header lacks the column {name:?}")));
    let (c_rec, c_mot, c_u, c_t, c_x) = (
        need("record")?,
        need("motion")?,
        need("wind_speed")?,
        need("time")?,
        need("displacement")?,
    );
    let forces = match (find("lift"), find("moment"), find("cl"), find("cm")) {
        (Some(l), Some(m), None, None) => (l, m, true),
        (None, None, Some(l), Some(m)) => (l, m, false),
        _ => return Err(bad(1, "header needs either lift,moment or cl,cm")),
    };
    let (c_v, c_a) = (find("velocity"), find("acceleration"));
    struct Acc {
        name: String,
        motion: String,
        u: f64,
        t: Vec<f64>,
        rec: RecordInput,
    }
    let mut out: Vec<Acc> = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != cols.len() {
            return Err(bad(
                n,
                format!("has {} fields, the header {}", f.len(), cols.len()),
            ));
        }
        let num = |c: usize| -> Result<f64, Problem> {
            f[c].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(n, format!("{}: {:?} is not a finite number", cols[c], f[c])))
        };
        let name = f[c_rec].to_string();
        if out.last().is_none_or(|a| a.name != name) {
            if out.iter().any(|a| a.name == name) {
                return Err(bad(
                    n,
                    format!(
                        "record {name:?} resumes after other rows: rows of a record must be contiguous"
                    ),
                ));
            }
            let u = num(c_u)?;
            out.push(Acc {
                name: name.clone(),
                motion: f[c_mot].to_string(),
                u,
                t: Vec::new(),
                rec: RecordInput {
                    motion: f[c_mot].to_string(),
                    wind_speed: u,
                    velocity: c_v.map(|_| Vec::new()),
                    acceleration: c_a.map(|_| Vec::new()),
                    ..RecordInput::default()
                },
            });
        }
        let acc = out.last_mut().expect("just pushed");
        if f[c_mot] != acc.motion || num(c_u)? != acc.u {
            return Err(bad(
                n,
                format!("motion and wind_speed must be constant within record {name:?}"),
            ));
        }
        acc.t.push(num(c_t)?);
        acc.rec.displacement.push(num(c_x)?);
        if let (Some(c), Some(v)) = (c_v, acc.rec.velocity.as_mut()) {
            v.push(num(c)?);
        }
        if let (Some(c), Some(v)) = (c_a, acc.rec.acceleration.as_mut()) {
            v.push(num(c)?);
        }
        let (l, m) = (num(forces.0)?, num(forces.1)?);
        let (lv, mv) = if forces.2 {
            (&mut acc.rec.lift, &mut acc.rec.moment)
        } else {
            (&mut acc.rec.cl, &mut acc.rec.cm)
        };
        lv.get_or_insert_with(Vec::new).push(l);
        mv.get_or_insert_with(Vec::new).push(m);
    }
    let mut records = Vec::with_capacity(out.len());
    for (k, a) in out.into_iter().enumerate() {
        let mut rec = a.rec;
        if a.t.len() >= 2 {
            let dt = (a.t[a.t.len() - 1] - a.t[0]) / (a.t.len() - 1) as f64;
            let uniform =
                a.t.windows(2)
                    .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt.abs().max(f64::MIN_POSITIVE));
            if !uniform || dt <= 0.0 {
                return Err(Problem::invalid(
                    format!("/records/{k}/dt"),
                    format!("time of record {:?} must advance in equal steps", a.name),
                ));
            }
            rec.dt = dt;
        }
        records.push(rec);
    }
    Ok(TrainRequest {
        section: Section {
            width,
            air_density,
            description: None,
        },
        records,
        training,
    })
}
