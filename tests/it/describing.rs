//! The describing-function estimate against the time-domain limit cycles of the same
//! superposed model: for a superposed model both see the same per-motion forces, the
//! estimate under single-harmonic motion with heave at the flutter mode's amplitude, so
//! they must agree where the motion is close to one harmonic. Measured on the default
//! single-motion records of the non-linear plate (a_s 6 degrees): within 1-2 % at 80 and
//! 83 m/s (BENCHMARKS.md, "Non-linear plate"); asserted within 5 %. The diagram and a
//! response on a limit cycle both say what neither the estimate nor the bands hold: the
//! coupling the superposition drops.

use aeroelm::aero::nonlinear_plate::NonlinearPlateRecords;
use aeroelm::aero::training::{TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::cycle_bands::response_bands;
use aeroelm::dynamics::describing::{amplitude_at, amplitude_interval, flutter_by_amplitude};
use aeroelm::dynamics::diagram::limit_cycles;
use aeroelm::dynamics::response::{ResponseOptions, respond};
use faer::Par;

#[test]
fn the_estimate_follows_the_superposed_models_own_limit_cycles() {
    let spec = NonlinearPlateRecords {
        coupled_phases: Vec::new(),
        ..NonlinearPlateRecords::default()
    };
    let records = spec.generate().unwrap();
    let plate = spec.section();
    let model = train(
        &plate.section,
        &records,
        &TrainingOptions::default(),
        Control::none(),
        Par::rayon(0),
    )
    .unwrap();
    let s = crate::common::structure(0.005).modal("structure").unwrap();
    let speeds = [80.0, 83.0];
    let (rows, warnings) = limit_cycles(
        &model,
        &s,
        &speeds,
        [0.0, 0.01],
        2000.0,
        Par::rayon(0),
        Control::none(),
    )
    .unwrap();
    let caveat = |w: &[String]| w.iter().any(|w| w.starts_with("superposed model: "));
    assert!(caveat(&warnings), "{warnings:?}");
    let run = ResponseOptions {
        wind_speed: speeds[0],
        duration: 2000.0,
        initial: [0.0, 0.01],
        dt: None,
        every: usize::MAX,
    };
    let r = respond(&model, &s, &run, Control::none()).unwrap();
    assert_eq!(
        r.limit_cycle.map(|c| c.pitch_amplitude),
        rows[0].pitch_amplitude
    );
    assert!(caveat(&r.warnings), "{:?}", r.warnings);
    let (intervals, _) =
        response_bands(&model, &s, speeds[0], &r, Par::rayon(0), Control::none()).unwrap();
    assert!(intervals[0].is_some());
    let df = flutter_by_amplitude(&model, &s, Par::rayon(0), Control::none()).unwrap();
    for r in rows {
        let td = r.pitch_amplitude.expect("a limit cycle");
        let est = amplitude_at(&df, r.wind_speed).expect("an estimate");
        eprintln!(
            "U {}: time domain {:.3} deg, describing function {:.3} deg",
            r.wind_speed,
            td.to_degrees(),
            est.to_degrees()
        );
        assert!((est / td - 1.0).abs() < 0.05, "{est} vs {td}");
        // The bands' interval on the estimate holds it, strictly: bands of non-zero
        // width move U_cr both ways at every amplitude.
        let [lo, hi] = amplitude_interval(&df, r.wind_speed).expect("an interval");
        eprintln!(
            "  interval [{:.3}, {:.3}] deg",
            lo.to_degrees(),
            hi.to_degrees()
        );
        assert!(lo < est && est < hi, "{lo} < {est} < {hi}");
    }
}
