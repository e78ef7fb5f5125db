//! Hostile and careless input (issue 6, item 1): every malformed request is a 4xx problem
//! naming the field, never a 5xx or a dropped connection, and a model trained before the
//! battery answers the same prediction bit for bit after it.

use crate::common::server::{config, scratch, start};
use crate::common::structure_json;
use serde_json::{Value, json};

/// (method, path, body, content type, status, text the detail must contain)
type Case = (
    &'static str,
    String,
    String,
    &'static str,
    u16,
    &'static str,
);

fn record(motion: &str) -> Value {
    let x: Vec<f64> = (0..40).map(|i| 0.3 * (i as f64 * 0.3).sin()).collect();
    json!({"motion": motion, "wind_speed": 40.0, "dt": 0.1, "displacement": x, "lift": x, "moment": x})
}

fn train_body(mutate: impl Fn(&mut Value)) -> String {
    let mut b = json!({"section": {"width": 31.0, "air_density": 1.2},
                       "records": [record("heave"), record("pitch")],
                       "training": {"neurons": 20, "regularization": 0.01}});
    mutate(&mut b);
    b.to_string()
}

fn cases() -> Vec<Case> {
    const J: &str = "application/json";
    let p = |s: &str| s.to_string();
    let x16: Vec<f64> = (0..32).map(|i| 0.01 * i as f64).collect();
    let mut v: Vec<Case> = vec![
        ("POST", p("/models/deck/train"), p(""), J, 400, ""),
        ("POST", p("/models/deck/train"), p("{"), J, 400, ""),
        ("POST", p("/models/deck/train"), p("[]"), J, 422, ""),
        ("POST", p("/models/deck/train"), p("null"), J, 422, ""),
        ("POST", p("/models/deck/train"), train_body(|_| ()), "text/plain", 415, "Content-Type"),
        ("POST", p("/models/deck/train"), train_body(|b| b["section"]["width"] = json!("wide")), J, 422, "/section/width"),
        ("POST", p("/models/deck/train"), train_body(|b| b["section"]["width"] = json!(0.0)), J, 422, "section/width"),
        ("POST", p("/models/deck/train"), train_body(|b| b["section"]["air_density"] = json!(-1.2)), J, 422, "section/air_density"),
        ("POST", p("/models/deck/train"), train_body(|_| ()).replace("40.0", "1e999"), J, 400, ""),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][0]["dt"] = json!(0.0)), J, 422, "records/0/dt"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][1]["wind_speed"] = json!(-5.0)), J, 422, "records/1/wind_speed"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][0]["motion"] = json!("torsion")), J, 422, "records/0/motion"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][0]["displacement"] = json!([0.1, 0.2])), J, 422, "records/0/displacement"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][0]["displacement"] = json!([])), J, 422, "records/0/displacement"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"][0]["lift"] = json!([1.0, 2.0])), J, 422, "records/0/lift"),
        ("POST", p("/models/deck/train"), train_body(|b| { b["records"][0]["cl"] = b["records"][0]["lift"].clone(); b["records"][0]["cm"] = b["records"][0]["lift"].clone(); }), J, 422, "records/0/cl"),
        ("POST", p("/models/deck/train"), train_body(|b| { b["records"][0].as_object_mut().unwrap().remove("lift"); b["records"][0].as_object_mut().unwrap().remove("moment"); }), J, 422, "records/0/lift"),
        ("POST", p("/models/deck/train"), train_body(|b| { b["records"].as_array_mut().unwrap().pop(); }), J, 422, "no pitch records"),
        ("POST", p("/models/deck/train"), train_body(|b| b["records"] = json!([])), J, 422, "records"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"]["neurons"] = json!(0)), J, 422, "/training/neurons"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"]["neurons"] = json!(10_000_000)), J, 422, "/training/neurons"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"]["regularization"] = json!(-0.1)), J, 422, "/training/regularization"),
        // One fixed, the other selected: the fixed value is a one-value grid, named as given.
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"neurons": 0})), J, 422, "/training/neurons:"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"regularization": -1.0})), J, 422, "/training/regularization:"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"folds": 1})), J, 422, "/training/folds"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"ensemble": 0})), J, 422, "/training/ensemble"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"ensemble": 33})), J, 422, "/training/ensemble"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"] = json!({"neurons": "many"})), J, 422, "/training/neurons"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"]["features"] = json!("linear")), J, 422, "/training/features"),
        ("POST", p("/models/deck/train"), train_body(|b| b["training"]["selection_criterion"] = json!("mse")), J, 422, "/training/selection_criterion"),
        ("POST", p("/models/deck/train"), train_body(|b| b["bogus"] = json!(1)), J, 422, "bogus"),
        ("POST", p("/models/deck/train?width=31&air_density=1.2"), p("record,motion\nr1,heave\n"), "text/csv", 422, "CSV"),
        ("POST", p("/models/deck/train?width=31&air_density=1.2"), p(""), "text/csv", 422, "CSV"),
        ("POST", p("/models/..%2F..%2Fetc/train"), train_body(|_| ()), J, 422, "model id"),
        ("POST", format!("/models/{}/train", "x".repeat(300)), train_body(|_| ()), J, 422, "model id"),
        ("POST", p("/models/a%00b/train"), train_body(|_| ()), J, 422, "model id"),
        ("GET", p("/models/..."), p(""), J, 422, "model id"),
        ("GET", p("/models/unknown"), p(""), J, 404, "unknown"),
        ("DELETE", p("/models/unknown"), p(""), J, 404, "unknown"),
        ("GET", p("/jobs/nope"), p(""), J, 404, "nope"),
        ("GET", p("/models/flat-plate/predict"), p(""), J, 405, "Allow"),
        ("GET", p("/no/such/route"), p(""), J, 404, "no such route"),
        ("DELETE", p("/jobs/nope"), p(""), J, 404, "nope"),
        ("POST", p("/models/unknown/predict"), json!({"wind_speed": 40.0, "dt": 0.1, "heave": x16}).to_string(), J, 404, "unknown"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 40.0, "dt": 0.1}).to_string(), J, 422, "heave"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 40.0, "dt": 0.1, "heave": x16, "pitch": [0.0]}).to_string(), J, 422, "pitch"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 40.0, "dt": -0.1, "heave": x16}).to_string(), J, 422, "dt"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 1e300, "dt": 0.1, "heave": x16}).to_string(), J, 422, "wind_speed"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 40.0, "dt": 0.1, "heave": "lots"}).to_string(), J, 422, "/heave"),
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": [0.0]}).to_string(), J, 422, "reduced_velocities/0"),
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": [-3.0, 5.0]}).to_string(), J, 422, "reduced_velocities/0"),
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": []}).to_string(), J, 422, "reduced_velocities"),
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": [5.0], "pitch_amplitude": -1.0}).to_string(), J, 422, "pitch_amplitude"),
        // Found by schemathesis: denormal values gave NaN (null) derivatives.
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": [5e-324]}).to_string(), J, 422, "reduced_velocities/0"),
        ("POST", p("/models/flat-plate/derivatives"), json!({"reduced_velocities": [5.0], "heave_amplitude": 5e-324}).to_string(), J, 422, "heave_amplitude"),
        ("POST", p("/reference/flat-plate/derivatives"), json!({"reduced_velocities": [5e-324]}).to_string(), J, 422, "reduced_velocities/0"),
        ("POST", p("/models/flat-plate/flutter"), json!({}).to_string(), J, 422, "structure"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": {"mass": 1.0}}).to_string(), J, 422, "structure"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": {"mass": -22740.0, "inertia": 2.47e6, "heave_frequency": 0.1, "pitch_frequency": 0.278, "damping_ratio": 0.01}}).to_string(), J, 422, "structure/mass"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": structure_json(0.01), "wind_speed_range": [90.0, 60.0]}).to_string(), J, 422, "wind_speed_range"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": structure_json(0.01), "tolerance": 0.0}).to_string(), J, 422, "tolerance"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": structure_json(0.01), "method": "guess"}).to_string(), J, 422, "/method"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01)}).to_string(), J, 422, "/model"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "model": "unknown"}).to_string(), J, 404, "unknown"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "section": {"width": 31.0, "air_density": 1.2},
            "derivatives": {"reduced_velocity": [3.0, 2.0, 4.0, 5.0], "H1": [0,0,0,0], "H2": [0,0,0,0], "H3": [0,0,0,0], "H4": [0,0,0,0],
                            "A1": [0,0,0,0], "A2": [0,0,0,0], "A3": [0,0,0,0], "A4": [0,0,0]}}).to_string(), J, 422, "derivatives/reduced_velocity/1"),
        ("POST", p("/compare"), json!({"reference": [1.0, 2.0], "candidate": [1.0], "dt": 0.1}).to_string(), J, 422, "candidate"),
        ("POST", p("/compare"), json!({"reference": x16, "candidate": x16, "dt": 0.0}).to_string(), J, 422, "dt"),
        ("POST", p("/reference/flat-plate/records"), json!({"width": 6e235}).to_string(), J, 422, "width"),
        ("POST", p("/reference/flat-plate/records"), json!({"cycles": 10_000_000}).to_string(), J, 422, "cycles"),
        ("POST", p("/reference/flat-plate/derivatives"), json!({"reduced_velocities": ["fast"]}).to_string(), J, 422, "reduced_velocities"),
        // Fields of another request form, unknown query keys and table columns: named, never ignored.
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": structure_json(0.01), "model": "flat-plate"}).to_string(), J, 422, "/model"),
        ("POST", p("/models/flat-plate/flutter"), json!({"structure": structure_json(0.01), "derivatives": {}}).to_string(), J, 422, "/derivatives"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "model": "flat-plate", "derivatives": {}}).to_string(), J, 422, "/model"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "section": {"width": 31.0, "air_density": 1.2}, "derivatives": {}, "method": "time-domain"}).to_string(), J, 422, "/method"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "section": {"width": 31.0, "air_density": 1.2}, "derivatives": {}, "tolerance": 0.1}).to_string(), J, 422, "/tolerance"),
        ("POST", p("/flutter"), json!({"structure": structure_json(0.01), "section": {"width": 31.0, "air_density": 1.2}, "derivatives": {"H11": []}}).to_string(), J, 422, "/derivatives/H11"),
        ("POST", p("/models/deck/train?width=31&air_density=1.2&motion=heave"), p("record,motion\n"), "text/csv", 422, "/query/motion"),
        ("POST", p("/models/deck/train?width=31&air_density=1.2&seed=-1"), p("record,motion\n"), "text/csv", 422, "/query/seed"),
        ("POST", p("/models/deck/train?width=31"), train_body(|_| ()), J, 422, "/query"),
        ("POST", p("/models/flat-plate/predict"), json!({"wind_speed": 40.0, "dt": 0.1, "heav": x16}).to_string(), J, 422, "heav"),
        ("POST", p("/models/deck/train"), train_body(|b| b["section"]["depth"] = json!(3.0)), J, 422, "depth"),
        ("POST", p("/no/such/route"), p("{}"), J, 404, "route"),
    ];
    v.shrink_to_fit();
    v
}

