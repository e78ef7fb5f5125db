//! The time domain started in the frequency-domain flutter mode (the flutter route's
//! start, `search::start_in_flutter_mode`) on the bundled model: the run holds that one
//! mode, where a start from pitch alone holds both, and its frequency is the frequency
//! domain's.

use crate::common::{bundled, structure};
use aeroelm::aero::derivatives::{extract, flutter_grid};
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::integrator::Integrator;
use aeroelm::dynamics::search::{SearchOptions, start_in_flutter_mode, time_domain_search};
use aeroelm::dynamics::start::{Start, describe_start, initial_state};
use aeroelm::dynamics::time_domain::{SimulationOptions, default_dt, simulate};
use faer::Par;
use std::f64::consts::PI;

/// Per period `period` (s) of a run of `periods` of them from `start` at `u` with `opts`
/// (its mode sets the lag states' start), after the first three: the heave-to-pitch ratio
/// of its largest displacements, and its largest pitch. (Windows of the flutter mode's
/// period hold one peak of each motion; the pitch's shorter still-air period missed heave
/// peaks, a +-3 % ratio from sampling alone.)
fn envelopes(
    u: f64,
    (start, opts): (&Start, &SimulationOptions),
    period: f64,
    periods: usize,
) -> Vec<(f64, f64)> {
    let (m, s) = (bundled(), structure(0.01).modal("structure").unwrap());
    let dt = default_dt(&s);
    let per = (period / dt).round() as usize;
    let mut it = Integrator::new(m, &s, u, dt, start, opts);
    let mut out = Vec::new();
    for p in 0..periods {
        let (mut h, mut a) = (0.0f64, 0.0f64);
        for _ in 0..per {
            assert!(it.step(), "converged");
            h = h.max(it.x[0].abs());
            a = a.max(it.x[1].abs());
        }
        if p >= 3 {
            out.push((h / a, a));
        }
    }
    out
}

/// The range (lowest, highest) of `values`.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    })
}

