//! Static divergence through the API: Theodorsen's plate on a low torsional frequency
//! (f_a 0.1 Hz below f_h 0.278 Hz) has no flutter but diverges at its static limit,
//! 32.81 m/s (C_M = (pi / 2) a about mid-chord); every flutter answer says so, from a
//! table, in modal form and from a stored model, and a structure that flutters first
//! gets the number without the warning; a response past it settles on a static
//! deflection, which is no limit cycle.

use crate::common::server::{Server, config, scratch, start};
use serde_json::{Value, json};

/// The structure: the reference case with its two frequencies swapped.
fn low_torsion() -> Value {
    json!({"mass": 22740.0, "inertia": 2.47e6, "heave_frequency": 0.278,
        "pitch_frequency": 0.1, "damping_ratio": 0.01})
}

/// U_div read at the table's largest v_r on the plate: the static limit times
/// sqrt((pi / 2) / (K^2 A3)), K^2 A3 from Theodorsen's closed form.
fn plate_reading(v_r: f64) -> f64 {
    let k = 2.0 * std::f64::consts::PI / v_r;
    let a3 = aeroelm::aero::theodorsen::flat_plate_derivatives(v_r).A3;
    plate_limit() * (std::f64::consts::PI / 2.0 / (k * k * a3)).sqrt()
}

/// The plate's static limit for [`low_torsion`]: C_M = (pi / 2) a against I omega_a^2
/// (32.81 m/s).
fn plate_limit() -> f64 {
    let pi = std::f64::consts::PI;
    (4.0 * 2.47e6 * (0.2 * pi).powi(2) / (pi * 1.2 * 31.0f64.powi(2))).sqrt()
}

/// Theodorsen's derivatives at the reduced velocities `v_r`, from the server.
fn plate_table(s: &Server, v_r: Vec<f64>) -> Value {
    let (st, table) = s.json(
        "POST",
        "/reference/flat-plate/derivatives",
        &json!({"reduced_velocities": v_r}),
    );
    assert_eq!(st, 200, "{table}");
    table
}

fn divergence(r: &Value) -> f64 {
    r["divergence_wind_speed"]
        .as_f64()
        .unwrap_or_else(|| panic!("{r}"))
}

