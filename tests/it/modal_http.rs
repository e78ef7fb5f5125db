//! Whole-bridge flutter through the API: the IABSE files are complete `POST /flutter`
//! bodies; sections, stored models in modal space, diagrams as JSON and CSV, and the
//! refusals that name the field.

use crate::common::server::{config, scratch, start};
use serde_json::{Value, json};

pub(crate) fn body(name: &str) -> Value {
    let path = format!(
        "{}/tests/it/fixtures/iabse/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_full_bridge_answers_its_critical_speed_mode_and_diagram() {
    let dir = scratch("modal");
    let s = start(&dir, config(None, 8 << 20));
    let b = body("2a");
    let (st, r) = s.json("POST", "/flutter", &b);
    assert_eq!(st, 200, "{r}");
    let u = r["critical_wind_speed"].as_f64().unwrap();
    assert!((u - 69.854).abs() < 0.01, "{u}");
    assert_eq!(r["critical_mode"], 8);
    assert_eq!(r["method"], "frequency-domain");
    let modes = r["diagram"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 12);
    let speeds = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    assert_eq!(
        speeds(&r["diagram"]["wind_speeds"]),
        speeds(&b["diagram"]["wind_speeds"])
    );
    let f9 = modes[8]["frequency"][0].as_f64().unwrap();
    assert!((f9 - 0.2742).abs() < 1e-4, "{f9}");
    // The same diagram as CSV: a header, one row per wind speed, two columns per mode.
    let (st, ct, csv) = s.call(
        "POST",
        "/flutter",
        Some(&b.to_string()),
        &[("content-type", "application/json"), ("accept", "text/csv")],
    );
    assert_eq!((st, ct.as_str()), (200, "text/csv"), "{csv}");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 6);
    assert!(lines[0].starts_with("wind_speed,mode0_frequency,mode0_damping_ratio"));
    assert_eq!(lines[1].split(',').count(), 1 + 2 * 12);
    let cell: f64 = lines[1].split(',').nth(1 + 2 * 8).unwrap().parse().unwrap();
    assert_eq!(cell, f9, "CSV and JSON carry the same numbers");
    // Two sections with the same table, halves of the girder: the same bridge.
    let mut halves = b.clone();
    let table = b["derivatives"].clone();
    halves["modal"]["sections"] = json!([
        {"from": -1348.0, "to": 0.0, "derivatives": table},
        {"from": 0.0, "to": 1348.0, "derivatives": table},
    ]);
    halves.as_object_mut().unwrap().remove("diagram");
    let (st, r2) = s.json("POST", "/flutter", &halves);
    assert_eq!(st, 200, "{r2}");
    let u2 = r2["critical_wind_speed"].as_f64().unwrap();
    assert!((u2 - u).abs() < 0.01, "{u2} vs {u}");
    // Half the girder in still air (no section there) flutters later, and says so.
    halves["modal"]["sections"] = json!([{"from": -1348.0, "to": 0.0, "derivatives": table}]);
    let (st, r3) = s.json("POST", "/flutter", &halves);
    assert_eq!(st, 200, "{r3}");
    assert!(r3["critical_wind_speed"].as_f64().unwrap() > u);
    assert!(r3["warnings"].to_string().contains("no wind load"), "{r3}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stored_model_in_modal_space_agrees_with_its_two_dof_answer() {
    let dir = scratch("modal-model");
    let s = start(&dir, config(None, 8 << 20));
    let modal = body("11a")["modal"].clone();
    let structure = crate::common::structure_json(0.003);
    let (st, two) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"structure": structure, "method": "frequency-domain"}),
    );
    assert_eq!(st, 200, "{two}");
    let (st, multi) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"modal": modal}),
    );
    assert_eq!(st, 200, "{multi}");
    let (a, b) = (
        two["critical_wind_speed"].as_f64().unwrap(),
        multi["critical_wind_speed"].as_f64().unwrap(),
    );
    // Two solvers (quartic determinant, p-k) on the model's one extracted table.
    assert!((a - b).abs() < 0.05, "{a} vs {b}");
    assert_eq!(multi["critical_mode"], 1);
    // The 2-DOF structure with a diagram goes through the multimode solver too.
    let (st, d) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"structure": structure, "diagram": {"wind_speeds": [20, 40, 60]}}),
    );
    assert_eq!(st, 200, "{d}");
    assert_eq!(d["diagram"]["modes"].as_array().unwrap().len(), 2);
    assert!((d["critical_wind_speed"].as_f64().unwrap() - b).abs() < 0.01);
    // A section may name a stored model.
    let mut with_sections = modal.clone();
    with_sections["sections"] = json!([{"from": 0.0, "to": 1.0, "model": "flat-plate"}]);
    let table_form = json!({"section": {"width": 31.0, "air_density": 1.2},
        "derivatives": body("11a")["derivatives"], "modal": with_sections});
    let (st, r) = s.json("POST", "/flutter", &table_form);
    assert_eq!(st, 200, "{r}");
    assert!(
        (r["critical_wind_speed"].as_f64().unwrap() - b).abs() < 0.01,
        "{r}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The interval of a bridge answer's `key`, as `[low, high]`.
pub(crate) fn interval(r: &Value, key: &str) -> [f64; 2] {
    [0, 1].map(|k| r[key][k].as_f64().unwrap_or_else(|| panic!("{key}: {r}")))
}

/// The bundled model on the Great Belt bridge (12 modes): intervals from its bands that
/// hold Theodorsen's answer on the same bridge (the closed-form plate the model's records
/// come from, over the model's trained range, at the model's air density: IABSE's 11a
/// table lacks A3's still-air inertia term, pi / 64 x K^2, which moves this bridge's U_cr
/// by 0.25 %, from 82.81 to 83.01 m/s, more than the model's interval is wide), as its
/// 2-DOF intervals hold the section's. The girder's two halves from
/// the same model share its errors: the same intervals; a half from a table without
/// bands is named as adding no width.
#[test]
fn a_bridge_on_a_model_has_intervals_that_hold_theodorsens_answer() {
    let dir = scratch("modal-bands");
    let s = start(&dir, config(None, 8 << 20));
    let modal = body("2a")["modal"].clone();
    let (st, r) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"modal": modal}),
    );
    assert_eq!(st, 200, "{r}");
    let grid: Vec<f64> = (0..=156).map(|i| 1.5 + 0.1 * f64::from(i)).collect();
    let (st, theodorsen) = s.json(
        "POST",
        "/reference/flat-plate/derivatives",
        &json!({"reduced_velocities": grid}),
    );
    assert_eq!(st, 200, "{theodorsen}");
    let plate = json!({"section": {"width": 31.0, "air_density": 1.2},
        "derivatives": theodorsen, "modal": modal});
    let (st, oracle) = s.json("POST", "/flutter", &plate);
    assert_eq!(st, 200, "{oracle}");
    assert_eq!(
        (&r["critical_mode"], &oracle["critical_mode"]),
        (&json!(8), &json!(8))
    );
    for (key, point) in [
        ("critical_wind_speed_interval", "critical_wind_speed"),
        ("flutter_frequency_interval", "flutter_frequency"),
    ] {
        let [lo, hi] = interval(&r, key);
        let (x, want) = (r[point].as_f64().unwrap(), oracle[point].as_f64().unwrap());
        assert!(lo < x && x < hi, "{key}: {r}");
        assert!(
            lo <= want && want <= hi,
            "{key}: Theodorsen's {want} outside {r}"
        );
        // A band's width, not a blank cheque: within 1 % of the point.
        assert!(hi - lo < 0.02 * x, "{key}: {r}");
    }
    let [dlo, dhi] = interval(&r, "divergence_wind_speed_interval");
    let d = r["divergence_wind_speed"].as_f64().unwrap();
    assert!(dlo < d && d < dhi, "{r}");
    // The model's /derivatives answer on the grid its flutter reads (61 points over the
    // trained range), sent back as a table with its bands: the same intervals, to the bit.
    let table = s.flutter_table("flat-plate");
    let (st, from_table) = s.json(
        "POST",
        "/flutter",
        &json!({"section": {"width": 31.0, "air_density": 1.2}, "derivatives": table,
            "modal": modal}),
    );
    assert_eq!(st, 200, "{from_table}");
    for key in ["critical_wind_speed_interval", "flutter_frequency_interval"] {
        assert_eq!(from_table[key], r[key], "{key}: {from_table} against {r}");
    }
    // U_div is read at the top of the trained range, where the model's intervals are
    // widened (EDGE_INTERVAL_FACTOR); a table's given bands are read as given.
    let [tlo, thi] = interval(&from_table, "divergence_wind_speed_interval");
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b;
    assert!(
        close(dlo, d - 1.5 * (d - tlo)) && close(dhi, d + 1.5 * (thi - d)),
        "{r}"
    );
    let halves = |second: Value| {
        let mut m = modal.clone();
        m["sections"] = json!([{"from": -1348.0, "to": 0.0, "model": "flat-plate"}, second]);
        m
    };
    let (st, shared) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"modal": halves(json!({"from": 0.0, "to": 1348.0, "model": "flat-plate"}))}),
    );
    assert_eq!(st, 200, "{shared}");
    for key in [
        "critical_wind_speed_interval",
        "flutter_frequency_interval",
        "divergence_wind_speed_interval",
    ] {
        let (a, b) = (interval(&shared, key), interval(&r, key));
        for k in 0..2 {
            assert!(
                (a[k] / b[k] - 1.0).abs() < 1e-4,
                "{key}: {shared} against {r}"
            );
        }
    }
    let (st, mixed) = s.json(
        "POST",
        "/models/flat-plate/flutter",
        &json!({"modal": halves(json!({"from": 0.0, "to": 1348.0,
            "derivatives": body("11a")["derivatives"],
            "section": {"width": 31.0, "air_density": 1.2}}))}),
    );
    assert_eq!(st, 200, "{mixed}");
    assert!(
        mixed["warnings"]
            .to_string()
            .contains("no bands on modal/sections/1:"),
        "{mixed}"
    );
    let [lo, hi] = interval(&mixed, "critical_wind_speed_interval");
    let [wlo, whi] = interval(&r, "critical_wind_speed_interval");
    assert!(
        hi - lo < whi - wlo,
        "half the girder banded, a narrower interval: {mixed}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modal_requests_that_cannot_be_answered_name_the_field() {
    let dir = scratch("modal-bad");
    let s = start(&dir, config(None, 8 << 20));
    let b = body("11c");
    let structure = json!({"mass": 1.0, "inertia": 1.0, "heave_frequency": 0.1,
        "pitch_frequency": 0.2, "damping_ratio": 0.0});
    let edit = |f: &dyn Fn(&mut Value)| {
        let mut v = b.clone();
        f(&mut v);
        v
    };
    let cases: Vec<(&str, Value, u16, &str)> = vec![
        (
            "/flutter",
            edit(&|v| v["structure"] = structure.clone()),
            422,
            "/modal",
        ),
        (
            "/flutter",
            edit(&|v| {
                v.as_object_mut().unwrap().remove("modal");
            }),
            422,
            "/structure",
        ),
        (
            "/flutter",
            edit(&|v| v["modal"]["nodes"] = json!([0.0])),
            422,
            "/modal/nodes",
        ),
        (
            "/flutter",
            edit(&|v| v["modal"]["modes"][1]["vertical"] = json!([1.0])),
            422,
            "/modal/modes/1/vertical",
        ),
        (
            "/flutter",
            edit(&|v| v["modal"]["modes"][0]["frequency"] = json!(-1.0)),
            422,
            "/modal/modes/0/frequency",
        ),
        (
            "/flutter",
            edit(&|v| v["modal"]["sections"] = json!([{"from": 0.0, "to": 1.0}])),
            422,
            "/modal/sections/0/model",
        ),
        (
            "/flutter",
            edit(&|v| v["modal"]["sections"] = json!([{"from": 0.0, "to": 1.0, "model": "nope"}])),
            404,
            "nope",
        ),
        (
            "/flutter",
            edit(&|v| {
                v["modal"]["sections"] =
                    json!([{"from": 0.0, "to": 9.0, "derivatives": b["derivatives"]}])
            }),
            422,
            "/modal/sections/0",
        ),
        (
            "/flutter",
            edit(&|v| {
                let mut t = b["derivatives"].clone();
                t["bands"] = json!({"A2": {"lower": [1.0], "upper": [2.0]}});
                v["modal"]["sections"] = json!([{"from": 0.0, "to": 1.0, "derivatives": t}])
            }),
            422,
            "/modal/sections/0/derivatives/bands/A2/lower",
        ),
        (
            "/flutter",
            edit(&|v| v["diagram"]["wind_speeds"] = json!([30, 20])),
            422,
            "/diagram/wind_speeds/1",
        ),
        (
            "/flutter",
            edit(&|v| v["derivatives"]["Q7"] = json!([1.0])),
            422,
            "Q7",
        ),
        (
            "/flutter",
            edit(&|v| v["derivatives"]["H5"] = json!([1.0])),
            422,
            "/derivatives/H5",
        ),
        (
            "/models/flat-plate/flutter",
            json!({"modal": b["modal"], "method": "time-domain"}),
            422,
            "/method",
        ),
        (
            "/models/flat-plate/flutter",
            json!({"modal": b["modal"], "tolerance": 0.0}),
            422,
            "/tolerance",
        ),
    ];
    for (path, req, want, needle) in cases {
        let (st, ct, text) = s.call(
            "POST",
            path,
            Some(&req.to_string()),
            &[("content-type", "application/json")],
        );
        assert_eq!(
            (st, ct.as_str()),
            (want, "application/problem+json"),
            "{needle}: {text}"
        );
        assert!(text.contains(needle), "{needle} not in {text}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
