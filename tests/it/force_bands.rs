//! The forces' 90 % bands of a prediction, on the bundled model against Theodorsen's
//! exact forces for steady harmonic histories the model never saw, and the lag states'
//! filter that makes a prediction independent of how finely a history is sampled.

use crate::common::bundled;
use aeroelm::aero::flat_plate::Harmonic;
use aeroelm::aero::model::{Prediction, PredictionInput};
use aeroelm::aero::records::{Motion, RecordInput};
use faer::Par;

/// A steady harmonic history of `motion` at `v_r` and `amplitude`, `per_cycle` samples
/// per cycle over three cycles, with the model's prediction for it.
fn predicted(
    motion: Motion,
    v_r: f64,
    amplitude: f64,
    per_cycle: usize,
) -> (RecordInput, Prediction) {
    let rec = Harmonic {
        motion,
        width: 31.0,
        wind_speed: 40.0,
        reduced_velocity: v_r,
        amplitude,
        points_per_cycle: per_cycle,
        cycles: 3,
        phase: 0.4,
    }
    .record();
    let x = Some(rec.displacement.clone());
    let input = PredictionInput {
        wind_speed: 40.0,
        dt: rec.dt,
        heave: if motion == Motion::Heave {
            x.clone()
        } else {
            None
        },
        pitch: if motion == Motion::Pitch { x } else { None },
    };
    let p = bundled().predict(&input, Par::Seq).unwrap();
    (rec, p)
}

/// Between the bundled records (v_r 1.5-17.1 in steps of 0.2; these lie half-way between
/// two) at the reference amplitudes, the band holds Theodorsen's forces at 90 % of the
/// samples or more, and is narrow: under 1 % of the force's RMS (the bundled model's
/// transfer functions are 0.05 % off at the median; a band of 1 % would be a blank
/// cheque). The count of samples inside is the band's own claim, so the test allows
/// what a 90 % band may miss by chance on one model: at least 80 % inside.
#[test]
fn the_bundled_models_force_bands_hold_theodorsens_forces() {
    let m = bundled();
    let (mut inside, mut n) = (0usize, 0usize);
    for motion in Motion::ALL {
        let amplitude = m.domain(motion).reference_amplitude;
        for v_r in [3.1, 6.1, 9.1, 12.1, 14.9] {
            let (rec, p) = predicted(motion, v_r, amplitude, 40);
            let b = p.bands.expect("force bands");
            for (pred, exact, hw) in [
                (&p.cl, rec.cl.unwrap(), b.cl),
                (&p.cm, rec.cm.unwrap(), b.cm),
            ] {
                let rms = (exact.iter().map(|v| v * v).sum::<f64>() / exact.len() as f64).sqrt();
                assert!(
                    hw > 0.0 && hw < 0.01 * rms,
                    "{motion:?} v_r {v_r}: {hw} of {rms}"
                );
                for t in 40..80 {
                    inside += usize::from((pred[t] - exact[t]).abs() <= hw);
                    n += 1;
                }
            }
            assert_eq!(b.lift, b.cl * m.section.lift_scale(40.0));
            assert_eq!(b.moment, b.cm * m.section.moment_scale(40.0));
        }
    }
    let share = inside as f64 / n as f64;
    eprintln!(
        "bundled model: {:.1} % of {n} samples inside the force bands",
        100.0 * share
    );
    assert!(share >= 0.8, "{share}");
}

/// The lag states' filter is exact for a motion cubic between samples, so a harmonic
/// history's forces do not move with its sampling: at 40 samples per cycle and at 400
/// the middle cycle's forces agree to a quarter of the band (measured: 0.19 at worst,
/// heave at v_r 4; the rest is the start's one-sided derivatives, decaying through the
/// first cycle; at 20 samples per cycle it is still 3x the band in the second). With the
/// filter exact for a motion linear between samples, until 2026-12-25, the lag states
/// erred by (K ds)^2 / 12 of the amplitude, 0.2 % at 40 samples per cycle, and the
/// forces by 20x the band.
#[test]
fn a_predictions_forces_do_not_move_with_its_sampling() {
    let m = bundled();
    for motion in Motion::ALL {
        let amplitude = m.domain(motion).reference_amplitude;
        for v_r in [4.0, 13.0] {
            let (_, coarse) = predicted(motion, v_r, amplitude, 40);
            let (_, fine) = predicted(motion, v_r, amplitude, 400);
            let b = coarse.bands.unwrap();
            // Sample t of 40 per cycle is sample 10 t of 400: the same instant.
            for t in 40..80 {
                for (c, f, hw) in [(&coarse.cl, &fine.cl, b.cl), (&coarse.cm, &fine.cm, b.cm)] {
                    let d = (c[t] - f[10 * t]).abs();
                    assert!(d < 0.25 * hw, "{motion:?} v_r {v_r} t {t}: {d:e} of {hw:e}");
                }
            }
        }
    }
}

/// Both motions at once: each motion's band from its own component, combined
/// root-sum-square.
#[test]
fn two_motions_bands_combine_root_sum_square() {
    let m = bundled();
    let h: Vec<f64> = (0..120).map(|i| 0.4 * (0.21 * i as f64).sin()).collect();
    let a: Vec<f64> = (0..120)
        .map(|i| 0.02 * (0.21 * i as f64 + 1.0).sin())
        .collect();
    let at = |heave: Option<&Vec<f64>>, pitch: Option<&Vec<f64>>| {
        let input = PredictionInput {
            wind_speed: 40.0,
            dt: 0.25,
            heave: heave.cloned(),
            pitch: pitch.cloned(),
        };
        m.predict(&input, Par::Seq).unwrap().bands.unwrap()
    };
    let (both, heave, pitch) = (
        at(Some(&h), Some(&a)),
        at(Some(&h), None),
        at(None, Some(&a)),
    );
    for (b, x, y) in [(both.cl, heave.cl, pitch.cl), (both.cm, heave.cm, pitch.cm)] {
        assert!((b - x.hypot(y)).abs() <= 1e-12 * b, "{b} {x} {y}");
        assert!(x > 0.0 && y > 0.0);
    }
}
