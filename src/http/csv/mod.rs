//! The CSV edge: train bodies in (through the `csv` crate: quoting, header-named
//! columns, errors with line and column), derivative tables out (`tables`).
//!
//! Train body header (any order): `record,motion,wind_speed,time` plus either
//! `lift,moment` or `cl,cm`, and the motion columns: `displacement` (optionally
//! `velocity,acceleration`) for single-motion records (`heave`, `pitch`), `heave,pitch`
//! (optionally `heave_velocity,heave_acceleration,pitch_velocity,pitch_acceleration`) for
//! `coupled` ones; a row reads the motion columns of its record's kind only (the others
//! may be empty). One row per sample, the rows of a record contiguous; `time` advances
//! uniformly within a record (its step is the record's dt). Section and training options
//! come as query parameters ([`CsvQuery`], `query.rs`); unknown parameters are refused, as
//! unknown JSON fields are.

use super::dto::{RecordDto, TrainRequest};
use super::error::Problem;

mod query;
mod tables;

pub use query::CsvQuery;
pub use tables::{amplitude_tables, table};

fn bad(line: u64, detail: impl std::fmt::Display) -> Problem {
    Problem::invalid("", format!("CSV line {line}: {detail}"))
}

/// The columns of a train body, by position.
struct Columns {
    record: usize,
    motion: usize,
    wind_speed: usize,
    time: usize,
    /// Single-motion records: displacement, velocity, acceleration.
    single: [Option<usize>; 3],
    /// Coupled records: heave, its velocity, acceleration; pitch, its velocity, acceleration.
    coupled: [Option<usize>; 6],
    /// (lift or cl, moment or cm, true for lift/moment).
    forces: (usize, usize, bool),
}

impl Columns {
    fn of(header: &csv::StringRecord) -> Result<Self, Problem> {
        let find = |name: &str| header.iter().position(|c| c == name);
        let need = |name: &str| {
            find(name).ok_or_else(|| bad(1, format!("header lacks the column {name:?}")))
        };
        let forces = match (find("lift"), find("moment"), find("cl"), find("cm")) {
            (Some(l), Some(m), None, None) => (l, m, true),
            (None, None, Some(l), Some(m)) => (l, m, false),
            _ => return Err(bad(1, "header needs either lift,moment or cl,cm")),
        };
        let single = ["displacement", "velocity", "acceleration"].map(find);
        let coupled = [
            "heave",
            "heave_velocity",
            "heave_acceleration",
            "pitch",
            "pitch_velocity",
            "pitch_acceleration",
        ]
        .map(find);
        if single[0].is_none() && (coupled[0].is_none() || coupled[3].is_none()) {
            return Err(bad(
                1,
                "header lacks the motion: a \"displacement\" column, or \"heave\" and \"pitch\" columns for coupled records",
            ));
        }
        Ok(Self {
            record: need("record")?,
            motion: need("motion")?,
            wind_speed: need("wind_speed")?,
            time: need("time")?,
            single,
            coupled,
            forces,
        })
    }
}

/// One record being collected.
struct Pending {
    name: String,
    time: Vec<f64>,
    rec: RecordDto,
}

