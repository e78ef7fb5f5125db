//! The non-linear reference section against models trained on its records (issue 12),
//! both forms side by side (superposed on the single-motion records, coupled on all):
//! the linear onset of the model's time-domain search, limit cycles at 1.03 and 1.08 x
//! the reference onset, against the section's own coupled integration (and whether the
//! diagram's band intervals hold it); and the model's 90 % derivative bands against the
//! section's own describing-function derivatives.
//! `cargo run --release --example nonlinear_study` (env NL_SATURATION_DEG, default 6;
//! NL_FORMS=superposed,coupled; NL_HEAVE_RATIO, default 0.5; NL_VR_MAX, the highest of
//! NL_VR_COUNT (default 10) evenly spaced reduced velocities from 2, default 15.5;
//! NL_NEURON_GRID, comma-separated; NL_LAMBDA, a fixed lambda; NL_HOMOGENEOUS=1,
//! homogeneous hidden features instead of the default plain ones; NL_MODE_START=0, the
//! onset searches' runs from pitch alone instead of in the frequency-domain flutter
//! mode, as the flutter route starts them; NL_LAG_POLES, comma-separated poles of
//! lag-state inputs, empty for none, default the training's; NL_LAMBDA_GRID,
//! comma-separated; NL_ENSEMBLE, the members, default the training's; NL_PITCH_DEG, the
//! records' pitch amplitudes in degrees,
//! comma-separated, default the section's records').