/// Measured on the bundled model (two members, one lag pole) at its time-domain U_cr (started
/// in the mode, 79.12 m/s; flutter periods 4-30): started in the mode (|h / a| = 22.2 m/rad),
/// each period's heave-to-pitch peak ratio stays at +0.44-0.47 % of the mode's and its pitch
/// peak within 1.003-1.017 of the start's; from pitch alone the ratio is near the mode's as
/// well (the heave mode has decayed by then), but the pitch has settled at 0.83-0.90 of the
/// start: the rest went into the heave mode, and the run reads the model at an amplitude
/// nobody asked for. The mode start's frequency is the frequency domain's within 0.01 %
/// (0.18978 against 0.18980 Hz; 0.18987 at 79.10 m/s when the heave was read as it was,
/// 0.04 %, the ratio then +0.13-0.17 %; asserted: the 0.3 %).
#[test]
fn a_run_started_in_the_flutter_mode_holds_that_mode() {
    let m = bundled();
    let s = structure(0.01).modal("structure").unwrap();
    let ex = extract(m, &flutter_grid(m), None, None, Control::none()).unwrap();
    let fd = frequency_domain(&ex.table, &m.section, &s, None).unwrap();
    let f_fd = fd.flutter_frequency.unwrap();
    let mut opts = SearchOptions::default();
    start_in_flutter_mode(&mut opts, &fd, &ex.table, &m.section, &s).unwrap();
    let mode = opts.simulation.mode.expect("a flutter mode");
    // At the time domain's own onset, where the mode neither grows nor decays.
    let search = time_domain_search(m, &s, &opts, Control::none(), Par::rayon(2)).unwrap();
    let u = search.critical_wind_speed.unwrap();
    assert!(
        (mode.omega / (2.0 * PI) / f_fd - 1.0).abs() < 1e-3,
        "{mode:?}"
    );
    // The start: Re(phi a0 e^{i omega t}) at t = 0, the pitch at its reference amplitude;
    // each motion read at its reference amplitude, where the derivatives are read (the
    // pitch there, the mode's heave through its gain).
    let start = initial_state(m, &opts.simulation);
    let (x0, v0) = (start.displacement, start.velocity);
    let phi = mode.heave_per_pitch;
    let a0 = m.pitch.reference_amplitude;
    let h_gain = m.heave.reference_amplitude / (phi.norm() * a0);
    assert!(
        (start.gains[0] / h_gain - 1.0).abs() < 1e-12 && start.gains[1] == 1.0,
        "{start:?}"
    );
    assert!((x0[1] - a0).abs() < 1e-12 * a0, "{x0:?}");
    assert!((x0[0] - phi.re * a0).abs() < 1e-9, "{x0:?}");
    assert!(
        (v0[0] + mode.omega * phi.im * a0).abs() < 1e-9 && v0[1] == 0.0,
        "{v0:?}"
    );
    let period = 2.0 * PI / mode.omega;
    let in_mode = envelopes(u, (&start, &opts.simulation), period, 30);
    let rest = Start::at([0.0, a0], [0.0; 2]);
    let alone = envelopes(u, (&rest, &SimulationOptions::default()), period, 30);
    let ratio = |e: &[(f64, f64)]| range(e.iter().map(|p| p.0 / phi.norm()));
    let pitch = |e: &[(f64, f64)]| range(e.iter().map(|p| p.1 / a0));
    eprintln!(
        "|phi| {:.3} m/rad; in the mode: ratio / |phi| {:?}, pitch / a0 {:?}; pitch alone: {:?}, {:?}",
        phi.norm(),
        ratio(&in_mode),
        pitch(&in_mode),
        ratio(&alone),
        pitch(&alone)
    );
    let (r, p) = (ratio(&in_mode), pitch(&in_mode));
    assert!(r.0 > 0.97 && r.1 < 1.03, "in the mode: ratio {r:?}");
    assert!(p.0 > 0.97 && p.1 < 1.03, "in the mode: pitch {p:?}");
    let p = pitch(&alone);
    assert!(
        p.1 < 0.95,
        "from pitch alone the flutter mode keeps {p:?} of it"
    );
    let f = simulate(m, &s, u, &opts.simulation).frequency.unwrap();
    eprintln!("frequency at {u:.3} m/s: time domain {f:.5}, frequency domain {f_fd:.5} Hz");
    assert!((f / f_fd - 1.0).abs() < 3e-3, "{f} against {f_fd}");
}

