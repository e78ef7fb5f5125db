//! Lag-state inputs (`training.lag_poles`, `aero::memory`): the poles are validated,
//! stored (format version 7) and reported; a model with them answers the same after a
//! restart; on the non-linear plate they put the linear onset where the section's is.

use crate::common::server::{config, scratch, start};
use aeroelm::aero::derivatives::{extract, flutter_grid};
use aeroelm::aero::harmonics::compare_record;
use aeroelm::aero::nonlinear_plate::NonlinearPlateRecords;
use aeroelm::aero::records::Motion;
use aeroelm::aero::training::{FormChoice, TrainingOptions, train};
use aeroelm::control::Control;
use aeroelm::dynamics::frequency::frequency_domain;
use aeroelm::dynamics::search::{SearchOptions, start_in_flutter_mode, time_domain_search};
use aeroelm::dynamics::structure::Structure;
use aeroelm::dynamics::time_domain::SimulationOptions;
use aeroelm::store::format;
use faer::Par;
use serde_json::json;

#[test]
fn lag_poles_are_validated_stored_and_reported() {
    let dir = scratch("lag-poles");
    let s = start(&dir, config(None, 64 << 20));
    let spec = json!({"reduced_velocities": [3.0, 5.0, 7.0, 9.0, 11.0, 13.0],
                      "heave_amplitudes": [0.31, 0.62, 0.93], "pitch_amplitudes": [0.02, 0.035, 0.05],
                      "cycles": 2});
    let (st, mut body) = s.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200, "{body}");
    for (poles, field, why) in [
        (json!([0.2, 0.0]), "/training/lag_poles/1", "outside"),
        (json!([0.2, 0.2]), "/training/lag_poles/1", "twice"),
        (
            json!([0.1, 0.2, 0.3, 0.4, 0.5]),
            "/training/lag_poles",
            "at most 4",
        ),
        (json!(["a"]), "/training/lag_poles/0", ""),
    ] {
        body["training"] = json!({"neurons": 60, "regularization": 1e-3, "lag_poles": poles});
        let (st, p) = s.json("POST", "/models/bad/train", &body);
        assert_eq!(st, 422, "{p}");
        let pointer = p["errors"][0]["pointer"].as_str().or(p["pointer"].as_str());
        assert_eq!(pointer, Some(field), "{p}");
        assert!(p.to_string().contains(why), "{p}");
    }
    let (st, _) = s.json("GET", "/models/bad", &json!(null));
    assert_eq!(st, 404, "a refused training stores nothing");
    // `[]` is none, and such a model is written as version 6.
    body["training"] = json!({"neurons": 60, "regularization": 1e-3, "lag_poles": []});
    let (st, m) = s.json("POST", "/models/plain/train", &body);
    assert_eq!((st, &m["lag_poles"]), (201, &json!([])), "{m}");

    body["training"] = json!({"neurons": 120, "regularization": 1e-4, "lag_poles": [0.15, 0.45]});
    let (st, m) = s.json("POST", "/models/lagged/train", &body);
    assert_eq!(st, 201, "{m}");
    assert_eq!(m["lag_poles"], json!([0.15, 0.45]));
    let req = json!({"reduced_velocities": [4.0, 8.0, 12.0]});
    let (st, before) = s.json("POST", "/models/lagged/derivatives", &req);
    assert_eq!(st, 200, "{before}");
    let rec = &body["records"][3];
    let motion = json!({"wind_speed": rec["wind_speed"], "dt": rec["dt"],
                        "pitch": rec["displacement"]});
    let (st, forces) = s.json("POST", "/models/lagged/predict", &motion);
    assert_eq!(st, 200, "{forces}");
    drop(s);
    // On disk: version 7; the memoryless model version 6 (evenly spaced amplitudes: the
    // reference amplitudes are the middle ones, which older versions assume).
    let file = std::fs::read(dir.join("lagged.aeroelm")).unwrap();
    assert_eq!(format::open(&file).unwrap().0, 7);
    let file = std::fs::read(dir.join("plain.aeroelm")).unwrap();
    assert_eq!(format::open(&file).unwrap().0, 6);
    let s = start(&dir, config(None, 64 << 20));
    let (st, m) = s.json("GET", "/models/lagged", &json!(null));
    assert_eq!((st, &m["lag_poles"]), (200, &json!([0.15, 0.45])));
    assert_eq!(s.json("POST", "/models/lagged/derivatives", &req).1, before);
    assert_eq!(s.json("POST", "/models/lagged/predict", &motion).1, forces);
}