use aeroelm::aero::derivatives::{DerivativeTable, extract, flutter_grid};
use aeroelm::aero::model::SectionModel;
use aeroelm::aero::nonlinear_plate::{NonlinearPlate, NonlinearPlateRecords};
use aeroelm::aero::records::Motion;
use aeroelm::aero::study::{BandPoint, band_coverage, band_points, median_p90};
use aeroelm::aero::theodorsen::Derivatives;
use aeroelm::aero::training::{Choice, DEFAULT_ENSEMBLE, FormChoice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::cycle_bands::cycle_intervals;
use aeroelm::dynamics::describing::{amplitude_at, amplitude_interval, flutter_by_amplitude};
use aeroelm::dynamics::diagram::limit_cycles;
use aeroelm::dynamics::response::{ResponseOptions, respond};
use aeroelm::dynamics::search::{SearchOptions, start_in_flutter_mode, time_domain_search};
use aeroelm::dynamics::structure::Modal;
use aeroelm::dynamics::structure::Structure;
use aeroelm::dynamics::time_domain::SimulationOptions;
use aeroelm::elm::hidden::Features;
use faer::Par;
use std::time::Instant;

fn main() {
    let a_s: f64 = std::env::var("NL_SATURATION_DEG")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6.0);
    let ratio: f64 = std::env::var("NL_HEAVE_RATIO")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.5);
    let vr_max: f64 = std::env::var("NL_VR_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(15.5);
    let mut spec = NonlinearPlateRecords {
        saturation: Some(a_s.to_radians()),
        coupled_heave_ratios: vec![ratio],
        ..NonlinearPlateRecords::default()
    };
    let count: usize = std::env::var("NL_VR_COUNT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10);
    if let Ok(v) = std::env::var("NL_PITCH_DEG") {
        spec.plate.pitch_amplitudes = (v.split(','))
            .map(|x| x.trim().parse::<f64>().expect("NL_PITCH_DEG").to_radians())
            .collect();
    }
    spec.plate.reduced_velocities = (0..count)
        .map(|i| 2.0 + (vr_max - 2.0) * i as f64 / (count - 1) as f64)
        .collect();
    let s = Structure::reference_deck(0.005).modal("structure").unwrap();
    let plate = spec.section();
    let onset = plate.linear_onset(&s, 50.0, 100.0, 1e-4).unwrap();
    println!("a_s = {a_s} deg; reference linear onset {onset:.3} m/s");
    let t = Instant::now();
    let records = spec.generate().unwrap();
    println!("{} records in {:.2?}", records.len(), t.elapsed());
    let forms = std::env::var("NL_FORMS").unwrap_or("superposed,coupled".into());
    for form in forms.split(',') {
        let (choice, recs) = match form {
            "superposed" => {
                let single = records.iter().filter(|r| r.motion != "coupled");
                (FormChoice::Superposed, single.cloned().collect::<Vec<_>>())
            }
            _ => (FormChoice::Coupled, records.clone()),
        };
        let t = Instant::now();
        let grid = std::env::var("NL_NEURON_GRID").ok().map(|g| {
            g.split(',')
                .map(|n| n.parse().expect("neuron counts"))
                .collect()
        });
        let lambda: Option<f64> = std::env::var("NL_LAMBDA").ok().and_then(|v| v.parse().ok());
        let list = |name: &str| -> Option<Vec<f64>> {
            let v = std::env::var(name).ok()?;
            let items = v.split(',').filter(|x| !x.trim().is_empty());
            Some(items.map(|x| x.trim().parse().expect(name)).collect())
        };
        let opts = TrainingOptions {
            form: Some(choice),
            neuron_grid: grid,
            regularization: lambda.map_or(Choice::Auto, Choice::Fixed),
            features: match std::env::var("NL_HOMOGENEOUS").as_deref() {
                Ok("1") => Features::Homogeneous,
                _ => Features::Plain,
            },
            regularization_grid: list("NL_LAMBDA_GRID"),
            lag_poles: list("NL_LAG_POLES"),
            ensemble: std::env::var("NL_ENSEMBLE")
                .map_or(DEFAULT_ENSEMBLE, |v| v.parse().expect("NL_ENSEMBLE")),
            ..TrainingOptions::default()
        };
        let model = train(&plate.section, &recs, &opts, Control::none(), Par::rayon(0)).unwrap();
        let sel: Vec<_> = (model.form.networks().iter())
            .map(|(name, n)| {
                let r = n.selection.as_ref().map(|r| &r.targets);
                let cells = r.map(|t| t.iter().map(|t| (t.neurons, t.regularization)));
                (name.to_string(), cells.map(Vec::from_iter))
            })
            .collect();
        println!(
            "## {form}: {} records, trained in {:.2?}: {sel:?}",
            recs.len(),
            t.elapsed()
        );
        measure(&model, &plate, &s, onset);
        bands(&model, &spec);
    }
}

/// The model's 90 % bands against the section's own (describing-function) derivatives
/// on v_r 2.5-14.6: the share of (v_r, derivative) points inside and the median
/// half-width over the median error, at three amplitudes along the paper's heave rule
/// at v_r 9.
fn bands(model: &SectionModel, spec: &NonlinearPlateRecords) {
    let grid: Vec<f64> = (0..12).map(|i| 2.5 + 1.1 * i as f64).collect();
    for deg in [1.5f64, 5.0, 10.0] {
        let a0 = deg.to_radians();
        let h0 = a0.tan() * 9.0 * spec.plate.width / (2.0 * std::f64::consts::PI);
        let ex = extract(model, &grid, Some(h0), Some(a0), Control::none()).unwrap();
        let Some(bands) = ex.bands else {
            println!("bands at {deg} deg: none (no calibration)");
            continue;
        };
        let mut oracle = DerivativeTable::default();
        for &v_r in &grid {
            let mut d = Derivatives::default();
            for (m, amp) in [(Motion::Heave, h0), (Motion::Pitch, a0)] {
                d.set_motion(m, spec.derivatives(m, v_r, amp).unwrap());
            }
            oracle.push(v_r, &d);
        }
        // The model's error and the band's half-width relative to the oracle, per point.
        let points = band_points(&ex.table, &bands, &oracle);
        let [inside, ratio] = band_coverage(&points);
        let relative = |f: fn(&BandPoint) -> f64| {
            median_p90(
                &points
                    .iter()
                    .map(|p| f(p) / p.oracle.abs())
                    .collect::<Vec<_>>(),
            )
        };
        let (e, w) = (relative(|p| p.error), relative(|p| p.half_width));
        println!(
            "bands at {deg} deg pitch, {h0:.2} m heave: oracle inside at {:.1} % of points, \
             half-width / error {ratio:.2}; relative error median {:.2} % (P90 {:.1} %), \
             relative half-width median {:.1} % (P90 {:.0} %)",
            100.0 * inside,
            100.0 * e[0],
            100.0 * e[1],
            100.0 * w[0],
            100.0 * w[1]
        );
    }
}

/// The onset, the speed figures, the diagram and the two limit cycles of one model.
fn measure(model: &SectionModel, plate: &NonlinearPlate, s: &Modal, onset: f64) {
    // As the flutter route does: every run in the frequency-domain flutter mode of the
    // model's derivatives (their flutter point does not depend on the initial pitch).
    let mode_start = std::env::var("NL_MODE_START").as_deref() != Ok("0");
    let flutter_mode = mode_start.then(|| {
        let ex = extract(model, &flutter_grid(model), None, None, Control::none()).unwrap();
        let fd = aeroelm::dynamics::frequency::frequency_domain(&ex.table, &model.section, s, None)
            .unwrap();
        (ex, fd)
    });
    for fraction in [0.05, 0.5] {
        let mut opts = SearchOptions {
            range: Some([60.0, 100.0]),
            simulation: SimulationOptions {
                initial_fraction: Some(fraction),
                ..SimulationOptions::default()
            },
            ..SearchOptions::default()
        };
        if let Some((ex, fd)) = &flutter_mode {
            start_in_flutter_mode(&mut opts, fd, &ex.table, &model.section, s).unwrap();
        }
        let r = time_domain_search(model, s, &opts, Control::none(), Par::Seq).unwrap();
        let u = r.critical_wind_speed.unwrap_or(f64::NAN);
        println!(
            "model TD onset from {:.2} deg: {u:.3} m/s ({:+.2} %)",
            fraction * model.pitch.amplitude[1].to_degrees(),
            100.0 * (u / onset - 1.0)
        );
    }
    // The frequency-domain onset from the derivatives at the smallest trained amplitudes
    // of both motions, and with heave at its reference amplitude (as the describing
    // function takes it).
    let grid = flutter_grid(model);
    for (name, h) in [
        ("smallest", Some(model.heave.amplitude[0])),
        ("reference", None),
    ] {
        let a = Some(model.pitch.amplitude[0]);
        let ex = extract(model, &grid, h, a, Control::none()).unwrap();
        let fd = aeroelm::dynamics::frequency::frequency_domain(&ex.table, &model.section, s, None)
            .unwrap();
        let u = fd.critical_wind_speed.unwrap_or(f64::NAN);
        println!(
            "model FD onset at the smallest pitch, {name} heave amplitude: {u:.3} m/s ({:+.2} %)",
            100.0 * (u / onset - 1.0)
        );
    }
    // Speed: one 2,000 s response at T_a / 100, and a 10-speed diagram, on this model.
    let t = Instant::now();
    let opts = ResponseOptions {
        wind_speed: 1.03 * onset,
        duration: 2000.0,
        initial: [0.0, 0.01],
        dt: None,
        every: 1,
    };
    respond(model, s, &opts, Control::none()).unwrap();
    println!("one 2,000 s response: {:.2?}", t.elapsed());
    let speeds: Vec<f64> = (0..10).map(|i| 74.0 + 1.5 * i as f64).collect();
    let t = Instant::now();
    let (rows, _) = limit_cycles(
        model,
        s,
        &speeds,
        [0.0, 0.01],
        2000.0,
        Par::rayon(0),
        Control::none(),
    )
    .unwrap();
    println!("10-speed diagram: {:.2?}", t.elapsed());
    let df = flutter_by_amplitude(model, s, Par::rayon(0), Control::none()).unwrap();
    for p in &df {
        println!(
            "  describing function at {:.2} deg: U_cr {:?} in {:?}",
            p.pitch_amplitude.to_degrees(),
            p.critical_wind_speed,
            p.interval
        );
    }
    // The describing function's band interval against the reference's and the model's
    // time-domain amplitudes (each count over the speeds with an interval).
    let (mut with, mut holds_ref, mut holds_model, mut holds_td) = (0, 0, 0, 0);
    let (mut heave_with, mut heave_holds) = (0, 0);
    let inside = |iv: [f64; 2], a: f64| iv[0] <= a && a <= iv[1];
    for r in rows {
        let reference = plate.respond(s, r.wind_speed, [0.0, 0.01], 4000.0, 0.025, 1);
        let peak = |x: &[f64]| {
            x[x.len() - 8000..]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
        };
        let ref_pitch = peak(&reference.pitch);
        let iv = amplitude_interval(&df, r.wind_speed);
        let est = amplitude_at(&df, r.wind_speed);
        let [td_iv, heave_iv] = cycle_intervals((r.pitch_amplitude, r.heave_amplitude), est, iv);
        // Below the onset the reference's "0" is a decayed residue: at rest within 0.01 deg.
        let ref_at = if ref_pitch < 0.01f64.to_radians() {
            0.0
        } else {
            ref_pitch
        };
        println!(
            "  U {:.1}: model pitch {:?} deg (describing function {:?} in {:?}) heave {:?} m (converged {}); reference {:.3} deg {:.3} m",
            r.wind_speed,
            r.pitch_amplitude.map(f64::to_degrees),
            est.map(f64::to_degrees),
            iv.map(|iv| iv.map(f64::to_degrees)),
            r.heave_amplitude,
            r.converged,
            ref_pitch.to_degrees(),
            peak(&reference.heave)
        );
        if let (Some(iv), Some(td_iv)) = (iv, td_iv) {
            with += 1;
            holds_ref += usize::from(inside(iv, ref_at));
            holds_model += usize::from(r.pitch_amplitude.is_some_and(|a| inside(iv, a)));
            holds_td += usize::from(inside(td_iv, ref_at));
            let td = r.pitch_amplitude.unwrap_or(0.0);
            println!(
                "    time-domain interval [{:.3}, {:.3}] deg ({:+.1} / {:+.1} % of it), reference inside: {}",
                td_iv[0].to_degrees(),
                td_iv[1].to_degrees(),
                100.0 * (td_iv[0] / td - 1.0),
                100.0 * (td_iv[1] / td - 1.0),
                inside(td_iv, ref_at)
            );
            // Heave at the same ratios (the flutter mode's heave goes with its pitch).
            if let Some(h_iv) = heave_iv {
                let ref_h = peak(&reference.heave);
                heave_with += 1;
                heave_holds += usize::from(inside(h_iv, ref_h));
                println!(
                    "    heave interval [{:.3}, {:.3}] m, reference {ref_h:.3} m inside: {}",
                    h_iv[0],
                    h_iv[1],
                    inside(h_iv, ref_h)
                );
            }
        }
    }
    println!(
        "describing-function pitch intervals: {with} of {} speeds have one; they hold the reference at {holds_ref}, the model's time domain at {holds_model}; the time domain's interval holds the reference at {holds_td}; heave at the same ratios holds it at {heave_holds} of {heave_with}",
        speeds.len()
    );
    for factor in [1.03, 1.08] {
        let u = factor * onset;
        let start = [0.0, 0.5f64.to_radians()];
        let reference = plate.respond(s, u, start, 4000.0, 0.025, 1);
        let peak = |x: &[f64]| {
            x[x.len() - 8000..]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
        };
        let (ra, rh) = (peak(&reference.pitch), peak(&reference.heave));
        let t = Instant::now();
        let opts = ResponseOptions {
            wind_speed: u,
            duration: 4000.0,
            initial: start,
            dt: None,
            every: 100,
        };
        let r = respond(model, s, &opts, Control::none()).unwrap();
        let secs = t.elapsed().as_secs_f64();
        match r.limit_cycle {
            Some(c) => println!(
                "U = {factor} x onset = {u:.2}: reference pitch {:.3} deg heave {rh:.3} m; model {:.3} deg ({:+.1} %), {:.3} m ({:+.1} %); f {:?} [{secs:.2} s]",
                ra.to_degrees(),
                c.pitch_amplitude.to_degrees(),
                100.0 * (c.pitch_amplitude / ra - 1.0),
                c.heave_amplitude,
                100.0 * (c.heave_amplitude / rh - 1.0),
                c.frequency
            ),
            None => println!(
                "U = {u:.2}: reference {:.3} deg {rh:.3} m; model: no limit cycle ({:?}) [{secs:.2} s]",
                ra.to_degrees(),
                r.warnings
            ),
        }
    }
}
