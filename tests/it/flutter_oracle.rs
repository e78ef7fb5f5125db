//! Flutter of the flat plate (Theodorsen) against the reference table.

use crate::common::{section, structure};

use aeroelm::aero::derivatives::DerivativeTable;
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::structure::Structure;

fn theodorsen_table() -> DerivativeTable {
    let mut t = DerivativeTable::default();
    for i in 0..=200 {
        let v = 1.0 + 0.1 * i as f64;
        t.push(v, &flat_plate_derivatives(v));
    }
    t
}

#[test]
fn frequency_domain_matches_the_oracle_table_within_0_1_percent() {
    for (zeta, u_cr, f_cr) in [
        (0.0, 77.307, 0.19477),
        (0.003, 77.869, 0.19333),
        (0.01, 79.078, 0.19027),
    ] {
        let s = structure(zeta).modal("structure").unwrap();
        let r = frequency_domain(&theodorsen_table(), &section(), &s, None).unwrap();
        let u = r.critical_wind_speed.unwrap();
        let f = r.flutter_frequency.unwrap();
        eprintln!(
            "zeta {zeta}: U_cr {u:.3} f {f:.5} v_r {:.3}",
            r.reduced_velocity.unwrap()
        );
        assert!((u - u_cr).abs() / u_cr < 1e-3, "zeta {zeta}: {u} vs {u_cr}");
        assert!((f - f_cr).abs() / f_cr < 1e-3, "zeta {zeta}: {f} vs {f_cr}");
    }
}

#[test]
fn invalid_structures_and_tables_are_rejected_with_the_field() {
    use aeroelm::aero::AeroError;
    let path = |e: AeroError| match e {
        AeroError::Invalid { path, .. } => path,
        other => panic!("{other:?}"),
    };
    type Mutation = fn(&mut Structure);
    let cases: [(Mutation, &str); 7] = [
        (|s| s.mass = 0.0, "structure/mass"),
        (|s| s.inertia = -1.0, "structure/inertia"),
        (
            |s| s.heave_frequency = f64::NAN,
            "structure/heave_frequency",
        ),
        (
            |s| s.pitch_frequency = f64::INFINITY,
            "structure/pitch_frequency",
        ),
        (|s| s.damping_ratio = 1.0, "structure/damping_ratio"),
        (
            |s| s.heave_damping_ratio = Some(-0.01),
            "structure/heave_damping_ratio",
        ),
        (
            |s| s.pitch_damping_ratio = Some(f64::NAN),
            "structure/pitch_damping_ratio",
        ),
    ];
    for (mutate, want) in cases {
        let mut s = structure(0.01);
        mutate(&mut s);
        assert_eq!(path(s.modal("structure").unwrap_err()), want);
    }
    let s = structure(0.01).modal("structure").unwrap();
    let mut t = theodorsen_table();
    t.reduced_velocity[5] = t.reduced_velocity[4];
    assert_eq!(
        path(frequency_domain(&t, &section(), &s, None).unwrap_err()),
        "derivatives/reduced_velocity/5"
    );
    let mut t = theodorsen_table();
    t.A2.pop();
    assert_eq!(
        path(frequency_domain(&t, &section(), &s, None).unwrap_err()),
        "derivatives/A2"
    );
    let mut t = theodorsen_table();
    t.H3[7] = f64::NAN;
    assert_eq!(
        path(frequency_domain(&t, &section(), &s, None).unwrap_err()),
        "derivatives/H3/7"
    );
    let mut short = DerivativeTable::default();
    for v in [5.0, 6.0, 7.0] {
        short.push(v, &flat_plate_derivatives(v));
    }
    assert_eq!(
        path(frequency_domain(&short, &section(), &s, None).unwrap_err()),
        "derivatives/reduced_velocity"
    );
}

#[test]
fn a_table_that_stops_below_the_flutter_point_reports_no_flutter() {
    // The flutter point (v_r 13.4) lies beyond this table: no extrapolation, an explanation.
    let mut t = DerivativeTable::default();
    for i in 0..=80 {
        let v = 2.0 + 0.1 * i as f64;
        t.push(v, &flat_plate_derivatives(v));
    }
    let s = structure(0.01).modal("structure").unwrap();
    let r = frequency_domain(&t, &section(), &s, None).unwrap();
    assert!(r.critical_wind_speed.is_none());
    assert!(r.warnings[0].contains("no flutter"), "{:?}", r.warnings);
    assert!(r.iterations.iter().all(|i| i.stable));
}

/// A range that starts above U_cr (79.08 m/s) is unstable from its lower end: no U_cr in
/// it, and a warning that says flutter comes at or below it (not "no flutter"); a range
/// that starts just below U_cr finds it. (Where the unstable branch's v_r at the lower
/// end lies beyond the table's v_r 21, as from 150 m/s, the table cannot say.)
#[test]
fn a_range_that_starts_above_the_flutter_point_says_it_is_unstable_there() {
    let s = structure(0.01).modal("structure").unwrap();
    for lo in [79.2, 85.0, 95.0] {
        let r = frequency_domain(&theodorsen_table(), &section(), &s, Some([lo, 300.0])).unwrap();
        assert_eq!(r.critical_wind_speed, None, "from {lo}");
        assert!(
            r.warnings[0].contains("unstable already at the lower bound"),
            "{:?}",
            r.warnings
        );
    }
    let r = frequency_domain(&theodorsen_table(), &section(), &s, Some([78.9, 300.0])).unwrap();
    let u = r.critical_wind_speed.unwrap();
    assert!((u - 79.078).abs() < 0.08, "{u}");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

/// The flutter mode's heave-to-pitch ratio at U_cr against the non-linear reference
/// section's own limit cycle just above its onset (a_s 6 degrees, 78.5 m/s: 0.616 m at
/// 1.661 degrees, 21.25 m/rad; at that amplitude the saturation is within 1 % of linear):
/// within 5 % (Jones' C(k) against Theodorsen's, and the 1 % above onset).
#[test]
fn the_flutter_mode_ratio_is_the_reference_limit_cycles() {
    use aeroelm::dynamics::frequency::mode_ratio;
    let s = structure(0.005).modal("structure").unwrap();
    let t = theodorsen_table();
    let r = frequency_domain(&t, &section(), &s, None).unwrap();
    let ratio = mode_ratio(&t, &section(), &s, r.reduced_velocity.unwrap())
        .unwrap()
        .unwrap();
    let want = 0.616 / 1.661f64.to_radians();
    eprintln!("flutter mode: {ratio:.3} m/rad (reference limit cycle {want:.3})");
    assert!((ratio / want - 1.0).abs() < 0.05, "{ratio} vs {want}");
}
