//! How the force bands of `/models/{id}/predict` hold: trains a model on each case of the
//! sampling study's seeded family (`aeroelm::aero::study`, default training) and predicts
//! the forces of steady harmonic heave and pitch histories at 12 reduced velocities
//! spread over the case's trained range (none of them a record's, but by chance) and at
//! its lowest, reference and highest trained amplitude, against Theodorsen's exact
//! forces (the oracle the records came from, without their noise). Per case: the share
//! of samples (the history's middle cycle of three, both coefficients) whose oracle lies
//! inside the band, and the median half-width over the median error; over the family
//! the distribution of both, and the coverage by amplitude and by place in the range.
//! Figures go to BENCHMARKS.md.
//!
//! `cargo run --release --example force_band_study` with, optionally, `STUDY_CASES` (30),
//! `STUDY_SEED` (2026) and `STUDY_NOISE` (0).
use aeroelm::aero::flat_plate::Harmonic;
use aeroelm::aero::model::{PredictionInput, SectionModel};
use aeroelm::aero::records::Motion;
use aeroelm::aero::study::{self, StudyCase, median_p90, range_position};
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use faer::Par;
use rayon::prelude::*;

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The study records' wind speed (m/s).
const WIND_SPEED: f64 = 40.0;

/// One sample's error and half-width, with where it was taken: the amplitude level
/// (0 lowest, 1 reference, 2 highest) and the range position of its reduced velocity.
struct Sample {
    error: f64,
    half_width: f64,
    level: usize,
    outer: bool,
}

fn samples(model: &SectionModel, case: &StudyCase) -> Vec<Sample> {
    let b = study::study_section().width;
    let range = case.range();
    let mut out = Vec::new();
    for motion in Motion::ALL {
        let d = model.domain(motion);
        let levels = [d.amplitude[0], d.reference_amplitude, d.amplitude[1]];
        for i in 0..12 {
            let v_r = range[0] + (range[1] - range[0]) * (i as f64 + 0.5) / 12.0;
            for (level, &amplitude) in levels.iter().enumerate() {
                let n = 40;
                let rec = Harmonic {
                    motion,
                    width: b,
                    wind_speed: WIND_SPEED,
                    reduced_velocity: v_r,
                    amplitude,
                    points_per_cycle: n,
                    cycles: 3,
                    phase: 0.3,
                }
                .record();
                let history = Some(rec.displacement.clone());
                let input = PredictionInput {
                    wind_speed: WIND_SPEED,
                    dt: rec.dt,
                    heave: (motion == Motion::Heave).then(|| history.clone()).flatten(),
                    pitch: (motion == Motion::Pitch).then_some(history).flatten(),
                };
                let p = model.predict(&input, Par::Seq).expect("prediction");
                let bands = p.bands.expect("force bands");
                let oracle = [rec.cl.expect("C_L"), rec.cm.expect("C_M")];
                for (k, (pred, hw)) in [(&p.cl, bands.cl), (&p.cm, bands.cm)]
                    .into_iter()
                    .enumerate()
                {
                    for t in n..2 * n {
                        out.push(Sample {
                            error: (pred[t] - oracle[k][t]).abs(),
                            half_width: hw,
                            level,
                            outer: range_position(v_r, range) > 0.7,
                        });
                    }
                }
            }
        }
    }
    out
}

fn share_inside<'a>(s: impl Iterator<Item = &'a Sample>) -> f64 {
    let (mut inside, mut n) = (0usize, 0usize);
    for x in s {
        inside += usize::from(x.error <= x.half_width);
        n += 1;
    }
    inside as f64 / n.max(1) as f64
}

fn main() {
    let (cases, seed, noise) = (
        env("STUDY_CASES", 30),
        env("STUDY_SEED", 2026u64),
        env("STUDY_NOISE", 0.0),
    );
    let family: Vec<StudyCase> = (study::family(cases, seed).into_iter())
        .map(|c| c.with_noise(noise))
        .collect();
    let options = TrainingOptions::default();
    let section = study::study_section();
    let per_case: Vec<Vec<Sample>> = family
        .par_iter()
        .map(|case| {
            let model = train(
                &section,
                &case.records(),
                &options,
                Control::none(),
                Par::Seq,
            )
            .expect("study training");
            samples(&model, case)
        })
        .collect();
    let mut coverage = Vec::new();
    let mut ratio = Vec::new();
    for (case, s) in family.iter().zip(&per_case) {
        let e: Vec<f64> = s.iter().map(|x| x.error).collect();
        let h: Vec<f64> = s.iter().map(|x| x.half_width).collect();
        let (c, r) = (
            share_inside(s.iter()),
            median_p90(&h)[0] / median_p90(&e)[0],
        );
        println!(
            "case {:2}: {:2} v_r, {} x {} amplitudes: inside {:5.1} %, half-width {:5.2}x the median error",
            case.index,
            case.reduced_velocities.len(),
            case.heave_amplitudes.len(),
            case.pitch_amplitudes.len(),
            100.0 * c,
            r
        );
        coverage.push(c);
        ratio.push(r);
    }
    let all: Vec<&Sample> = per_case.iter().flatten().collect();
    let lowest = coverage.iter().copied().fold(f64::INFINITY, f64::min);
    let [rm, r90] = median_p90(&ratio);
    println!(
        "seed {seed}, noise {noise}: inside median {:.1} %, lowest {:.1} %, mean {:.1} %; \
         width median {rm:.2}x, P90 {r90:.2}x",
        100.0 * median_p90(&coverage)[0],
        100.0 * lowest,
        100.0 * coverage.iter().sum::<f64>() / coverage.len() as f64,
    );
    for (level, name) in ["lowest", "reference", "highest"].iter().enumerate() {
        let at = all.iter().copied().filter(|s| s.level == level);
        println!(
            "  at the {name} amplitude: inside {:.1} %",
            100.0 * share_inside(at)
        );
    }
    for (outer, name) in [(false, "inner 70 %"), (true, "outer 30 %")] {
        let at = all.iter().copied().filter(|s| s.outer == outer);
        println!(
            "  {name} of the range: inside {:.1} %",
            100.0 * share_inside(at)
        );
    }
}
