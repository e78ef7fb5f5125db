//! Section models against the flat-plate oracles (Theodorsen, Wagner): the bundled
//! default model (trained with default selection on the default data set) and a small
//! model trained here.

use crate::common::bundled;

use aeroelm::aero::derivatives::{extract, extract_reusing};
use aeroelm::aero::flat_plate::FlatPlateRecords;
use aeroelm::aero::metrics::{CompareOptions, compare};
use aeroelm::aero::model::PredictionInput;
use aeroelm::aero::training::{Choice, TrainingOptions, train};
use aeroelm::aero::wagner::wagner_forces;
use aeroelm::control::Control;
use faer::Par;
use std::f64::consts::PI;

#[test]
fn bundled_model_derivatives_match_theodorsen_transfer_functions() {
    // Issue 3 target: relative error of K^2(H4 + iH1), K^2(A4 + iA1), K^2(H3 + iH2),
    // K^2(A3 + iA2) against Theodorsen <= 2% median and <= 5% max over v_r 2.5..15.5.
    let m = bundled();
    // Steps of 0.125: on and between the training reduced velocities.
    let v_r: Vec<f64> = (0..=104).map(|i| 2.5 + 0.125 * i as f64).collect();
    let ex = extract(m, &v_r, None, None, Control::none()).unwrap();
    assert!(ex.warnings.is_empty(), "{:?}", ex.warnings);
    let mut errs: Vec<f64> = ex.table.flat_plate_errors().into_iter().flatten().collect();
    errs.sort_by(f64::total_cmp);
    let (median, max) = (errs[errs.len() / 2], *errs.last().unwrap());
    eprintln!("transfer functions: median {median:.4}, max {max:.4}");
    assert!(median <= 0.02 && max <= 0.05, "median {median} max {max}");
    // The linear harmonic model explains the model's forces almost entirely (measured
    // minimum R^2 0.9990).
    for r2 in [
        &ex.fit_r2.lift_heave,
        &ex.fit_r2.moment_heave,
        &ex.fit_r2.lift_pitch,
        &ex.fit_r2.moment_pitch,
    ] {
        let min = r2.iter().copied().fold(1.0, f64::min);
        assert!(min > 0.99, "{r2:?}");
    }
    // A motion's derivatives depend on its own amplitude alone: carried over from an
    // extraction at another heave amplitude, the answer is the fresh one bit for bit
    // (the describing function's passes rely on it), and nothing is carried over at
    // other reduced velocities.
    let [lo, hi] = m.heave.amplitude;
    let fresh = extract(m, &v_r, Some(lo), None, Control::none()).unwrap();
    let carried = extract_reusing(m, &v_r, (Some(lo), None), Some(&ex), Control::none());
    assert_eq!(carried.unwrap(), fresh);
    let other = extract(m, &v_r[1..], Some(hi), None, Control::none()).unwrap();
    let carried = extract_reusing(m, &v_r, (Some(lo), None), Some(&other), Control::none());
    assert_eq!(carried.unwrap(), fresh);
}

