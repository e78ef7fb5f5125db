//! Calibrated bands and intervals on a sampling of the study family (a small one, so that
//! it trains in seconds): the bands contain the model's values and most of Theodorsen's
//! (the study's target is 85 % of the points; one seeded case must reach it too) at a
//! width following the model's errors over the reduced velocities, and the U_cr interval
//! of either method contains its own U_cr and is useful (narrow).

use aeroelm::aero::calibration::PER_COEFFICIENT_GROUPS;
use aeroelm::aero::derivatives::{DerivativeTable, extract};
use aeroelm::aero::study::{self, StudyCase};
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::interval::intervals;
use aeroelm::elm::probe::Criterion;
use faer::Par;

fn case() -> StudyCase {
    StudyCase {
        index: 0,
        reduced_velocities: (0..21).map(|i| 2.0 + 0.7 * i as f64).collect(),
        heave_amplitudes: vec![0.3, 0.6, 0.9],
        pitch_amplitudes: (1..=3).map(|d| f64::from(d).to_radians()).collect(),
        points_per_cycle: 30,
        cycles: 2,
        noise: 0.01,
        seed: 7,
    }
}

#[test]
fn bands_cover_theodorsen_and_intervals_contain_u_cr() {
    let c = case();
    let section = study::study_section();
    let model = train(
        &section,
        &c.records(),
        &TrainingOptions::default(),
        Control::none(),
        Par::Seq,
    )
    .unwrap();
    // The default selection weighed the held-out derivatives with the forces' MSE, and
    // every cell of both motions' grids has a derivative score.
    for (_, n) in model.form.networks() {
        let report = n.selection.as_ref().expect("selected");
        assert_eq!(report.criterion, Criterion::Sum);
        for t in &report.targets {
            let scores = t.probe_score.as_ref().expect("probed");
            assert_eq!(scores.len(), report.neuron_grid.len());
            assert!(scores.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
        }
    }
    // 19 held-out groups per motion: a width per derivative, not one per component.
    let cal = model.calibration.as_ref().expect("calibrated");
    for m in [&cal.heave, &cal.pitch] {
        assert!(m.groups >= PER_COEFFICIENT_GROUPS, "{}", m.groups);
        assert!(
            m.scale[0] != m.scale[1] && m.scale[2] != m.scale[3],
            "{:?}",
            m.scale
        );
    }
    // From that many groups the bands follow the reduced velocity: each coefficient's
    // relative half-width moves over the middle of the range (where no edge widens it)
    // with the model's own scores between its records, never above the held-out
    // quantile.
    let [lo_v, hi_v] = c.range();
    let middle: Vec<f64> = (0..=20)
        .map(|i| lo_v + (hi_v - lo_v) * (0.2 + 0.03 * f64::from(i)))
        .collect();
    for m in [&cal.heave, &cal.pitch] {
        let levels = m.local.as_deref().expect("local scores");
        let held_out = levels[1].held_out;
        let unit = |v: f64| m.half_width([1.0, 0.0, 1.0, 0.0], v, m.amplitude);
        for j in 0..4 {
            let s: Vec<f64> = middle.iter().map(|&v| unit(v)[j]).collect();
            let (min, max) = s
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
            assert!(
                max <= held_out[j] && min > 0.0,
                "{j}: {s:?} vs {held_out:?}"
            );
            eprintln!("coefficient {j}: relative half-width {min:.2e}-{max:.2e}");
        }
    }
    let grid = study::evaluation_grid(c.range());
    let ex = extract(&model, &grid, None, None, Control::none()).unwrap();
    let bands = ex.bands.as_ref().expect("a selected model has bands");
    let oracle = DerivativeTable::flat_plate(&grid).unwrap();
    for ((name, v), ((_, lo), (_, hi))) in ex
        .table
        .columns()
        .into_iter()
        .zip(bands.lower.columns().into_iter().zip(bands.upper.columns()))
    {
        for (i, v_r) in grid.iter().enumerate() {
            assert!(lo[i] <= v[i] && v[i] <= hi[i], "{name} at {v_r}");
        }
    }
    let [coverage, ratio] = study::band_coverage(&study::band_points(&ex.table, bands, &oracle));
    eprintln!(
        "bands: {:.1} % inside, median half-width {ratio:.2}x the median error",
        100.0 * coverage
    );
    assert!(coverage >= 0.85, "coverage {coverage}");
    // Useful, not just wide: the study's target for the median over samplings is 3x;
    // and narrower than the same calibration's one width per derivative over the range
    // (measured 2.1x with 87.9 % inside, against 4.0x with 98.9 %).
    assert!(ratio <= 3.0, "half-width {ratio}x the error");
    let mut uniform = model.clone();
    let c = uniform.calibration.as_mut().unwrap();
    (c.heave.local, c.pitch.local) = (None, None);
    let wide = extract(&uniform, &grid, None, None, Control::none()).unwrap();
    let points = study::band_points(&wide.table, wide.bands.as_ref().unwrap(), &oracle);
    let [wide_coverage, wide_ratio] = study::band_coverage(&points);
    eprintln!(
        "one width: {:.1} % inside, {wide_ratio:.2}x",
        100.0 * wide_coverage
    );
    assert!(ratio < wide_ratio, "{ratio} vs {wide_ratio}");
    // Flutter on the reference deck: the interval holds the model's U_cr, is at most
    // 5 % wide on a side, and holds Theodorsen's 79.08 m/s.
    let modal = study::structures()[0].modal("s").unwrap();
    let mut r = frequency_domain(&ex.table, &section, &modal, None).unwrap();
    let iv = intervals(&ex.table, bands, &section, &modal, None, r.point(), &mut r)
        .unwrap()
        .expect("a closed interval");
    let (u, [lo, hi]) = (r.critical_wind_speed.unwrap(), iv.critical_wind_speed);
    assert!(
        lo <= u && u <= hi && hi - u <= 0.05 * u && u - lo <= 0.05 * u,
        "{u} in [{lo}, {hi}]"
    );
    assert!(lo <= 79.078 && 79.078 <= hi, "oracle outside [{lo}, {hi}]");
    let f = r.flutter_frequency.unwrap();
    let [flo, fhi] = iv.flutter_frequency;
    assert!(flo <= f && f <= fhi, "{f} in [{flo}, {fhi}]");
}
