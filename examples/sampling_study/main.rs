//! The sampling study of issue 11: trains a model on each case of the seeded family
//! (`aeroelm::aero::study`) and reports, for ensembles of the first 1, 2, 4, ... members,
//! the transfer-function errors against Theodorsen, the derivative bands' coverage and
//! width, the flutter errors and interval coverage on the three study structures
//! (frequency domain for every size; time domain for the full ensemble), and the static
//! divergence speed's error and interval coverage against Theodorsen's reading at the
//! same reduced velocity; and the same for the Great Belt full bridge (12 modes, the
//! model on the whole girder; frequency domain). Figures go to BENCHMARKS.md.
//!
//! `cargo run --release --example sampling_study` with, optionally, `STUDY_CASES` (30),
//! `STUDY_SEED` (2026), `STUDY_NOISE` (`0,0.01,0.05`), `STUDY_ENSEMBLE` (the default),
//! `STUDY_TOLERANCE` (the selection rule's), `STUDY_FOLDS` (the selection's folds, default
//! 5), `STUDY_CRITERION` (the selection's: `forces`, `derivatives` or `both`, the
//! default), `STUDY_HOMOGENEOUS` (1: homogeneous hidden features instead of the default plain ones),
//! `STUDY_LAG_POLES` (comma-separated poles of lag-state inputs, empty for none; default the
//! training's), `STUDY_TIME_DOMAIN` (1; 0 skips it), `STUDY_PAPER` (1: the paper's sampling alone),
//! `STUDY_ONLY` (comma-separated case indices: those cases alone), `STUDY_TRAINING_SEED`
//! (the training's seed, default the training's 0; the family's own seed is `STUDY_SEED`),
//! `STUDY_CACHE` (a folder for the trained models), `STUDY_MODE_START` (0: the time
//! domain's runs from pitch alone instead of in the frequency-domain flutter mode, as the
//! flutter route starts them).
use aeroelm::aero::derivatives::{DerivativeTable, extract};
use aeroelm::aero::model::SectionModel;
use aeroelm::aero::study::{self, StudyCase};
use aeroelm::aero::training::{DEFAULT_LAG_POLES, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::interval::{divergence_with_interval, intervals};
use aeroelm::dynamics::multimode::section_divergence;
use aeroelm::dynamics::search::{
    DEFLECTION_WARNING, SearchOptions, start_in_flutter_mode, time_domain_search,
};
use aeroelm::elm::hidden::Features;
use aeroelm::elm::probe::Criterion;
use aeroelm::store::StoredModel;
use aeroelm::store::record::{decode, encode};
use faer::Par;
use rayon::prelude::*;
use report::{Scores, pct, report};

mod bridge;
mod report;

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn truncated(model: &SectionModel, members: usize) -> SectionModel {
    let mut m = model.clone();
    for n in m.form.networks_mut() {
        n.members.truncate(members);
    }
    m
}

fn band_scores(model: &SectionModel, grid: &[f64], range: [f64; 2]) -> (f64, f64, [[usize; 2]; 2]) {
    let ex = extract(model, grid, None, None, Control::none()).expect("extraction");
    let oracle = DerivativeTable::flat_plate(grid).expect("oracle");
    let Some(b) = ex.bands else {
        return (f64::NAN, f64::NAN, [[0; 2]; 2]);
    };
    let points = study::band_points(&ex.table, &b, &oracle);
    let [coverage, ratio] = study::band_coverage(&points);
    let mut outside = [[0; 2]; 2];
    for p in points {
        let outer = usize::from(study::range_position(p.reduced_velocity, range) >= 0.8);
        outside[outer][0] += usize::from(!p.inside);
        outside[outer][1] += 1;
    }
    (coverage, ratio, outside)
}

/// Trains the case's model, or reads it from `STUDY_CACHE` (a folder) when a previous run
/// trained it with the same seed, noise and options: evaluation changes (flutter, bands'
/// scoring) can then be re-measured without the half hour of training. The cache knows
/// nothing of code changes to the training itself; empty the folder after one.
fn trained(case: &StudyCase, options: &TrainingOptions, seed: u64) -> SectionModel {
    let section = study::study_section();
    let fit = || {
        train(
            &section,
            &case.records(),
            options,
            Control::none(),
            Par::Seq,
        )
        .expect("study training")
    };
    let Ok(dir) = std::env::var("STUDY_CACHE") else {
        return fit();
    };
    // The paper's sampling is case 0 of its own one-case family: its own name.
    let family = if env("STUDY_PAPER", 0) == 1 {
        "paper"
    } else {
        "case"
    };
    let file = std::path::Path::new(&dir).join(format!(
        "{family}-{seed}-{}-{}-e{}-t{:?}-k{}-{:?}-{:?}{}{}.aeroelm",
        case.index,
        case.noise,
        options.ensemble,
        options.tolerance,
        options.folds,
        options.features,
        options.criterion,
        (options.lag_poles.clone())
            .unwrap_or_else(|| DEFAULT_LAG_POLES.to_vec())
            .iter()
            .map(|p| format!("-lag{p}"))
            .collect::<String>(),
        // The default seed's files keep their names from before the option.
        match options.seed {
            0 => String::new(),
            s => format!("-s{s}"),
        }
    ));
    if let Ok(bytes) = std::fs::read(&file) {
        return decode(&bytes).expect("cached study model").model;
    }
    let model = fit();
    let stored = StoredModel {
        id: "study".into(),
        version: 1,
        created_at: String::new(),
        model,
    };
    std::fs::create_dir_all(&dir).expect("STUDY_CACHE folder");
    std::fs::write(&file, encode(&stored).expect("encoding")).expect("cache write");
    stored.model
}

fn run(case: &StudyCase, options: &TrainingOptions, seed: u64, time_domain: bool) -> Vec<Scores> {
    let section = study::study_section();
    let full = trained(case, options, seed);
    let grid = study::evaluation_grid(case.range());
    let flutter_grid: Vec<f64> = {
        let [lo, hi] = case.range();
        (0..=80).map(|i| lo + (hi - lo) * i as f64 / 80.0).collect()
    };
    let oracle_table = DerivativeTable::flat_plate(&flutter_grid).expect("oracle");
    let great_belt = bridge::great_belt();
    let bridge_oracle = bridge::bridge_flutter(&great_belt, &oracle_table, None, &section)
        .expect("the plate flutters on the bridge");
    let mut sizes: Vec<usize> = (0..6)
        .map(|p| 1 << p)
        .filter(|&k| k < options.ensemble)
        .collect();
    sizes.push(options.ensemble);
    sizes
        .iter()
        .map(|&size| {
            let model = truncated(&full, size);
            let mut s = Scores {
                seconds: full.training_seconds,
                choice: (full.form.networks().iter())
                    .flat_map(|(_, m)| m.selection.iter().flat_map(|r| &r.targets))
                    .map(|t| format!("{}/{:.0e}", t.neurons, t.regularization))
                    .collect::<Vec<_>>()
                    .join(" "),
                ..Scores::default()
            };
            s.tf = study::score(&model, &grid).expect("extraction").1;
            s.tf_at_extremes = [0, 1].map(|end| {
                let (h, a) = (model.heave.amplitude[end], model.pitch.amplitude[end]);
                let ex = extract(&model, &grid, Some(h), Some(a), Control::none());
                study::tf_error(&ex.expect("extraction").table)
            });
            (s.coverage, s.width_ratio, s.outside) = band_scores(&model, &grid, case.range());
            let ex =
                extract(&model, &flutter_grid, None, None, Control::none()).expect("extraction");
            let (uo, fo) = (bridge_oracle.wind_speed, bridge_oracle.frequency);
            let gb = bridge::bridge_flutter(&great_belt, &ex.table, ex.bands.as_ref(), &section);
            let position =
                |u: f64, f: f64| study::range_position(u / (f * section.width), case.range());
            s.bridge_position
                .extend(gb.as_ref().map(|p| position(p.wind_speed, p.frequency)));
            s.bridge.push(gb.as_ref().map_or([f64::NAN; 2], |p| {
                [p.wind_speed / uo - 1.0, p.frequency / fo - 1.0]
            }));
            if ex.bands.is_some() {
                s.bridge_other_mode
                    .extend(gb.as_ref().map(|p| p.other_mode));
                s.bridge_interval.push(match gb.and_then(|p| p.interval) {
                    Some([lo, hi]) => (lo <= uo && uo <= hi, 0.5 * (hi - lo) / uo),
                    None => (false, f64::INFINITY),
                });
            }
            for st in study::structures() {
                let modal = st.modal("structure").expect("structure");
                let o = frequency_domain(&oracle_table, &section, &modal, None).expect("oracle");
                let (uo, fo) = (o.critical_wind_speed.unwrap(), o.flutter_frequency.unwrap());
                let rel = |a: Option<f64>, b: f64| a.map_or(f64::NAN, |a| a / b - 1.0);
                let mut m = frequency_domain(&ex.table, &section, &modal, None).expect("flutter");
                let fd_point = m.point();
                let judge = |r: &mut aeroelm::dynamics::frequency::FlutterResult| {
                    let iv = ex.bands.as_ref().and_then(|b| {
                        intervals(&ex.table, b, &section, &modal, None, fd_point, r)
                            .expect("interval")
                    });
                    iv.map_or((false, f64::NAN), |iv| {
                        let [lo, hi] = iv.critical_wind_speed;
                        (lo <= uo && uo <= hi, 0.5 * (hi - lo) / uo)
                    })
                };
                s.fd.push([rel(m.critical_wind_speed, uo), rel(m.flutter_frequency, fo)]);
                s.fd_position.extend(m.point().map(|(u, f)| position(u, f)));
                // U_div against the oracle's reading at the same (the grid's largest) v_r.
                let od = section_divergence(&oracle_table, &section, &modal, None).expect("oracle");
                let (d, iv) = divergence_with_interval(
                    &ex.table,
                    ex.bands.as_ref(),
                    &section,
                    &modal,
                    None,
                    &mut Vec::new(),
                )
                .expect("divergence");
                if let Some(od) = od.map(|d| d.wind_speed) {
                    s.divergence.push(rel(d.map(|d| d.wind_speed), od));
                    if ex.bands.is_some() {
                        s.divergence_interval.push(
                            iv.map_or((false, f64::INFINITY), |[lo, hi]| {
                                (lo <= od && od <= hi, 0.5 * (hi - lo) / od)
                            }),
                        );
                    }
                }
                s.fd_interval.push(judge(&mut m));
                if time_domain && size == options.ensemble {
                    let mut search = SearchOptions::default();
                    if std::env::var("STUDY_MODE_START").as_deref() != Ok("0") {
                        start_in_flutter_mode(&mut search, &m, &ex.table, &section, &modal)
                            .expect("flutter mode");
                    }
                    let mut t =
                        time_domain_search(&model, &modal, &search, Control::none(), Par::Seq)
                            .expect("time domain");
                    s.td.push([rel(t.critical_wind_speed, uo), rel(t.flutter_frequency, fo)]);
                    s.td_vs_fd_f
                        .push(match (t.flutter_frequency, m.flutter_frequency) {
                            (Some(a), Some(b)) => a / b - 1.0,
                            _ => f64::NAN,
                        });
                    s.td_interval.push(judge(&mut t));
                    (s.td_deflected)
                        .push(t.warnings.iter().any(|w| w.starts_with(DEFLECTION_WARNING)));
                }
            }
            s
        })
        .collect()
}

fn main() {
    let cases: usize = env("STUDY_CASES", 30);
    let seed: u64 = env("STUDY_SEED", 2026);
    let noise: String = env("STUDY_NOISE", "0,0.01,0.05".to_string());
    let time_domain = env("STUDY_TIME_DOMAIN", 1) == 1;
    let mut options = TrainingOptions::default();
    options.ensemble = env("STUDY_ENSEMBLE", options.ensemble);
    options.seed = env("STUDY_TRAINING_SEED", options.seed);
    options.folds = env("STUDY_FOLDS", options.folds);
    options.criterion = match env("STUDY_CRITERION", "both".to_string()).as_str() {
        "forces" => Criterion::Mse,
        "derivatives" => Criterion::Probe,
        _ => Criterion::Sum,
    };
    if env("STUDY_HOMOGENEOUS", 0) == 1 {
        options.features = Features::Homogeneous;
    }
    if let Ok(poles) = std::env::var("STUDY_LAG_POLES") {
        let poles = (poles.split(',').filter(|p| !p.trim().is_empty()))
            .map(|p| p.trim().parse().expect("STUDY_LAG_POLES"));
        options.lag_poles = Some(poles.collect());
    }
    options.tolerance = std::env::var("STUDY_TOLERANCE")
        .ok()
        .map(|v| v.parse().expect("STUDY_TOLERANCE"));
    let mut family = if env("STUDY_PAPER", 0) == 1 {
        vec![study::paper_sampling()]
    } else {
        study::family(cases, seed)
    };
    if let Ok(only) = std::env::var("STUDY_ONLY") {
        let keep: Vec<usize> = (only.split(','))
            .map(|i| i.parse().expect("STUDY_ONLY"))
            .collect();
        family.retain(|c| keep.contains(&c.index));
    }
    for level in noise
        .split(',')
        .map(|s| s.parse::<f64>().expect("STUDY_NOISE"))
    {
        let set: Vec<StudyCase> = family.iter().map(|c| c.with_noise(level)).collect();
        let scores: Vec<Vec<Scores>> = set
            .par_iter()
            .map(|c| run(c, &options, seed, time_domain))
            .collect();
        for (c, per_size) in set.iter().zip(&scores) {
            let s = per_size.last().expect("one size");
            println!(
                "case {:2} v_r {:2} [{:.2}, {:.2}] amps {}/{} N_tp {:3} N_c {:2} rows {:6}: TF {} \
                 bands {:.0} % x{:.1} FD U {:+.2?} % (interval holds {:?}) TD U {:+.2?} % \
                 TD-FD f {:+.2?} % bridge U {:+.2?} % (holds {:?}) positions FD {:.2?} bridge {:.2?} ({:.1} s; {})",
                c.index,
                c.reduced_velocities.len(),
                c.range()[0],
                c.range()[1],
                c.heave_amplitudes.len(),
                c.pitch_amplitudes.len(),
                c.points_per_cycle,
                c.cycles,
                c.rows()[0],
                pct(s.tf),
                100.0 * s.coverage,
                s.width_ratio,
                s.fd.iter().map(|e| 100.0 * e[0]).collect::<Vec<_>>(),
                s.fd_interval.iter().map(|i| i.0).collect::<Vec<_>>(),
                s.td.iter().map(|e| 100.0 * e[0]).collect::<Vec<_>>(),
                s.td_vs_fd_f.iter().map(|e| 100.0 * e).collect::<Vec<_>>(),
                s.bridge.iter().map(|e| 100.0 * e[0]).collect::<Vec<_>>(),
                s.bridge_interval.iter().map(|i| i.0).collect::<Vec<_>>(),
                s.fd_position,
                s.bridge_position,
                s.seconds,
                s.choice
            );
        }
        let sizes = scores[0].len();
        for k in 0..sizes {
            let members = if k + 1 == sizes {
                options.ensemble
            } else {
                1 << k
            };
            let at: Vec<&Scores> = scores.iter().map(|v| &v[k]).collect();
            report(
                &format!(
                    "noise {:.0} %, {} cases, ensemble {members}",
                    100.0 * level,
                    set.len()
                ),
                &at,
            );
        }
        println!(
            "training: median {:.1} s",
            study::median_p90(&scores.iter().map(|s| s[0].seconds).collect::<Vec<_>>())[0]
        );
    }
}