#[test]
fn bundled_model_predicts_held_out_harmonic_records() {
    // v_r and amplitudes between the training ones, displacement only (derivatives
    // estimated by the stencils), another wind speed and sampling than in training.
    // NRMSE = RMS error / RMS of the true force. Target <= 5% over the held-out set, per
    // force (measured: lift 3.8%, moment 4.0%). Per record the worst is larger where the
    // force is small, pitch at 1.33 degrees and v_r 2.6: measured 11.9%, asserted <= 15%.
    let m = bundled();
    let spec = FlatPlateRecords::held_out();
    let mut worst: f64 = 0.0;
    let mut total = [(0.0, 0.0); 2];
    for r in spec.generate().unwrap() {
        let input = PredictionInput {
            wind_speed: r.wind_speed,
            dt: r.dt,
            heave: (r.motion == "heave").then(|| r.displacement.clone()),
            pitch: (r.motion == "pitch").then(|| r.displacement.clone()),
        };
        let p = m.predict(&input, Par::Seq).unwrap();
        assert!(p.warnings.is_empty(), "{:?}", p.warnings);
        for (k, (got, want)) in [
            (&p.lift, r.lift.as_ref().unwrap()),
            (&p.moment, r.moment.as_ref().unwrap()),
        ]
        .into_iter()
        .enumerate()
        {
            let e: f64 = got
                .iter()
                .zip(want)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
            let s: f64 = want.iter().map(|b| b * b).sum::<f64>();
            worst = worst.max((e / s).sqrt());
            total[k].0 += e;
            total[k].1 += s;
        }
    }
    let set = total.map(|(e, s)| (e / s).sqrt());
    eprintln!(
        "held-out harmonic NRMSE: lift {:.4}, moment {:.4}, worst record {worst:.4}",
        set[0], set[1]
    );
    assert!(set[0] <= 0.05 && set[1] <= 0.05, "set NRMSE {set:?}");
    assert!(worst <= 0.15, "worst record NRMSE {worst}");
}

/// A band-limited pseudo-random history: 12 sinusoids with frequencies in the reduced
/// velocity band 4..14 and seeded phases, peak-normalised to `peak`, with a half-cosine
/// ramp over the first 10% so it starts from rest.
fn random_motion(
    n: usize,
    dt: f64,
    u: f64,
    b: f64,
    peak: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut phases = Vec::new();
    let mut s = seed;
    for _ in 0..12 {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        phases.push((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * PI);
    }
    let freqs: Vec<f64> = (0..12)
        .map(|i| u / (b * (4.0 + 10.0 * i as f64 / 11.0)))
        .collect();
    let ramp_n = n / 10;
    let raw = |t: f64, d: usize| -> f64 {
        freqs
            .iter()
            .zip(&phases)
            .map(|(f, p)| {
                let w = 2.0 * PI * f;
                match d {
                    0 => (w * t + p).sin(),
                    1 => w * (w * t + p).cos(),
                    _ => -w * w * (w * t + p).sin(),
                }
            })
            .sum()
    };
    let t_ramp = ramp_n as f64 * dt;
    let mut x = Vec::with_capacity(n);
    let mut xd = Vec::with_capacity(n);
    let mut xdd = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * dt;
        // r(t) = (1 - cos(pi t / T)) / 2 on the ramp, 1 after; product rule for derivatives.
        let (r, rd, rdd) = if t < t_ramp {
            let c = PI / t_ramp;
            (
                (1.0 - (c * t).cos()) / 2.0,
                c * (c * t).sin() / 2.0,
                c * c * (c * t).cos() / 2.0,
            )
        } else {
            (1.0, 0.0, 0.0)
        };
        let (f, fd, fdd) = (raw(t, 0), raw(t, 1), raw(t, 2));
        x.push(r * f);
        xd.push(rd * f + r * fd);
        xdd.push(rdd * f + 2.0 * rd * fd + r * fdd);
    }
    let scale = peak / x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let sc = |v: Vec<f64>| v.into_iter().map(|a| a * scale).collect::<Vec<f64>>();
    (sc(x), sc(xd), sc(xdd))
}

