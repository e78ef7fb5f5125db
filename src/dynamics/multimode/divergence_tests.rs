//! Divergence against closed forms: the plate's static limit, one slope, a torsion mode
//! of a girder, the given static slopes.

use super::*;

fn structure(f_h: f64, f_a: f64) -> Modal {
    Modal {
        mass: 22740.0,
        inertia: 2.47e6,
        omega_h: 2.0 * PI * f_h,
        omega_a: 2.0 * PI * f_a,
        zeta_h: 0.0,
        zeta_a: 0.0,
    }
}

fn plate() -> Section {
    Section {
        width: 31.0,
        air_density: 1.2,
        description: None,
    }
}

/// The plate's static limit: the moment about mid-chord of the quarter-chord lift,
/// C_M = (pi / 2) a, against the torsional stiffness I omega_a^2.
fn plate_limit(s: &Modal) -> f64 {
    (4.0 * s.inertia * s.omega_a.powi(2) / (PI * 1.2 * 31.0f64.powi(2))).sqrt()
}

fn plate_table(top: f64) -> DerivativeTable {
    let v: Vec<f64> = (0..40)
        .map(|i| 2.0 + (top - 2.0) * f64::from(i) / 39.0)
        .collect();
    DerivativeTable::flat_plate(&v).unwrap()
}

/// Theodorsen's plate on a low torsional frequency (f_a 0.1 Hz below f_h 0.278 Hz: no
/// flutter in the scan): divergence at the plate's static limit, 32.81 m/s, as far
/// above it as [`plate_excess`] says of the reading's v_r (the heave column acting
/// not, the torsion's alone decides: to rounding).
#[test]
fn the_plate_diverges_where_its_static_moment_slope_says() {
    let s = structure(0.278, 0.1);
    let limit = plate_limit(&s);
    assert!((limit - 32.81).abs() < 0.01, "{limit}");
    for top in [17.0, 60.0, 1000.0] {
        let d = section_divergence(&plate_table(top), &plate(), &s, None)
            .unwrap()
            .unwrap();
        assert_eq!(d.reduced_velocity, Some(top));
        let excess = d.wind_speed / limit - 1.0;
        let want = plate_excess(top);
        assert!(
            (excess - want).abs() < 1e-12,
            "v_r {top}: {excess} against {want}"
        );
    }
    assert!(plate_excess(1000.0) < 0.004 && plate_excess(17.0) > 0.14);
}

/// One stiffness term alone (A3, constant over v_r): U^2 = I omega_a^2 / (rho / 2
/// K^2 B^2 A3) at the table's largest v_r, to rounding.
#[test]
fn one_moment_slope_gives_the_closed_form() {
    let v: Vec<f64> = vec![4.0, 6.0, 8.0, 10.0];
    let zero = vec![0.0; 4];
    let t = DerivativeTable {
        reduced_velocity: v,
        H1: zero.clone(),
        H2: zero.clone(),
        H3: zero.clone(),
        H4: zero.clone(),
        A1: zero.clone(),
        A2: zero.clone(),
        A3: vec![2.0; 4],
        A4: zero,
    };
    let s = structure(0.1, 0.278);
    let k = 2.0 * PI / 10.0;
    let want = (s.inertia * s.omega_a.powi(2) / (0.6 * k * k * 31.0f64.powi(2) * 2.0)).sqrt();
    let d = section_divergence(&t, &plate(), &s, None).unwrap().unwrap();
    assert!(
        (d.wind_speed / want - 1.0).abs() < 1e-12,
        "{} against {want}",
        d.wind_speed
    );
    // A negative slope stiffens the section: no divergence.
    let mut t = t;
    t.A3 = vec![-2.0; 4];
    assert_eq!(section_divergence(&t, &plate(), &s, None).unwrap(), None);
    // The heave column does not act: a static translation makes no static force.
    t.A3 = vec![0.0; 4];
    t.H4 = vec![50.0; 4];
    t.A4 = vec![50.0; 4];
    assert_eq!(section_divergence(&t, &plate(), &s, None).unwrap(), None);
}

/// A bridge's torsion mode of shape sin(pi x / L), its generalised mass I L / 2: the
/// section's divergence (the span integral of the shape squared cancels), over one
/// strip or two that halve the span; to the span integrals' quadrature.
#[test]
fn a_torsion_mode_diverges_as_its_section() {
    let s = structure(0.278, 0.1);
    let table = plate_table(60.0);
    let section = section_divergence(&table, &plate(), &s, None)
        .unwrap()
        .unwrap();
    let l = 1000.0;
    let nodes: Vec<f64> = (0..=200).map(|i| l * f64::from(i) / 200.0).collect();
    let shape: Vec<f64> = nodes.iter().map(|x| (PI * x / l).sin()).collect();
    let mode = |f: f64, m: f64, vertical: bool| crate::dynamics::modal::ModeInput {
        frequency: f,
        damping_ratio: 0.0,
        generalized_mass: m,
        lateral: None,
        vertical: vertical.then(|| shape.clone()),
        torsion: (!vertical).then(|| shape.clone()),
    };
    let modal = ModalInput {
        nodes,
        modes: vec![
            mode(0.278, s.mass * l / 2.0, true),
            mode(0.1, s.inertia * l / 2.0, false),
        ],
    };
    let table = ScanlanTable::from(&table);
    let whole = StripSpec::whole(table.clone(), plate());
    let halves: Vec<StripSpec> = [[0.0, l / 2.0], [l / 2.0, l]]
        .into_iter()
        .map(|span| StripSpec {
            span: Some(span),
            ..whole.clone()
        })
        .collect();
    for strips in [vec![whole.clone()], halves] {
        let d = assemble(&modal, &strips)
            .unwrap()
            .system
            .divergence()
            .unwrap();
        let rel = d.wind_speed / section.wind_speed - 1.0;
        assert!(
            rel.abs() < 1e-4,
            "{} against {}",
            d.wind_speed,
            section.wind_speed
        );
    }
}

