//! A coupled model over HTTP on the non-linear plate: its summary, derivatives, harmonics
//! of held-out records, and its limit cycle against the section's own integration.

/// The default non-linear records (single-motion and coupled, a_s 6 degrees) over HTTP:
/// a coupled model by default, said so in its summary; a held-out pitch record; its
/// limit cycle at 1.08 x the
/// reference onset against the section's own integration. Measured with the default lag
/// state (BENCHMARKS.md, "The coupled form's default: one pole at 0.45"): pitch +6.7 %,
/// heave +6.5 % (without lag states, until 2026-12-21: +14.9 %, -1.0 %); asserted at
/// issue 12's targets (10 %, 15 %).
#[test]
fn a_coupled_model_over_http_and_its_limit_cycle() {
    use crate::common::server::{config, start};
    use serde_json::json;
    let s = start(
        &crate::common::fresh_dir("coupled-model"),
        config(None, 64 << 20),
    );
    let (st, body) = s.json("POST", "/reference/nonlinear-plate/records", &json!({}));
    assert_eq!(st, 200, "{body}");
    let kinds: Vec<&str> = (body["records"].as_array().unwrap().iter())
        .map(|r| r["motion"].as_str().unwrap())
        .collect();
    assert_eq!(kinds.iter().filter(|k| **k == "coupled").count(), 280);
    let (st, m) = s.json("POST", "/models/nlc/train", &body);
    assert_eq!(st, 201, "{m}");
    assert_eq!(m["form"], "coupled");
    assert_eq!(m["features"], "plain", "the default");
    assert!(m["selection"]["coupled"]["targets"].is_array(), "{m}");
    assert!(m["selection"]["heave"].is_null());
    // The default criterion weighs the held-out derivatives with the forces, and the
    // summary shows its grid beside the MSE's.
    let coupled = &m["selection"]["coupled"];
    assert_eq!(coupled["criterion"], "both", "{coupled}");
    assert!(coupled["targets"][1]["derivative_error"][0].is_array());
    assert_eq!(m["components"]["cl_h"], m["components"]["cl_a"]);
    assert!(m["bands"]["held_out_groups"]["pitch"].as_u64().unwrap() >= 5);
    // Calibrated at the lowest, reference and highest trained pitch (and heave), the
    // reference's the summary's own widths.
    let at = m["bands"]["by_amplitude"].as_array().unwrap();
    let [lo, hi] = [0, 1].map(|k| m["domain"]["pitch_amplitude"][k].as_f64().unwrap());
    let pitch: Vec<f64> = at
        .iter()
        .map(|b| b["pitch_amplitude"].as_f64().unwrap())
        .collect();
    let reference = m["domain"]["pitch_reference_amplitude"].as_f64().unwrap();
    assert!(lo < reference && reference < hi, "{m}");
    assert_eq!(pitch, [lo, reference, hi], "{at:?}");
    assert_eq!(
        at[1]["relative_half_width"],
        m["bands"]["relative_half_width"]
    );
    let (st, d) = s.json(
        "POST",
        "/models/nlc/derivatives",
        &json!({"reduced_velocities": [6.0, 9.0]}),
    );
    assert_eq!(st, 200, "{d}");
    assert!(d["bands"]["H1"]["lower"].is_array());

    // The held-out 9-degree pitch record at v_r 9 (as tests/it/nonlinear.rs for the
    // superposed form).
    let req = json!({"reduced_velocities": [9.0], "heave_amplitudes": [0.5],
        "pitch_amplitudes": [9f64.to_radians()], "points_per_cycle": 64, "cycles": 2,
        "coupled_phases": []});
    let (_, held) = s.json("POST", "/reference/nonlinear-plate/records", &req);
    let record = held["records"][1].clone();
    let (st, h) = s.json("POST", "/models/nlc/harmonics", &json!({"record": record}));
    assert_eq!(st, 200, "{h}");
    let third = |x: &serde_json::Value| x["cm"][2].as_f64().unwrap();
    let model = &h["model"];
    let (e_cl, e_cm) = (
        model["nrmse_cl"].as_f64().unwrap(),
        model["nrmse_cm"].as_f64().unwrap(),
    );
    eprintln!(
        "coupled, held-out 9 deg pitch record: NRMSE C_L {e_cl:.4} C_M {e_cm:.4}, third C_M harmonic {:.4} vs {:.4}",
        third(&model["harmonics"]),
        third(&h["record"])
    );
    // Measured 1.59 % and 1.38 %, third harmonic +5.5 %, with the default lag state
    // (without, until 2026-12-21: 4.84 % and 5.46 %, +21 %): asserted at issue 12's
    // targets, 3 % and 15 %.
    assert!(e_cl < 0.03 && e_cm < 0.03, "NRMSE {e_cl} {e_cm}");
    let ratio = third(&model["harmonics"]) / third(&h["record"]);
    assert!((ratio - 1.0).abs() <= 0.15, "third C_M harmonic: {ratio}");
    // A held-out coupled record (9 degrees, heave at half the rule leading by 60 degrees,
    // v_r 9): the coupled model against Scanlan's linear model superposing each motion's
    // derivatives at its amplitude.
    let req = json!({"reduced_velocities": [9.0], "heave_amplitudes": [0.5],
        "pitch_amplitudes": [9f64.to_radians()], "points_per_cycle": 64, "cycles": 2,
        "coupled_phases": [std::f64::consts::FRAC_PI_3]});
    let (_, held) = s.json("POST", "/reference/nonlinear-plate/records", &req);
    let record = held["records"][2].clone();
    assert_eq!(record["motion"], "coupled");
    let (st, h) = s.json("POST", "/models/nlc/harmonics", &json!({"record": record}));
    assert_eq!(st, 200, "{h}");
    for c in ["cl", "cm"] {
        let key = format!("nrmse_{c}");
        let (m, l) = (
            h["model"][&key].as_f64().unwrap(),
            h["linear"][&key].as_f64().unwrap(),
        );
        eprintln!("coupled record, {c}: NRMSE model {m:.4}, linear {l:.4}");
        assert!(m < l, "{c}: model {m} vs linear {l}");
    }
    let st_json = crate::common::structure_json(0.005);
    let plate = aeroelm::aero::nonlinear_plate::NonlinearPlateRecords::default().section();
    let modal = crate::common::structure(0.005).modal("structure").unwrap();
    let u = 1.08 * plate.linear_onset(&modal, 50.0, 100.0, 1e-4).unwrap();
    let start_at = [0.0, 0.5f64.to_radians()];
    let reference = plate.respond(&modal, u, start_at, 4000.0, 0.025, 1);
    let peak = |x: &[f64]| {
        x[x.len() - 8000..]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let (ra, rh) = (peak(&reference.pitch), peak(&reference.heave));
    let req = json!({"structure": st_json, "wind_speed": u, "duration": 4000.0,
        "initial": {"heave": 0.0, "pitch": start_at[1]}, "every": 100});
    // Flutter of the coupled model (time domain, from a small pitch): the model's onset,
    // measured 78.11 m/s (+0.63 % against the section's 77.62; without lag states, the
    // default until 2026-12-21, 74.2 m/s, -4.4 %; BENCHMARKS.md), asserted at issue 12's
    // 1 %, with the heave mode's extrapolation said. From the default initial pitch (half
    // the largest trained, 6 degrees) the onset is the amplitude-dependent one.
    let body = json!({"structure": st_json, "initial_pitch": 0.6f64.to_radians()});
    let (st, f) = s.json("POST", "/models/nlc/flutter", &body);
    assert_eq!(st, 200, "{f}");
    let u_cr = f["critical_wind_speed"].as_f64().unwrap();
    let onset = u / 1.08;
    assert!((u_cr / onset - 1.0).abs() <= 0.01, "{u_cr} vs {onset}: {f}");
    // The interval, or why there is none (the bands may allow no flutter in the range).
    let w = f["warnings"].to_string();
    match serde_json::from_value::<[f64; 2]>(f["critical_wind_speed_interval"].clone()) {
        Ok([lo, hi]) => assert!(lo <= u_cr && u_cr <= hi, "{u_cr} in [{lo}, {hi}]"),
        Err(_) => assert!(w.contains("no interval"), "{w}"),
    }
    eprintln!(
        "coupled flutter from 0.6 degrees: {u_cr:.2} m/s, interval {}, {w}",
        f["critical_wind_speed_interval"]
    );
    assert!(
        w.contains("still-air heave mode") && w.contains("initial pitch of 0.0105"),
        "{w}"
    );
    let (st, f) = s.json(
        "POST",
        "/models/nlc/flutter",
        &json!({"structure": st_json}),
    );
    assert_eq!(st, 200, "{f}");
    let high = f["critical_wind_speed"].as_f64().unwrap();
    assert!(high > 1.05 * u_cr, "from 6 degrees: {high} vs {u_cr}");
    let bad = json!({"structure": st_json, "initial_pitch": 1.0});
    let (st, p) = s.json("POST", "/models/nlc/flutter", &bad);
    assert_eq!(st, 422, "{p}");
    assert!(
        p["detail"].as_str().unwrap().starts_with("/initial_pitch"),
        "{p}"
    );
    let (st, r) = s.json("POST", "/models/nlc/response", &req);
    assert_eq!(st, 200, "{r}");
    let c = &r["limit_cycle"];
    let (a, h) = (
        c["pitch_amplitude"].as_f64().unwrap(),
        c["heave_amplitude"].as_f64().unwrap(),
    );
    eprintln!(
        "coupled limit cycle at {u:.2} m/s: pitch {:.3} deg vs {:.3} ({:+.1} %), heave {h:.3} m vs {rh:.3} ({:+.1} %)",
        a.to_degrees(),
        ra.to_degrees(),
        100.0 * (a / ra - 1.0),
        100.0 * (h / rh - 1.0)
    );
    // The heave mode (0.1 Hz) sits at v_r 27 at this speed, beyond the records' 15.5:
    // said, not hidden (BENCHMARKS.md: records to v_r 26 bring this limit cycle within
    // the targets).
    let w = r["warnings"].to_string();
    assert!(
        w.contains("still-air heave mode") && w.contains("v_r 27.04"),
        "{w}"
    );
    assert!(!w.contains("pitch mode"), "{w}");
    // The superposed form's caveat is not this form's.
    assert!(!w.contains("superposed model"), "{w}");
    assert!((h / rh - 1.0).abs() <= 0.15, "heave {h} vs {rh}");
    assert!((a / ra - 1.0).abs() <= 0.1, "pitch {a} vs {ra}");
    // The cycle's intervals from the bands hold the model's own amplitudes, strictly
    // (bands of non-zero width), and the section's: the coupled form's held the
    // reference at every speed of `nonlinear_study` that had one (34 pitch, 22 heave;
    // BENCHMARKS.md, "Limit cycles with intervals from the bands").
    for (name, got, reference) in [("pitch", a, ra), ("heave", h, rh)] {
        let iv = &c[format!("{name}_amplitude_interval")];
        let [lo, hi] = [0, 1].map(|k| iv[k].as_f64().unwrap());
        eprintln!("  {name} interval [{lo:.4}, {hi:.4}]");
        assert!(lo < got && got < hi, "{name}: {lo} < {got} < {hi}");
        assert!(
            lo <= reference && reference <= hi,
            "{name}: {lo} <= {reference} <= {hi}"
        );
    }
}