#[test]
fn bundled_model_under_random_motion_against_wagner() {
    let m = bundled();
    let s = &m.section;
    let u = 45.0;
    let dt = 0.05;
    let n = 6000;
    let h = random_motion(n, dt, u, s.width, 0.025 * s.width, 7);
    let a = random_motion(n, dt, u, s.width, 2.5f64.to_radians(), 11);
    let (lw, mw) = wagner_forces(s, u, dt, (&h.0, &h.1, &h.2), (&a.0, &a.1, &a.2));
    let p = m
        .predict(
            &PredictionInput {
                wind_speed: u,
                dt,
                heave: Some(h.0.clone()),
                pitch: Some(a.0.clone()),
            },
            Par::Seq,
        )
        .unwrap();
    // Compare after the ramp and the Wagner start-up (first 20% of the record).
    let k = n / 5;
    let opts = CompareOptions::default();
    let ml = compare(&lw[k..], &p.lift[k..], dt, &opts).unwrap();
    let mm = compare(&mw[k..], &p.moment[k..], dt, &opts).unwrap();
    eprintln!("lift   {ml:?}\nmoment {mm:?}");
    // Thresholds from measurement, with margin. Measured on the bundled model of the
    // sampling-study defaults (lift / moment): correlation 0.966 / 0.974, R2 0.932 / 0.939,
    // rms 0.987 / 0.933, peak 0.939 / 0.975, phase 0.964 / 0.964 (one sample of lag),
    // wavelet 0.852 / 0.858, magnitude 0.926 / 0.916 (the previous model, 1500-2000 neurons
    // at smaller lambda: 0.970 / 0.978, 0.940 / 0.948, 0.983 / 0.939, 0.945 / 0.963, ...). The
    // reference itself (Jones' two-term Wagner function) is ~1-2% from Theodorsen, and
    // the model has seen only single harmonics.
    for (name, v) in [("lift", ml), ("moment", mm)] {
        assert!(v.correlation > 0.96, "{name} correlation {}", v.correlation);
        assert!(v.r2 > 0.92, "{name} R2 {}", v.r2);
        assert!(
            v.rms > 0.92 && v.peak > 0.93,
            "{name} rms {} peak {}",
            v.rms,
            v.peak
        );
        assert!(v.phase > 0.95, "{name} phase {}", v.phase);
        assert!(
            v.wavelet > 0.83 && v.magnitude > 0.9,
            "{name} wavelet {} magnitude {}",
            v.wavelet,
            v.magnitude
        );
    }
}

#[test]
fn small_fixed_model_trains_deterministically_and_warns_outside_its_domain() {
    let spec = FlatPlateRecords {
        reduced_velocities: (0..12).map(|i| 3.0 + i as f64).collect(),
        heave_amplitudes: vec![0.31, 0.93],
        pitch_amplitudes: vec![0.02, 0.05],
        points_per_cycle: 20,
        cycles: 2,
        ..FlatPlateRecords::default()
    };
    let records = spec.generate().unwrap();
    let opts = TrainingOptions {
        neurons: Choice::Fixed(150),
        regularization: Choice::Fixed(1e-2),
        seed: 4,
        ..TrainingOptions::default()
    };
    let a = train(&spec.section(), &records, &opts, Control::none(), Par::Seq).unwrap();
    let b = train(&spec.section(), &records, &opts, Control::none(), Par::Seq).unwrap();
    assert_eq!(a.form, b.form);
    let heave = a.form.networks()[0].1;
    assert!(heave.selection.is_none());
    assert_eq!(heave.rows, 12 * 2 * 40);
    assert!((a.heave.reduced_velocity[0] - 3.0).abs() < 1e-9);
    // Ten times the trained amplitude at v_r 30: two warnings, never a silent answer.
    let u = 40.0;
    let f = u / (30.0 * 31.0);
    let dt = 1.0 / (f * 40.0);
    let heave: Vec<f64> = (0..400)
        .map(|i| 9.3 * (2.0 * PI * f * i as f64 * dt).sin())
        .collect();
    let p = a
        .predict(
            &PredictionInput {
                wind_speed: u,
                dt,
                heave: Some(heave),
                pitch: None,
            },
            Par::Seq,
        )
        .unwrap();
    assert!(
        p.warnings.iter().any(|w| w.contains("amplitude")),
        "{:?}",
        p.warnings
    );
    assert!(
        p.warnings.iter().any(|w| w.contains("reduced velocity")),
        "{:?}",
        p.warnings
    );
    assert!(p.components.cl_a.iter().all(|&v| v == 0.0));
}
