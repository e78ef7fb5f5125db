//! Homogeneous hidden features (`training.features`): on a linear section (the flat
//! plate, Theodorsen as the oracle) the derivatives lose less accuracy towards the
//! smallest trained amplitudes than with plain features; the model says what it is and
//! warns where it is weak.

use crate::common::section;
use aeroelm::aero::derivatives::extract;
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::model::{PredictionInput, SectionModel};
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::elm::hidden::Features;
use faer::Par;

/// Median and largest transfer-function error against Theodorsen over v_r 3-13, the
/// derivatives read at the given amplitudes.
fn tf_errors(m: &SectionModel, heave: f64, pitch: f64) -> (f64, f64) {
    let v_r: Vec<f64> = (0..11).map(|i| 3.0 + i as f64).collect();
    let e = extract(m, &v_r, Some(heave), Some(pitch), Control::none()).unwrap();
    let mut all: Vec<f64> = e.table.flat_plate_errors().concat();
    all.sort_by(f64::total_cmp);
    (all[all.len() / 2], all[all.len() - 1])
}

#[test]
fn homogeneous_features_read_small_amplitudes_better_than_plain_ones() {
    // A 1:12 range of amplitudes per motion, as a forced-oscillation campaign has.
    let spec = FlatPlateRecords {
        reduced_velocities: (0..8).map(|i| 2.0 + 2.0 * i as f64).collect(),
        heave_amplitudes: vec![0.1, 0.4, 1.2],
        pitch_amplitudes: [0.5f64, 2.0, 6.0].map(f64::to_radians).to_vec(),
        points_per_cycle: 40,
        cycles: 2,
        ..FlatPlateRecords::default()
    };
    let records = spec.generate().unwrap();
    let trained = |features| {
        let opts = TrainingOptions {
            features,
            ..TrainingOptions::default()
        };
        train(&section(), &records, &opts, Control::none(), Par::Seq).unwrap()
    };
    let (plain, homogeneous) = (trained(Features::Plain), trained(Features::Homogeneous));
    assert_eq!(plain.form.features(), Some(Features::Plain));
    assert_eq!(homogeneous.form.features(), Some(Features::Homogeneous));
    let (small, large) = ((0.1, 0.5f64.to_radians()), (1.2, 6f64.to_radians()));
    let p_small = tf_errors(&plain, small.0, small.1);
    let p_large = tf_errors(&plain, large.0, large.1);
    let h_small = tf_errors(&homogeneous, small.0, small.1);
    let h_large = tf_errors(&homogeneous, large.0, large.1);
    eprintln!(
        "TF error (median, max) plain small {p_small:?} large {p_large:?}; \
         homogeneous small {h_small:?} large {h_large:?}"
    );
    // Measured (seeded, sequential: deterministic): median / max 7.9 / 44 % plain and
    // 6.1 / 21 % homogeneous at the smallest amplitudes, 2.0 / 9.1 and 2.3 / 5.7 % at the
    // largest. On one sampling the gain is in the worst points; over the sampling study's
    // 30 it is also in the median (BENCHMARKS.md, "Homogeneous features"). The bounds
    // leave a quarter to a third of the measured gaps.
    assert!(h_small.1 < 0.6 * p_small.1, "{h_small:?} vs {p_small:?}");
    assert!(h_small.0 < p_small.0, "{h_small:?} vs {p_small:?}");
    assert!(h_large.1 < 0.8 * p_large.1, "{h_large:?} vs {p_large:?}");
    assert!(h_large.0 < 0.03, "{h_large:?}");
    // Forces from time histories carry the features' caveat; plain ones do not.
    let input = PredictionInput {
        wind_speed: 40.0,
        dt: 0.2,
        heave: Some((0..64).map(|i| 0.5 * (i as f64 * 0.3).sin()).collect()),
        pitch: None,
    };
    let warned = |m: &SectionModel| {
        let w = m.predict(&input, Par::Seq).unwrap().warnings;
        w.iter().any(|w| w.contains("homogeneous hidden features"))
    };
    assert!(warned(&homogeneous) && !warned(&plain));
}