/// At a given initial pitch, a mode whose heave there would leave the trained heave: the
/// start lowers the pitch until the heave is 90 % of the largest trained, and says it was
/// lowered (`asked_pitch` above what it started at; `describe_start`, the flutter route's
/// warning), and when that is below the smallest trained pitch, that the run reads the
/// pitch there, at the smallest trained pitch, scaled (`reading_gain`; the sampling
/// study's one-pitch-amplitude samplings). At the default start the same mode is not
/// lowered: the heave is read at its reference amplitude whatever its own
/// (`reads_at_reference`).
#[test]
fn a_start_whose_heave_would_leave_the_trained_heave_is_lowered() {
    use aeroelm::dynamics::frequency::ModeShape;
    use aeroelm::dynamics::start::asked_pitch;
    use num_complex::Complex64;
    let m = bundled();
    let h_max = m.heave.amplitude[1];
    let [a_lo, a_hi] = m.pitch.amplitude;
    let asked = m.pitch.reference_amplitude;
    assert_eq!(asked_pitch(m, &SimulationOptions::default()), asked);
    // |h / a| = 1.5 h_max / asked, heave leading by 60 degrees: lowered to 0.6 asked.
    let phi = Complex64::from_polar(1.5 * h_max / asked, 60f64.to_radians());
    let mode = ModeShape {
        heave_per_pitch: phi,
        omega: 1.2,
    };
    let reference = SimulationOptions {
        mode: Some(mode),
        ..SimulationOptions::default()
    };
    let start = initial_state(m, &reference);
    assert_eq!(start.displacement[1], asked, "{start:?}");
    let h_mid = m.heave.reference_amplitude;
    assert!(
        (start.gains[0] * 1.5 * h_max / h_mid - 1.0).abs() < 1e-12 && start.gains[1] == 1.0,
        "{start:?}"
    );
    let said = describe_start(m, &reference);
    assert!(
        !said.contains("lowered")
            && said.contains(&format!(
                "is read at {h_mid:.4} m, its reference amplitude (the trained one nearest the middle of"
            )),
        "{said}"
    );
    // The same pitch asked for.
    let opts = SimulationOptions {
        mode: Some(mode),
        initial_fraction: Some(asked / a_hi),
        ..SimulationOptions::default()
    };
    let start = initial_state(m, &opts);
    let (x0, v0) = (start.displacement, start.velocity);
    assert!((x0[1] - asked / 1.5 * 0.9).abs() < 1e-12, "{x0:?}");
    let heave = x0[0].hypot(v0[0] / 1.2);
    assert!(
        (heave - 0.9 * h_max).abs() < 1e-9 * h_max,
        "{heave} against {h_max}"
    );
    // The answer's warning says so; the lowered pitch is still inside the trained ones,
    // and both motions are read as they are.
    let said = describe_start(m, &opts);
    assert!(
        said.contains("in the shape of the frequency-domain flutter mode")
            && said.contains(&format!("lowered from {asked:.4} rad"))
            && !said.contains("outside the trained"),
        "{said}"
    );
    assert!(x0[1] > a_lo, "{} inside [{a_lo}, {a_hi}]", x0[1]);
    assert_eq!(start.gains, [1.0; 2]);
    // A heave far beyond the trained one lowers the pitch below the smallest trained
    // pitch: the run reads the pitch at the smallest trained, and the warning says so.
    let far = SimulationOptions {
        mode: Some(ModeShape {
            heave_per_pitch: phi * (2.0 * asked / a_lo),
            omega: 1.2,
        }),
        ..opts
    };
    let start = initial_state(m, &far);
    let a0 = start.displacement[1];
    assert!(a0 < a_lo);
    assert_eq!(
        start.gains[0], 1.0,
        "the heave, 90 % of the largest, is inside"
    );
    assert!(
        (start.gains[1] * a0 / a_lo - 1.0).abs() < 1e-12,
        "{start:?}"
    );
    let said = describe_start(m, &far);
    assert!(
        said.contains(&format!("reads that motion at {a_lo:.4} rad")),
        "{said}"
    );
    // Without a mode: pitch alone, at the asked pitch, at rest, and not lowered.
    let start = initial_state(m, &SimulationOptions::default());
    assert_eq!(start, Start::at([0.0, asked], [0.0; 2]));
    let said = describe_start(m, &SimulationOptions::default());
    assert!(
        said.contains("pitch alone") && !said.contains("lowered"),
        "{said}"
    );
}