#[test]
fn the_warning_says_when_divergence_may_come_first() {
    let d = Divergence {
        wind_speed: 40.0,
        reduced_velocity: Some(17.0),
    };
    // The plate's reading at v_r 17 is ~15 % high: the reach is 40 / 1.15 ~ 34.8.
    assert!(divergence_warning(&d, None).unwrap().contains("no flutter"));
    assert!(
        divergence_warning(&d, Some(45.0))
            .unwrap()
            .contains("below the critical")
    );
    assert!(
        divergence_warning(&d, Some(37.0))
            .unwrap()
            .contains("reach")
    );
    assert_eq!(divergence_warning(&d, Some(30.0)), None);
}

/// Theodorsen's plate tends to the slopes [`StaticSlopes`] documents (K^2 H3 -> -2 pi,
/// K^2 A3 -> pi / 2 as K -> 0: at v_r 1e6 to 1e-5 and 1e-4, C(k) converging
/// as k log k); given, they put divergence at the
/// static limit itself whatever the table's top (the reading at v_r 17 is 15 % late), the
/// answer reads no v_r, and its warning names the slopes, not a reading's reach.
#[test]
fn given_static_slopes_are_the_static_limit() {
    let far = 1e6;
    let (k, d) = (2.0 * PI / far, flat_plate_derivatives(far));
    assert!((k * k * d.A3 - PI / 2.0).abs() < 1e-5, "{}", k * k * d.A3);
    assert!((k * k * d.H3 + 2.0 * PI).abs() < 1e-4, "{}", k * k * d.H3);
    let s = structure(0.278, 0.1);
    let slopes = StaticSlopes::new(PI / 2.0, Some(-2.0 * PI), None, "static_slopes").unwrap();
    for top in [17.0, 60.0] {
        let d = section_divergence(&plate_table(top), &plate(), &s, Some(slopes))
            .unwrap()
            .unwrap();
        assert_eq!(d.reduced_velocity, None);
        let rel = d.wind_speed / plate_limit(&s) - 1.0;
        assert!(rel.abs() < 1e-12, "v_r {top}: {rel}");
        let w = divergence_warning(&d, None).unwrap();
        assert!(w.ends_with("from the given static moment slopes"), "{w}");
        // Flutter below it comes first: nothing to warn of (no reach without a reading).
        assert_eq!(divergence_warning(&d, Some(0.999 * d.wind_speed)), None);
    }
    let bad = StaticSlopes::new(1.0, Some(f64::INFINITY), None, "static_slopes");
    match bad {
        Err(AeroError::Invalid { path, .. }) => assert_eq!(path, "static_slopes/lift"),
        other => panic!("{other:?}"),
    }
    assert!(StaticSlopes::new(f64::NAN, None, None, "s").is_err());
    assert!(StaticSlopes::new(1.0, None, Some(1.5 * MAX_SLOPE), "s").is_err());
    assert!(StaticSlopes::new(-MAX_SLOPE, None, Some(0.0), "s").is_ok());
}

/// A mode that twists and moves vertically together (vertical c sin(pi x / L), torsion
/// sin(pi x / L)): the given lift slope acts through the vertical part, U_div^2 =
/// omega^2 m / ((rho / 2) (L / 2) (c B C_L' + B^2 C_M')), to the span integrals'
/// quadrature; a girder whose one half has no slopes reads that half's table again
/// (the reading's v_r is back).
#[test]
fn a_given_lift_slope_acts_through_a_mode_that_twists_and_bends() {
    let (l, c, f, m) = (1000.0, 0.5, 0.1, 1.0e9);
    let nodes: Vec<f64> = (0..=200).map(|i| l * f64::from(i) / 200.0).collect();
    let shape: Vec<f64> = nodes.iter().map(|x| (PI * x / l).sin()).collect();
    let modal = ModalInput {
        modes: vec![crate::dynamics::modal::ModeInput {
            frequency: f,
            damping_ratio: 0.0,
            generalized_mass: m,
            lateral: None,
            vertical: Some(shape.iter().map(|v| c * v).collect()),
            torsion: Some(shape),
        }],
        nodes,
    };
    let (lift, moment) = (-2.0 * PI, PI / 2.0);
    let slopes = StaticSlopes::new(moment, Some(lift), Some(0.0), "static_slopes").unwrap();
    let whole = StripSpec {
        static_slopes: Some(slopes),
        ..StripSpec::whole(ScanlanTable::from(&plate_table(60.0)), plate())
    };
    let u = |strips: &[StripSpec]| assemble(&modal, strips).unwrap().system.divergence();
    let d = u(std::slice::from_ref(&whole)).unwrap();
    let b = 31.0;
    let stiffness = 0.6 * (l / 2.0) * (c * b * lift + b * b * moment);
    let want = ((2.0 * PI * f).powi(2) * m / stiffness).sqrt();
    assert!(
        (d.wind_speed / want - 1.0).abs() < 1e-4,
        "{} against {want}",
        d.wind_speed
    );
    assert_eq!(d.reduced_velocity, None);
    let halves = [
        StripSpec {
            span: Some([0.0, l / 2.0]),
            ..whole.clone()
        },
        StripSpec {
            span: Some([l / 2.0, l]),
            static_slopes: None,
            ..whole
        },
    ];
    let d = u(&halves).unwrap();
    assert_eq!(d.reduced_velocity, Some(60.0));
    assert!(
        d.wind_speed > want,
        "the read half is softer than the limit: later"
    );
}