/// The non-linear plate (a_s 6 degrees, the default single-motion records: 10 v_r
/// 2-15.5, pitch 0.5-12 degrees, heave by the paper's rule) with lag states at poles
/// 0.15 and 0.45: a memoryless network is nearly linear near zero motion and cannot
/// represent the frequency dependence of the plate's Wagner lags, which put the
/// memoryless superposed model's time-domain onset 3.5 % early (BENCHMARKS.md,
/// "Non-linear"); with the lags it is within issue 12's 1 %.
#[test]
fn lag_states_put_the_nonlinear_plates_onset_where_the_sections_is() {
    let spec = NonlinearPlateRecords {
        coupled_phases: Vec::new(),
        ..NonlinearPlateRecords::default()
    };
    let plate = spec.section();
    let s = Structure::reference_deck(0.005).modal("structure").unwrap();
    let onset = plate.linear_onset(&s, 50.0, 100.0, 1e-4).unwrap();
    let opts = TrainingOptions {
        form: Some(FormChoice::Superposed),
        lag_poles: Some(vec![0.15, 0.45]),
        ..TrainingOptions::default()
    };
    let records = spec.generate().unwrap();
    let model = train(
        &plate.section,
        &records,
        &opts,
        Control::none(),
        Par::rayon(0),
    )
    .unwrap();
    assert_eq!(model.memory.poles(), [0.15, 0.45]);
    // Frequency domain: the derivatives at the smallest trained amplitudes.
    let grid = flutter_grid(&model);
    let small = |m: Motion| Some(model.domain(m).amplitude[0]);
    let ex = extract(
        &model,
        &grid,
        small(Motion::Heave),
        small(Motion::Pitch),
        Control::none(),
    );
    let ex = ex.unwrap();
    let fd = frequency_domain(&ex.table, &model.section, &s, None).unwrap();
    let fd_onset = fd.critical_wind_speed.unwrap();
    // Time domain, as the flutter route runs it: from the flutter mode of the model's
    // derivatives, here at a twentieth of the largest trained pitch (0.6 degrees).
    let mut search = SearchOptions {
        range: Some([60.0, 100.0]),
        simulation: SimulationOptions {
            initial_fraction: Some(0.05),
            ..SimulationOptions::default()
        },
        ..SearchOptions::default()
    };
    let mid = extract(&model, &grid, None, None, Control::none()).unwrap();
    let mid_fd = frequency_domain(&mid.table, &model.section, &s, None).unwrap();
    start_in_flutter_mode(&mut search, &mid_fd, &mid.table, &model.section, &s).unwrap();
    let td = time_domain_search(&model, &s, &search, Control::none(), Par::rayon(0)).unwrap();
    let td_onset = td.critical_wind_speed.unwrap();
    // The held-out 9-degree pitch record at v_r 9, between the trained ones.
    let held = NonlinearPlateRecords {
        plate: aeroelm::aero::flat_plate::FlatPlateRecords {
            reduced_velocities: vec![9.0],
            heave_amplitudes: vec![0.5],
            pitch_amplitudes: vec![9f64.to_radians()],
            points_per_cycle: 64,
            ..spec.plate.clone()
        },
        ..spec.clone()
    };
    let held = held.generate().unwrap();
    let record = held[1].validate(1, &plate.section).unwrap();
    assert_eq!(record.kind.single(), Some(Motion::Pitch));
    let h = compare_record(&model, &record, 5).unwrap();
    let score = h.model.scores.clone().unwrap();
    eprintln!(
        "onset {onset:.3}: TD {td_onset:.3} ({:+.2} %), FD {fd_onset:.3} ({:+.2} %); 9 deg NRMSE {:.4} / {:.4}",
        100.0 * (td_onset / onset - 1.0),
        100.0 * (fd_onset / onset - 1.0),
        score.nrmse_cl,
        score.nrmse_cm
    );
    // Issue 12's target, 1 %. Measured +0.10 % (time domain) and +0.09 % (frequency).
    assert!(
        (td_onset / onset - 1.0).abs() < 0.01,
        "{td_onset} vs {onset}"
    );
    assert!(
        (fd_onset / onset - 1.0).abs() < 0.01,
        "{fd_onset} vs {onset}"
    );
    // Issue 12's targets for the record: NRMSE 3 %, third C_M harmonic within 15 %.
    // Measured 0.08 % for both coefficients and +0.4 % (the memoryless model: 3.19 and
    // 2.81 %, +10 %, `nonlinear.rs`); asserted at a tenth of the targets.
    assert!(
        score.nrmse_cl < 0.003 && score.nrmse_cm < 0.003,
        "{score:?}"
    );
    let third = |c: &[f64]| c[2];
    let (rec3, mod3) = (third(&h.record.unwrap().cm), third(&h.model.content.cm));
    eprintln!("third C_M harmonic {mod3:.5} vs the record's {rec3:.5}");
    assert!((mod3 / rec3 - 1.0).abs() < 0.015, "{mod3} vs {rec3}");
    // And it beats Scanlan's linear model (its own derivatives at this v_r and amplitude)
    // on magnitude, peak and R^2 of both coefficients, which the memoryless model misses
    // on the C_M peak. Measured: C_L 0.9992 / 0.9998 / 1.0000 against 0.960 / 0.933 /
    // 0.991, C_M 0.9992 / 0.9990 / 1.0000 against 0.969 / 0.976 / 0.992.
    let linear = h.linear.scores.unwrap();
    for (m, l) in [
        (&score.metrics_cl, &linear.metrics_cl),
        (&score.metrics_cm, &linear.metrics_cm),
    ] {
        for (name, mv, lv) in [
            ("magnitude", m.magnitude, l.magnitude),
            ("peak", m.peak, l.peak),
            ("r2", m.r2, l.r2),
        ] {
            assert!(mv > lv, "{name}: model {mv} vs linear {lv}");
        }
    }
}
