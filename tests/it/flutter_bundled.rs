//! Flutter of the bundled flat-plate model: time domain (the paper's method) and the
//! frequency domain from its extracted derivatives, against the Theodorsen oracle.

use crate::common::{bundled, structure};

use aeroelm::aero::derivatives::extract;
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::FlutterResult;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::search::{SearchOptions, time_domain_search};
use aeroelm::dynamics::start::Start;
use aeroelm::dynamics::structure::Modal;
use aeroelm::dynamics::time_domain::SimulationOptions;
use faer::Par;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The time-domain search of the bundled model on `s` as the flutter route runs it:
/// started in the flutter mode of the model's own frequency domain. (From pitch alone, held
/// at rest and released, the deck's static lift at 77 m/s, about 2.7 m of static heave for
/// the 0.035 rad start, throws the heave out of the trained 0.93 m within 2 s: the search
/// then counts speeds unstable where the flutter mode is not.)
fn route_search(s: &Modal) -> (FlutterResult, SearchOptions) {
    use aeroelm::aero::derivatives::flutter_grid;
    use aeroelm::dynamics::search::start_in_flutter_mode;
    let m = bundled();
    let ex = extract(m, &flutter_grid(m), None, None, Control::none()).unwrap();
    let fd = frequency_domain(&ex.table, &m.section, s, None).unwrap();
    let mut opts = SearchOptions::default();
    start_in_flutter_mode(&mut opts, &fd, &ex.table, &m.section, s).unwrap();
    let r = time_domain_search(m, s, &opts, Control::none(), Par::rayon(2)).unwrap();
    (r, opts)
}

#[test]
fn time_domain_search_meets_the_oracle_within_1_percent() {
    let s = structure(0.01).modal("structure").unwrap();
    let t = Instant::now();
    let (r, _) = route_search(&s);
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
/// of both motions). Measured 0.18964 against 0.18964 Hz; 1e-3 leaves room for the
/// different record lengths (the response's second half, the search's last 600 thinned
/// samples).
#[test]
fn a_response_at_the_critical_speed_has_the_searchs_frequency() {
    use aeroelm::dynamics::response::{ResponseOptions, respond};
    let m = bundled();
    let s = structure(0.01).modal("structure").unwrap();
    let (r, search) = route_search(&s);
    let (u, f) = (r.critical_wind_speed.unwrap(), r.flutter_frequency.unwrap());
    // The search's own run: its heave periods, from its start's displacements (a response
    // starts at rest).
    let run = search.simulation;
    let start = aeroelm::dynamics::start::initial_state(m, &run).displacement;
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
/// largest force. Measured (78 m/s, every 50th of 2,000 steps): 4.2e-6 on the memoryless
/// model, 8.5e-7 on the one-pole one (the test tracks its lag states itself); asserted
/// 1e-5.
/// Read at gains ([`Start::gains`]), each motion's network is read as C(g x) / g: the
/// same bound holds against that (the pitch started at a fifth of the largest trained, read
/// at 2.5 times that).
#[test]
fn the_integrators_forces_are_the_models_at_its_state() {
    let half = 0.5 * bundled().pitch.amplitude[1];
    forces_match(Start::at([0.0, half], [0.0; 2]));
    forces_match(Start {
        gains: [1.0, 2.5],
        ..Start::at([0.0, half / 2.5], [0.0; 2])
    });
}

fn forces_match(start: Start) {
    use aeroelm::aero::memory::MAX_WIDTH;
    use aeroelm::aero::model::Form;
    use aeroelm::aero::records::Motion;
    use aeroelm::dynamics::integrator::Integrator;
    use aeroelm::elm::Scratch;
    let m = bundled();
    let Form::Superposed { heave, pitch } = &m.form else {
        panic!("the bundled model is superposed");
    };
    let s = structure(0.01).modal("structure").unwrap();
    let (u, b) = (78.0, m.section.width);
    let dt = aeroelm::dynamics::time_domain::default_dt(&s);
    let opts = SimulationOptions::default();
    let mut it = Integrator::new(m, &s, u, dt, &start, &opts);
    let (memory, w) = (&m.memory, m.memory.width());
    // The lag states along the run, by the test itself: from the held start (its
    // steady state at K = 0, acceleration zero), advanced over each step.
    let states = |it: &Integrator| {
        [
            Motion::Heave.features(b, u, it.x[0], it.v[0], it.a[0]),
            Motion::Pitch.features(b, u, it.x[1], it.v[1], it.a[1]),
        ]
    };
    let held = [0, 1].map(|k| {
        let x = start.displacement[k];
        let motion = [Motion::Heave, Motion::Pitch][k];
        motion.features(b, u, x, start.velocity[k], 0.0)
    });
    let mut prev = held;
    let mut lags = held.map(|x| memory.steady(&x, 0.0));
    let mut scratch = Scratch::default();
    let mut model = |x: &[[f64; MAX_WIDTH]; 2]| {
        let read = |k: usize| {
            x[k][..w]
                .iter()
                .map(|v| start.gains[k] * v)
                .collect::<Vec<_>>()
        };
        let (l1, m1) = heave.coefficients(&read(0), &mut scratch);
        let (l2, m2) = pitch.coefficients(&read(1), &mut scratch);
        let [gh, ga] = start.gains;
        (l1 / gh + l2 / ga, m1 / gh + m2 / ga)
    };
    let rest = model(&[[0.0; MAX_WIDTH]; 2]);
    let (mut worst, mut largest) = (0.0f64, 0.0f64);
    for n in 1..=2000 {
        assert!(it.step());
        let next = states(&it);
        for k in 0..2 {
            lags[k] = memory.advance(&lags[k], &prev[k], &next[k], u * dt / b);
        }
        prev = next;
        if n % 50 == 0 {
            let (l, mo) = it.forces();
            let mut x = [[0.0; MAX_WIDTH]; 2];
            for k in 0..2 {
                memory.inputs(&next[k], &lags[k], &mut x[k][..w]);
            }
            let (cl, cm) = model(&x);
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
        "gains {:?}: largest difference {:.3e} of the largest force",
        start.gains,
        worst / largest
    );
    assert!(worst <= 1e-5 * largest, "{worst} against {largest}");
}