#[test]
fn a_table_without_flutter_answers_its_divergence() {
    let dir = scratch("divergence-table");
    let s = start(&dir, config(None, 8 << 20));
    let table = plate_table(&s, (1..=60).map(f64::from).collect());
    let section = json!({"width": 31.0, "air_density": 1.2});
    let body = json!({"section": section, "derivatives": table, "structure": low_torsion()});
    let (st, r) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{r}");
    assert_eq!(r["critical_wind_speed"], Value::Null, "{r}");
    // The eigenproblem on the table's own A3 at v_r 60 (a spline through the closed
    // form's values, exact at its nodes): to rounding.
    let want = plate_reading(60.0);
    assert!(
        (divergence(&r) - want).abs() < 1e-6,
        "{} against {want}",
        divergence(&r)
    );
    assert!(
        r["warnings"]
            .to_string()
            .contains("static divergence at 34.42 m/s"),
        "{r}"
    );
    // Its plot marks the divergence where there is no U_cr to mark.
    let svg = s.svg("POST", "/flutter", &body);
    assert!(svg.contains("static divergence 34.42 m/s"), "{svg}");
    // The same structure in modal form (the p-k solver loses the torsion mode there).
    let modal = json!({"nodes": [0.0, 1.0], "modes": [
        {"frequency": 0.278, "damping_ratio": 0.01, "generalized_mass": 22740.0,
            "vertical": [1.0, 1.0]},
        {"frequency": 0.1, "damping_ratio": 0.01, "generalized_mass": 2.47e6,
            "torsion": [1.0, 1.0]}]});
    let body = json!({"section": section, "derivatives": table, "modal": modal});
    let (st, m) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{m}");
    assert_eq!(m["critical_wind_speed"], Value::Null, "{m}");
    assert!((divergence(&m) - want).abs() < 1e-6, "{m}");
    assert!(
        m["warnings"].to_string().contains("static divergence"),
        "{m}"
    );
    // The reference case flutters at 79.08 m/s, long before it would diverge (91.2 m/s
    // at the limit): the number, no warning.
    let body = json!({"section": section, "derivatives": table,
        "structure": crate::common::structure_json(0.01)});
    let (st, r) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{r}");
    assert!(divergence(&r) > 91.0, "{r}");
    assert!(!r["warnings"].to_string().contains("divergence"), "{r}");
    // Its V-f / V-g figure marks U_cr and, when the diagram reaches it, the divergence
    // too (beyond the plotted speeds the answer alone gives it).
    let u_div = divergence(&r);
    for (speeds, both) in [
        (vec![60.0, 70.0, 80.0, 85.0], false),
        (vec![60.0, 80.0, 100.0], true),
    ] {
        let mut body = body.clone();
        body["diagram"] = json!({"wind_speeds": speeds});
        let svg = s.svg("POST", "/flutter", &body);
        assert!(svg.contains("U_cr = 79.08 m/s"), "{svg}");
        let marked = svg.contains(&format!("static divergence {u_div:.2} m/s"));
        assert_eq!(marked, both, "{speeds:?}: {svg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_model_answers_divergence_in_either_method() {
    let dir = scratch("divergence-model");
    let s = start(&dir, config(None, 8 << 20));
    let mut found = Vec::new();
    for method in ["frequency-domain", "time-domain"] {
        let (st, r) = s.json(
            "POST",
            "/models/flat-plate/flutter",
            &json!({"structure": low_torsion(), "method": method}),
        );
        assert_eq!(st, 200, "{r}");
        assert!(
            r["warnings"].to_string().contains("static divergence"),
            "{r}"
        );
        found.push((divergence(&r), r));
    }
    // Read at the top of the bundled model's trained range, v_r 17.1, from its own
    // derivatives: its K^2 A3 within 1 % of Theodorsen's there (the transfer functions'
    // errors at the range's end, README), so U_div within 0.5 %.
    let want = plate_reading(17.1);
    let (u, fd) = &found[0];
    assert!((u / want - 1.0).abs() < 5e-3, "{u} against {want}");
    assert_eq!(fd["critical_wind_speed"], Value::Null, "{fd}");
    // The time domain's runs grow (a static drift): its answer says what that may be.
    // Its interval from the bands holds the model's reading and Theodorsen's.
    let interval = |r: &Value| -> [f64; 2] {
        serde_json::from_value(r["divergence_wind_speed_interval"].clone()).expect("[lo, hi]")
    };
    let [lo, hi] = interval(fd);
    assert!(
        lo < *u && *u < hi && lo < want && want < hi,
        "{u}, {want} in [{lo}, {hi}]"
    );
    assert!(hi - lo < 0.05 * u, "[{lo}, {hi}]");
    let (u_td, td) = &found[1];
    assert_eq!(u_td, u, "one model, one table");
    assert_eq!(interval(td), [lo, hi]);
    assert!(td["critical_wind_speed"].as_f64().is_some(), "{td}");
    assert!(
        td["warnings"]
            .to_string()
            .contains("may be that divergence"),
        "{td}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Past divergence (the bundled model's time domain: 34.45 m/s) a response from a small
/// pitch drifts to a static deflection and stays there: an equilibrium, not a limit
/// cycle, and beyond the trained pitch (0.052 rad) the answer says it is extrapolated.
#[test]
fn a_response_past_divergence_settles_on_a_static_deflection() {
    let dir = scratch("divergence-response");
    let s = start(&dir, config(None, 8 << 20));
    let body = json!({"structure": low_torsion(), "wind_speed": 36.0, "duration": 120.0,
        "initial": {"heave": 0.0, "pitch": 0.02}});
    let (st, r) = s.json("POST", "/models/flat-plate/response", &body);
    assert_eq!(st, 200, "{r}");
    assert_eq!(r["limit_cycle"], Value::Null, "{r}");
    let pitch = r["static_deflection"]["pitch"]
        .as_f64()
        .unwrap_or_else(|| panic!("{r}"));
    let last = r["pitch"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .as_f64()
        .unwrap();
    assert!(
        pitch > 0.052 && (pitch - last).abs() < 1e-3,
        "{pitch} against {last}"
    );
    let warnings = r["warnings"].to_string();
    assert!(
        warnings.contains("static deflection") && warnings.contains("extrapolated"),
        "{r}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// With the section's static moment slope given (the plate's pi / 2), divergence is read
/// at the static limit, not 15 % late from a table that ends at v_r 17: the table's
/// 2-DOF and modal forms, a bridge section's own slopes, and a stored model (whose bands
/// then give no U_div interval: they are not the slope's). Bad slopes are 422s that name
/// the field.
#[test]
fn given_static_slopes_read_divergence_at_the_static_limit() {
    let dir = scratch("divergence-slopes");
    let s = start(&dir, config(None, 8 << 20));
    let table = plate_table(&s, (2..=17).map(f64::from).collect());
    let section = json!({"width": 31.0, "air_density": 1.2});
    let slopes = json!({"moment": std::f64::consts::FRAC_PI_2});
    let limit = plate_limit();
    let mut body = json!({"section": section, "derivatives": table, "structure": low_torsion()});
    let (_, read) = s.json("POST", "/flutter", &body);
    assert!(divergence(&read) > 1.14 * limit, "{read}");
    body["static_slopes"] = slopes.clone();
    let (st, r) = s.json("POST", "/flutter", &body);
    assert_eq!(st, 200, "{r}");
    assert!((divergence(&r) / limit - 1.0).abs() < 1e-9, "{r}");
    assert!(
        r["warnings"]
            .to_string()
            .contains("from the given static moment slopes"),
        "{r}"
    );
    let modes = json!([
        {"frequency": 0.278, "damping_ratio": 0.01, "generalized_mass": 22740.0,
            "vertical": [1.0, 1.0]},
        {"frequency": 0.1, "damping_ratio": 0.01, "generalized_mass": 2.47e6,
            "torsion": [1.0, 1.0]}]);
    let whole = json!({"section": section, "derivatives": table, "static_slopes": slopes,
        "modal": {"nodes": [0.0, 1.0], "modes": modes}});
    let per_section = json!({"section": section, "derivatives": table,
        "modal": {"nodes": [0.0, 1.0], "modes": modes, "sections": [
            {"from": 0.0, "to": 1.0, "derivatives": table, "static_slopes": slopes}]}});
    for body in [&whole, &per_section] {
        let (st, m) = s.json("POST", "/flutter", body);
        assert_eq!(st, 200, "{m}");
        assert!((divergence(&m) / limit - 1.0).abs() < 1e-6, "{m}");
    }
    let refused = |body: &Value, pointer: &str| {
        let (st, p) = s.json("POST", "/flutter", body);
        assert_eq!(st, 422, "{p}");
        assert_eq!(p["errors"][0]["pointer"], pointer, "{p}");
    };
    let mut both = per_section.clone();
    both["static_slopes"] = slopes.clone();
    refused(&both, "/static_slopes");
    let mut steep = per_section.clone();
    steep["modal"]["sections"][0]["static_slopes"] = json!({"moment": 1.0, "lift": 2e3});
    refused(&steep, "/modal/sections/0/static_slopes/lift");
    let mut bad = body.clone();
    bad["static_slopes"] = json!({"moment": "steep"});
    refused(&bad, "/static_slopes/moment");
    bad["static_slopes"] = json!({"moment": 1.0, "lift": -1e300});
    refused(&bad, "/static_slopes/lift");
    bad["static_slopes"] = json!({"moment": 1.0, "pitch": 2.0});
    refused(&bad, "/static_slopes/pitch");
    // A stored model: the reading from its derivatives has an interval, the given slope
    // none.
    let model = |extra: Value| {
        let mut body = json!({"structure": low_torsion(), "method": "frequency-domain"});
        body.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        let (st, r) = s.json("POST", "/models/flat-plate/flutter", &body);
        assert_eq!(st, 200, "{r}");
        r
    };
    let read = model(json!({}));
    assert!(read["divergence_wind_speed_interval"].is_array(), "{read}");
    let given = model(json!({"static_slopes": slopes}));
    assert!((divergence(&given) / limit - 1.0).abs() < 1e-9, "{given}");
    assert_eq!(
        given["divergence_wind_speed_interval"],
        Value::Null,
        "{given}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
