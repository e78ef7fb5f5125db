//! Flutter of the bundled flat-plate model: time domain (the paper's method) and the
//! frequency domain from its extracted derivatives, against the Theodorsen oracle.

use crate::common::{bundled, structure};

use aeroelm::aero::derivatives::extract;
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::FlutterResult;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::search::{SearchOptions, time_domain_search};
use aeroelm::dynamics::structure::Modal;
use aeroelm::dynamics::time_domain::SimulationOptions;
use faer::Par;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The default time-domain search of the bundled model on the reference structure.
fn default_search(s: &Modal) -> FlutterResult {
    time_domain_search(
        bundled(),
        s,
        &SearchOptions::default(),
        Control::none(),
        Par::rayon(2),
    )
    .unwrap()
}

#[test]
fn time_domain_search_meets_the_oracle_within_1_percent() {
    let s = structure(0.01).modal("structure").unwrap();
    let t = Instant::now();
    let r = default_search(&s);
    let (u, f) = (r.critical_wind_speed.unwrap(), r.flutter_frequency.unwrap());
    eprintln!(
        "time domain: U_cr {u:.3} f {f:.5} in {:.2} s, {} simulations, warnings {:?}",
        t.elapsed().as_secs_f64(),
        r.iterations.len(),
        r.warnings
    );
    assert!((u - 79.078).abs() / 79.078 < 0.01, "U_cr {u}");
    assert!((f - 0.19027).abs() / 0.19027 < 0.01, "f_cr {f}");
}

#[test]
fn frequency_domain_from_extracted_derivatives_within_1_percent() {
    let m = bundled();
    let v_r: Vec<f64> = (0..=60).map(|i| 2.0 + 0.25 * i as f64).collect();
    let ex = extract(m, &v_r, None, None, Control::none()).unwrap();
    let s = structure(0.01).modal("structure").unwrap();
    let r = frequency_domain(&ex.table, &m.section, &s, None).unwrap();
    let (u, f) = (r.critical_wind_speed.unwrap(), r.flutter_frequency.unwrap());
    eprintln!("frequency domain (ELM derivatives): U_cr {u:.3} f {f:.5}");
    assert!((u - 79.078).abs() / 79.078 < 0.01, "U_cr {u}");
    assert!((f - 0.19027).abs() / 0.19027 < 0.01, "f_cr {f}");
}

#[test]
fn halving_dt_moves_the_critical_speed_by_less_than_0_2_percent() {
    let s = structure(0.01).modal("structure").unwrap();
    let base = SearchOptions {
        range: Some([70.0, 90.0]),
        tolerance: 0.02,
        ..SearchOptions::default()
    };
    let dt0 = 1.0 / 0.278 / 100.0;
    let mut out = Vec::new();
    for dt in [dt0, dt0 / 2.0] {
        let o = SearchOptions {
            simulation: SimulationOptions {
                dt: Some(dt),
                ..SimulationOptions::default()
            },
            ..base
        };
        out.push(
            time_domain_search(bundled(), &s, &o, Control::none(), Par::rayon(2))
                .unwrap()
                .critical_wind_speed
                .unwrap(),
        );
    }
    eprintln!("dt: {out:?}");
    assert!((out[0] - out[1]).abs() / out[1] < 0.002, "{out:?}");
}

#[test]
fn no_flutter_in_a_low_bracket_and_cancellation() {
    let s = structure(0.01).modal("structure").unwrap();
    let o = SearchOptions {
        range: Some([20.0, 50.0]),
        ..SearchOptions::default()
    };
    let r = time_domain_search(bundled(), &s, &o, Control::none(), Par::rayon(2)).unwrap();
    assert!(r.critical_wind_speed.is_none());
    assert!(
        r.warnings.iter().any(|w| w.contains("no flutter")),
        "{:?}",
        r.warnings
    );
    assert!(r.iterations.iter().all(|i| i.stable));
    let flag = AtomicBool::new(true);
    let e = time_domain_search(
        bundled(),
        &s,
        &SearchOptions::default(),
        Control::none().with_cancel(&flag),
        Par::Seq,
    );
    assert_eq!(e.unwrap_err(), aeroelm::aero::AeroError::Cancelled);
}