#[test]
fn a_battery_of_malformed_requests_is_answered_4xx_and_harms_nothing() {
    let dir = scratch("hostile");
    let s = start(&dir, config(None, 1 << 20));
    let pred = json!({"wind_speed": 35.0, "dt": 0.2, "heave": (0..64).map(|i| 0.4 * (i as f64 * 0.25).sin()).collect::<Vec<_>>(),
                      "pitch": (0..64).map(|i| 0.02 * (i as f64 * 0.25 + 1.0).sin()).collect::<Vec<_>>()});
    let (st, before) = s.json("POST", "/models/flat-plate/predict", &pred);
    assert_eq!(st, 200);
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    for (method, path, body, ct, want, needle) in &cases {
        let (st, got_ct, text) = s.call(method, path, Some(body), &[("content-type", ct)]);
        assert_eq!(st, *want, "{method} {path}: {text}");
        assert_eq!(
            got_ct, "application/problem+json",
            "{method} {path}: {text}"
        );
        let p: Value =
            serde_json::from_str(&text).unwrap_or_else(|e| panic!("{method} {path}: {e}: {text}"));
        assert_eq!(p["status"], *want);
        let all = format!("{} {}", p["detail"], p["errors"]);
        assert!(
            all.contains(needle),
            "{method} {path}: {needle:?} not in {all}"
        );
    }
    // Body over the limit (1 MiB here).
    let big = json!({"reference": vec![1.0; 200_000], "candidate": vec![1.0; 200_000], "dt": 0.1})
        .to_string();
    let (st, ct, _) = s.call(
        "POST",
        "/compare",
        Some(&big),
        &[("content-type", "application/json")],
    );
    assert_eq!((st, ct.as_str()), (413, "application/problem+json"));
    // Nothing broke: the same prediction, bit for bit.
    let (st, after) = s.json("POST", "/models/flat-plate/predict", &pred);
    assert_eq!(st, 200);
    assert_eq!(before, after);
    assert_eq!(
        s.json("GET", "/models", &Value::Null).1["models"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    eprintln!(
        "{} malformed requests, all 4xx problem+json",
        cases.len() + 1
    );
    let _ = std::fs::remove_dir_all(&dir);
}