/// The paper's sampling (one amplitude per motion), default training: each motion is read
/// at its one trained amplitude throughout a flutter run (`start::tracked_amplitudes`),
/// so the time domain solves what the frequency domain does, the derivatives at that
/// amplitude. Measured: U_cr 0.31 % and f_cr 0.07 % apart on the study's first structure. Read as they
/// were, the runs left that amplitude as they grew or decayed: 3.4 % and 2.3 % apart,
/// and over nine training seeds the time domain's U_cr spread over -6.3..+0.8 % of
/// Theodorsen's (BENCHMARKS.md, "Two members on the paper's sampling").
#[test]
fn a_motion_of_one_trained_amplitude_is_read_there_throughout_a_run() {
    use aeroelm::aero::study;
    use aeroelm::aero::training::{TrainingOptions, train};
    use aeroelm::dynamics::start::{one_amplitude, tracked_amplitudes};
    assert!(one_amplitude([1.0, 1.0]) && one_amplitude([1.0, 1.04]));
    assert!(!one_amplitude([1.0, 1.2]) && !one_amplitude([0.0, 0.0]));
    let records = study::paper_sampling().records();
    let opts = TrainingOptions::default();
    let m = train(
        &study::study_section(),
        &records,
        &opts,
        Control::none(),
        Par::Seq,
    )
    .unwrap();
    assert_eq!(
        tracked_amplitudes(&m),
        [m.heave.reference_amplitude, m.pitch.reference_amplitude].map(Some)
    );
    let [first, ..] = study::structures();
    let s = first.modal("structure").unwrap();
    let ex = extract(&m, &flutter_grid(&m), None, None, Control::none()).unwrap();
    let fd = frequency_domain(&ex.table, &m.section, &s, None).unwrap();
    let mut search = SearchOptions::default();
    start_in_flutter_mode(&mut search, &fd, &ex.table, &m.section, &s).unwrap();
    // Read at the trained amplitude from the first step on (the mode's heave is |phi|
    // times the pitch), and said so.
    let start = initial_state(&m, &search.simulation);
    let phi = search.simulation.mode.unwrap().heave_per_pitch.norm();
    let a0 = start.displacement[1];
    let tracked = tracked_amplitudes(&m);
    for (k, amplitude) in [phi * a0, a0].into_iter().enumerate() {
        let read = start.gains[k] * amplitude;
        assert!(
            (read / tracked[k].unwrap() - 1.0).abs() < 1e-12,
            "{start:?}"
        );
    }
    let said = describe_start(&m, &search.simulation);
    assert!(
        said.contains("heave records have one amplitude")
            && said.contains("pitch records have one amplitude")
            && !said.contains("outside the trained"),
        "{said}"
    );
    let td = time_domain_search(&m, &s, &search, Control::none(), Par::Seq).unwrap();
    let rel = |x: Option<f64>, y: Option<f64>| x.unwrap() / y.unwrap() - 1.0;
    let (du, df) = (
        rel(td.critical_wind_speed, fd.critical_wind_speed),
        rel(td.flutter_frequency, fd.flutter_frequency),
    );
    eprintln!("one amplitude: TD against FD, U_cr {du:+.4}, f_cr {df:+.4}");
    assert!(du.abs() < 0.01 && df.abs() < 0.005, "{du} {df}");
}

/// The sampling study's seed-2026 case 27 (noise-free; 29 reduced velocities, two
/// amplitudes of each motion, 34 samples of one cycle per record: 1,972 rows), on its
/// third structure, the pair furthest apart before: the runs read the model where the
/// frequency domain reads its derivatives (`start::reads_at_reference`), and a static
/// heave deflection (the model's mean force under oscillation, about a tenth of the
/// trained heave) no longer counts as leaving the trained amplitudes (`time_domain`'s
/// swing). Measured: TD against FD U_cr +0.01 %, f_cr -0.01 % (before: -0.35 % and
/// +0.62 %, the 0.3 % missed). Asserted: 0.1 % on U_cr, the 0.3 % on f_cr.
#[test]
fn a_thin_samplings_time_domain_answers_what_its_frequency_domain_does() {
    use aeroelm::aero::study;
    use aeroelm::aero::training::{TrainingOptions, train};
    let case = study::family(30, 2026).swap_remove(27).with_noise(0.0);
    assert_eq!(case.rows(), [1972, 1972], "the study's case 27");
    let section = study::study_section();
    let opts = TrainingOptions::default();
    let m = train(&section, &case.records(), &opts, Control::none(), Par::Seq).unwrap();
    let s = study::structures()[2].modal("structure").unwrap();
    let ex = extract(&m, &flutter_grid(&m), None, None, Control::none()).unwrap();
    let fd = frequency_domain(&ex.table, &m.section, &s, None).unwrap();
    let mut search = SearchOptions::default();
    start_in_flutter_mode(&mut search, &fd, &ex.table, &m.section, &s).unwrap();
    let td = time_domain_search(&m, &s, &search, Control::none(), Par::rayon(2)).unwrap();
    let rel = |x: Option<f64>, y: Option<f64>| x.unwrap() / y.unwrap() - 1.0;
    let (du, df) = (
        rel(td.critical_wind_speed, fd.critical_wind_speed),
        rel(td.flutter_frequency, fd.flutter_frequency),
    );
    eprintln!("thin sampling: TD against FD, U_cr {du:+.5}, f_cr {df:+.5}");
    assert!(du.abs() < 1e-3 && df.abs() < 3e-3, "U_cr {du}, f_cr {df}");
}