/// Parses a CSV train body with its query parameters.
pub fn parse(body: &[u8], query: &CsvQuery) -> Result<TrainRequest, Problem> {
    let (section, training) = (query.section()?, query.training()?);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(body);
    let header = reader.headers().map_err(|e| bad(1, e))?.clone();
    if header.iter().all(str::is_empty) {
        return Err(bad(1, "empty body: expected a header line"));
    }
    let cols = Columns::of(&header)?;
    let mut out: Vec<Pending> = Vec::new();
    let mut row = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut row) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e.position().map_or(0, csv::Position::line);
                return Err(match e.kind() {
                    csv::ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => bad(line, format!("has {len} fields, the header {expected_len}")),
                    _ => bad(line, e),
                });
            }
        }
        let line = row.position().map_or(0, csv::Position::line);
        let num = |c: usize| -> Result<f64, Problem> {
            row[c]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        line,
                        format!(
                            "column {} ({}): {:?} is not a finite number",
                            c + 1,
                            &header[c],
                            &row[c]
                        ),
                    )
                })
        };
        let name = &row[cols.record];
        let (motion, u) = (&row[cols.motion], num(cols.wind_speed)?);
        if out.last().is_none_or(|p| p.name != name) {
            if out.iter().any(|p| p.name == name) {
                return Err(bad(
                    line,
                    format!(
                        "record {name:?} resumes after other rows: rows of a record must be contiguous"
                    ),
                ));
            }
            out.push(Pending {
                name: name.to_string(),
                time: Vec::new(),
                rec: RecordDto {
                    motion: motion.to_string(),
                    wind_speed: u,
                    dt: 0.0,
                    displacement: None,
                    velocity: None,
                    acceleration: None,
                    heave: None,
                    heave_velocity: None,
                    heave_acceleration: None,
                    pitch: None,
                    pitch_velocity: None,
                    pitch_acceleration: None,
                    lift: None,
                    moment: None,
                    cl: None,
                    cm: None,
                    frequency: None,
                },
            });
        }
        let p = out.last_mut().expect("just pushed");
        if motion != p.rec.motion || u != p.rec.wind_speed {
            return Err(bad(
                line,
                format!("motion and wind_speed must be constant within record {name:?}"),
            ));
        }
        p.time.push(num(cols.time)?);
        let r = &mut p.rec;
        let (columns, histories): (&[Option<usize>], Vec<&mut Option<Vec<f64>>>) = if motion
            == "coupled"
        {
            if cols.coupled[0].is_none() || cols.coupled[3].is_none() {
                return Err(bad(
                    line,
                    format!("record {name:?} is coupled: the header needs heave and pitch columns"),
                ));
            }
            let h = [
                &mut r.heave,
                &mut r.heave_velocity,
                &mut r.heave_acceleration,
            ];
            let a = [
                &mut r.pitch,
                &mut r.pitch_velocity,
                &mut r.pitch_acceleration,
            ];
            (&cols.coupled, h.into_iter().chain(a).collect())
        } else {
            if cols.single[0].is_none() {
                return Err(bad(
                    line,
                    format!(
                        "record {name:?} has one motion: the header needs a displacement column"
                    ),
                ));
            }
            let x = [&mut r.displacement, &mut r.velocity, &mut r.acceleration];
            (&cols.single, x.into_iter().collect())
        };
        for (c, v) in columns.iter().zip(histories) {
            if let Some(c) = c {
                v.get_or_insert_with(Vec::new).push(num(*c)?);
            }
        }
        let (l, m, dimensional) = cols.forces;
        let (l, m) = (num(l)?, num(m)?);
        let (lv, mv) = if dimensional {
            (&mut p.rec.lift, &mut p.rec.moment)
        } else {
            (&mut p.rec.cl, &mut p.rec.cm)
        };
        lv.get_or_insert_with(Vec::new).push(l);
        mv.get_or_insert_with(Vec::new).push(m);
    }
    let mut records = Vec::with_capacity(out.len());
    for (k, p) in out.into_iter().enumerate() {
        let mut rec = p.rec;
        rec.dt = uniform_step(&p.time).ok_or_else(|| {
            Problem::invalid(
                format!("/records/{k}/dt"),
                format!("time of record {:?} must advance in equal steps", p.name),
            )
        })?;
        records.push(rec);
    }
    Ok(TrainRequest {
        section,
        records,
        training,
    })
}

/// The common step of uniformly advancing times (one sample: 0, left to validation).
fn uniform_step(t: &[f64]) -> Option<f64> {
    if t.len() < 2 {
        return Some(0.0);
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let uniform = t
        .windows(2)
        .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt.abs().max(f64::MIN_POSITIVE));
    (uniform && dt > 0.0).then_some(dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::dto::{AutoOr, AutoWord};

    fn query() -> CsvQuery {
        CsvQuery::parse(Some("width=31&air_density=1.2&neurons=auto&seed=3")).unwrap()
    }

    fn body(rows: &[&str]) -> Vec<u8> {
        let mut s = String::from("record,motion,wind_speed,time,displacement,cl,cm\n");
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s.into_bytes()
    }

    #[test]
    fn quoted_fields_and_columns_in_any_order() {
        let text = "time,\"cm\",cl,displacement,wind_speed,motion,record\n\
                    0,0.5,0.1,0.0,40,heave,\"run 1, heave\"\n\
                    0.1,0.6,0.2,0.1,40,heave,\"run 1, heave\"\n\
                    \n\
                    0.2,0.7,0.3,0.2,40,heave,\"run 1, heave\"\n";
        let req = parse(text.as_bytes(), &query()).unwrap();
        assert_eq!(req.records.len(), 1);
        let r = &req.records[0];
        assert_eq!(r.displacement.as_deref(), Some(&[0.0, 0.1, 0.2][..]));
        assert_eq!(r.cm.as_deref(), Some(&[0.5, 0.6, 0.7][..]));
        assert!((r.dt - 0.1).abs() < 1e-12);
        assert_eq!(req.training.seed, Some(3));
        assert!(matches!(
            req.training.neurons,
            Some(AutoOr::Word(AutoWord::Auto))
        ));
    }

    #[test]
    fn errors_give_line_and_column() {
        let bad = body(&["r1,heave,40,0,0,0,0", "r1,heave,40,0.1,abc,0,0"]);
        let p = parse(&bad, &query()).unwrap_err();
        assert!(
            p.detail.contains("CSV line 3") && p.detail.contains("column 5 (displacement)"),
            "{}",
            p.detail
        );
        let short = body(&["r1,heave,40,0,0,0"]);
        let p = parse(&short, &query()).unwrap_err();
        assert!(
            p.detail
                .starts_with("CSV line 2: has 6 fields, the header 7"),
            "{}",
            p.detail
        );
        let p = CsvQuery::parse(Some("width=31&colour=red")).unwrap_err();
        assert_eq!(p.errors[0].pointer, "/query/colour");
        let p = CsvQuery::parse(Some("width=wide")).unwrap_err();
        assert_eq!(p.errors[0].pointer, "/query/width");
    }
}