#[test]
fn stable_below_and_unstable_above_the_critical_speed() {
    use aeroelm::dynamics::time_domain::simulate;
    let s = structure(0.01).modal("structure").unwrap();
    let below = simulate(bundled(), &s, 74.0, &SimulationOptions::default());
    let above = simulate(bundled(), &s, 84.0, &SimulationOptions::default());
    assert!(below.stable() && below.growth_rate < 0.0, "{below:?}");
    assert!(!above.stable() && above.growth_rate > 0.0, "{above:?}");
    assert_eq!(below.unconverged_steps + above.unconverged_steps, 0);
}

/// A response history at the time-domain U_cr reports the frequency the search found
/// there: both come from the same integration and the same estimator (the matrix pencil
/// of both motions). Measured 0.19115 against 0.19119 Hz; 1e-3 leaves room for the
/// different record lengths (the response's second half, the search's last 600 thinned
/// samples).
#[test]
fn a_response_at_the_critical_speed_has_the_searchs_frequency() {
    use aeroelm::dynamics::response::{ResponseOptions, respond};
    let m = bundled();
    let s = structure(0.01).modal("structure").unwrap();
    let r = default_search(&s);
    let (u, f) = (r.critical_wind_speed.unwrap(), r.flutter_frequency.unwrap());
    // The search's own run: its heave periods, from its initial pitch.
    let run = SearchOptions::default().simulation;
    let (start, _) = aeroelm::dynamics::time_domain::initial_state(m, &run);
    let opts = ResponseOptions {
        wind_speed: u,
        duration: run.heave_periods * 2.0 * std::f64::consts::PI / s.omega_h,
        initial: start,
        dt: None,
        every: 100,
    };
    let resp = respond(m, &s, &opts, Control::none()).unwrap();
    let got = resp.frequency.unwrap();
    eprintln!("search f {f:.5} at {u:.3} m/s; response f {got:.5}");
    assert!(
        (got / f - 1.0).abs() < 1e-3,
        "response {got} against search {f}"
    );
}

/// The integrator reports the forces its steps balanced (m a + c v + k x per DOF, read off
/// the equation of motion) instead of evaluating the model again: they are the model's
/// self-excited forces at the integrated state to the iteration's tolerance. That
/// tolerance (1e-6) is on the end acceleration relative to |a| + omega^2 x_max, x_max the
/// largest trained amplitude, so a force error up to about 2e-6 k x_max per DOF, against
/// forces of about k x_max / 2 at the start's half amplitude: a bound of about 4e-6 of the
/// largest force. Measured (78 m/s, every 50th of 2,000 steps): 4.2e-6; asserted 1e-5.
#[test]
fn the_integrators_forces_are_the_models_at_its_state() {
    use aeroelm::aero::records::Motion;
    use aeroelm::dynamics::integrator::Integrator;
    use aeroelm::elm::Scratch;
    let m = bundled();
    let s = structure(0.01).modal("structure").unwrap();
    let (u, b) = (78.0, m.section.width);
    let dt = aeroelm::dynamics::time_domain::default_dt(&s);
    let opts = SimulationOptions::default();
    let mut it = Integrator::new(
        m,
        &s,
        u,
        dt,
        [0.0, 0.5 * m.pitch.amplitude[1]],
        [0.0; 2],
        &opts,
    );
    let mut scratch = Scratch::default();
    let mut model = |h: [f64; 3], a: [f64; 3]| {
        let fh = Motion::Heave.features(b, u, h[0], h[1], h[2]);
        let fa = Motion::Pitch.features(b, u, a[0], a[1], a[2]);
        m.coefficients(&fh, &fa, &mut scratch)
    };
    let rest = model([0.0; 3], [0.0; 3]);
    let (mut worst, mut largest) = (0.0f64, 0.0f64);
    for n in 1..=2000 {
        assert!(it.step());
        if n % 50 == 0 {
            let (l, mo) = it.forces();
            let (cl, cm) = model([it.x[0], it.v[0], it.a[0]], [it.x[1], it.v[1], it.a[1]]);
            let (el, em) = (
                (cl - rest.0) * m.section.lift_scale(u),
                (cm - rest.1) * m.section.moment_scale(u),
            );
            // Lift and moment in comparable units: the moment over the half-width.
            let half = 0.5 * b;
            worst = worst.max((l - el).abs()).max((mo - em).abs() / half);
            largest = largest.max(el.abs()).max(em.abs() / half);
        }
    }
    eprintln!(
        "largest difference {:.3e} of the largest force",
        worst / largest
    );
    assert!(worst <= 1e-5 * largest, "{worst} against {largest}");
}
