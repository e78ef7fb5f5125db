//! The HTTP API over a real listener (127.0.0.1:0): training, restart with the store
//! intact, problem bodies, auth, jobs, CSV bodies (the reads: `http_bundled`; the
//! limits: `http_limits`).

use crate::common::server::{config, scratch, start};
use crate::common::structure_json;
use serde_json::{Value, json};

#[test]
fn train_retrain_delete_and_restart_with_the_store_intact() {
    let dir = scratch("train");
    let s = start(&dir, config(Some("s3cret"), 64 << 20));
    let spec = json!({"reduced_velocities": [3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0],
                     "heave_amplitudes": [0.31, 0.93], "pitch_amplitudes": [0.02, 0.05], "cycles": 2});
    let (st, mut body) = s.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200, "{body}");
    body["training"] = json!({"neurons": 80, "regularization": 0.01, "seed": 3});
    let text = body.to_string();
    let auth = [
        ("content-type", "application/json"),
        ("authorization", "Bearer s3cret"),
    ];
    let (st, _, p) = s.call(
        "POST",
        "/models/deck-1/train",
        Some(&text),
        &[("content-type", "application/json")],
    );
    assert_eq!(st, 401, "{p}");
    let (st, _, p) = s.call(
        "POST",
        "/models/deck-1/train",
        Some(&text),
        &[
            ("content-type", "application/json"),
            ("authorization", "Bearer wrong"),
        ],
    );
    assert_eq!(st, 401, "{p}");
    let (st, _, p) = s.call("POST", "/models/deck-1/train", Some(&text), &auth);
    assert_eq!(st, 201, "{p}");
    let v: Value = serde_json::from_str(&p).unwrap();
    assert_eq!(v["version"], 1);
    assert_eq!(v["components"]["cl_h"]["neurons"], 80);
    assert_eq!(v["features"], "plain");
    // The retraining with homogeneous features: its summary says so, and the restart
    // below reads it back from the file with them.
    body["training"]["features"] = json!("homogeneous");
    let (st, _, p) = s.call(
        "POST",
        "/models/deck-1/train",
        Some(&body.to_string()),
        &auth,
    );
    assert_eq!(st, 201);
    let v: Value = serde_json::from_str(&p).unwrap();
    assert_eq!(
        (v["version"].as_u64(), v["features"].as_str()),
        (Some(2), Some("homogeneous"))
    );
    let pred = json!({"wind_speed": 30.0, "dt": 0.3, "pitch": (0..40).map(|i| 0.03 * (i as f64 * 0.4).sin()).collect::<Vec<_>>()});
    let (st, before) = s.json("POST", "/models/deck-1/predict", &pred);
    assert_eq!(st, 200);
    // Fixed neurons and regularisation: no held-out groups, so no force bands.
    assert!(before["band_half_widths"].is_null(), "{before}");
    drop(s);

    // Restart on the same folder: both models back, the prediction unchanged.
    let s = start(&dir, config(Some("s3cret"), 64 << 20));
    let (_, list) = s.json("GET", "/models", &Value::Null);
    assert_eq!(list["models"].as_array().unwrap().len(), 2);
    let (_, after) = s.json("POST", "/models/deck-1/predict", &pred);
    assert_eq!(before, after);
    assert!(
        after["warnings"]
            .to_string()
            .contains("homogeneous hidden features")
    );
    let (st, _, _) = s.call("DELETE", "/models/deck-1", None, &[]);
    assert_eq!(st, 401);
    let (st, _, _) = s.call(
        "DELETE",
        "/models/deck-1",
        None,
        &[("authorization", "Bearer s3cret")],
    );
    assert_eq!(st, 204);
    assert_eq!(s.call("GET", "/models/deck-1", None, &[]).0, 404);
    assert!(!s.dir.join("deck-1.aeroelm").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn faults_of_the_request_are_problem_details() {
    let dir = scratch("faults");
    let s = start(&dir, config(None, 4096));
    let problem = |st: u16, ct: &str, body: &str, want: u16| {
        assert_eq!(st, want, "{body}");
        assert_eq!(ct, "application/problem+json", "{body}");
        serde_json::from_str::<Value>(body).unwrap()
    };
    let json_ct = [("content-type", "application/json")];
    let (st, ct, b) = s.call("GET", "/models/nope", None, &[]);
    problem(st, &ct, &b, 404);
    let (st, ct, b) = s.call("POST", "/models/flat-plate/predict", Some("{"), &json_ct);
    problem(st, &ct, &b, 400);
    let (st, ct, b) = s.call(
        "POST",
        "/models/flat-plate/predict",
        Some("{}"),
        &[("content-type", "text/plain")],
    );
    problem(st, &ct, &b, 415);
    let (st, ct, b) = s.call(
        "POST",
        "/models/flat-plate/predict",
        Some(r#"{"wind_speed": -1, "dt": 0.1, "heave": []}"#),
        &json_ct,
    );
    let p = problem(st, &ct, &b, 422);
    assert_eq!(p["errors"][0]["pointer"], "/wind_speed");
    let (st, ct, b) = s.call(
        "POST",
        "/models/flat-plate/predict",
        Some(r#"{"wind_speed": 1e999, "dt": 0.1}"#),
        &json_ct,
    );
    assert!(st == 400 || st == 422, "{st} {b}");
    problem(st, &ct, &b, st);
    let big = format!(
        "{{\"reference\": [{}], \"candidate\": [], \"dt\": 0.1}}",
        vec!["1.0"; 2000].join(",")
    );
    let (st, ct, b) = s.call("POST", "/compare", Some(&big), &json_ct);
    problem(st, &ct, &b, 413);
    let (st, ct, b) = s.call(
        "POST",
        "/compare",
        Some(r#"{"reference": [1,2,3], "candidate": [1,2], "dt": 0.1}"#),
        &json_ct,
    );
    problem(st, &ct, &b, 422);
    let (st, ct, b) = s.call(
        "POST",
        "/models/flat-plate/flutter",
        Some(&json!({"structure": {"mass": -1.0, "inertia": 1.0, "heave_frequency": 0.1, "pitch_frequency": 0.2, "damping_ratio": 0.0}}).to_string()),
        &json_ct,
    );
    let p = problem(st, &ct, &b, 422);
    assert_eq!(p["errors"][0]["pointer"], "/structure/mass");
    let (st, ct, b) = s.call(
        "POST",
        "/models/flat-plate/flutter",
        Some(
            &json!({"structure": structure_json(0.01), "wind_speed_range": [90.0, 70.0]})
                .to_string(),
        ),
        &json_ct,
    );
    let p = problem(st, &ct, &b, 422);
    assert_eq!(p["errors"][0]["pointer"], "/wind_speed_range");
    let (st, ct, b) = s.call(
        "POST",
        "/reference/flat-plate/derivatives",
        Some(r#"{"reduced_velocities": [0]}"#),
        &json_ct,
    );
    let p = problem(st, &ct, &b, 422);
    assert_eq!(p["errors"][0]["pointer"], "/reduced_velocities/0");
    let (st, ct, b) = s.call("GET", "/models/..%2Fetc", None, &[]);
    problem(st, &ct, &b, 422);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn async_jobs_can_be_polled_and_cancelled() {
    let dir = scratch("jobs");
    let s = start(&dir, config(None, 64 << 20));
    let spec = json!({"reduced_velocities": [3.0, 5.0, 7.0, 9.0, 11.0, 13.0], "cycles": 2});
    let (_, mut body) = s.json("POST", "/reference/flat-plate/records", &spec);
    body["training"] = json!({"neurons": 60, "regularization": 0.01});
    let id = s.start_job("/models/deck-2/train", &body.to_string());
    let view = s.poll_job(&id, 600, 50, |st| st == "succeeded" || st == "failed");
    assert_eq!(view["kind"], "train");
    assert_eq!(view["status"], "succeeded", "{view}");
    assert_eq!(view["progress"], 1.0);
    assert_eq!(view["result"]["id"], "deck-2");
    assert_eq!(s.call("GET", "/models/deck-2", None, &[]).0, 200);

    // A flutter search cancelled at once ends cancelled (or, if it won the race, succeeded).
    let req = json!({"structure": structure_json(0.01)}).to_string();
    let id = s.start_job("/models/flat-plate/flutter", &req);
    assert_eq!(s.call("DELETE", &format!("/jobs/{id}"), None, &[]).0, 200);
    let view = s.poll_job(&id, 600, 20, |st| st != "running" && st != "queued");
    assert!(
        view["status"] == "cancelled" || view["status"] == "succeeded",
        "{view}"
    );
    let (_, list) = s.json("GET", "/jobs", &Value::Null);
    assert_eq!(list["jobs"].as_array().unwrap().len(), 2);
    assert_eq!(s.call("GET", "/jobs/job-999", None, &[]).0, 404);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn csv_train_bodies() {
    use aeroelm::aero::flat_plate::FlatPlateRecords;
    let dir = scratch("csv");
    let s = start(&dir, config(None, 64 << 20));
    let spec = FlatPlateRecords {
        reduced_velocities: vec![3.0, 5.0, 7.0, 9.0, 11.0, 13.0],
        cycles: 2,
        ..FlatPlateRecords::default()
    };
    let mut csv = String::from("record,motion,wind_speed,time,displacement,lift,moment\n");
    for (k, r) in spec.generate().unwrap().iter().enumerate() {
        for i in 0..r.displacement.len() {
            csv.push_str(&format!(
                "r{k},{},{},{},{},{},{}\n",
                r.motion,
                r.wind_speed,
                i as f64 * r.dt,
                r.displacement[i],
                r.lift.as_ref().unwrap()[i],
                r.moment.as_ref().unwrap()[i]
            ));
        }
    }
    let csv_ct = [("content-type", "text/csv")];
    let (st, _, b) = s.call(
        "POST",
        "/models/csv-deck/train?width=31&air_density=1.2&neurons=50&regularization=0.01",
        Some(&csv),
        &csv_ct,
    );
    assert_eq!(st, 201, "{b}");
    let v: Value = serde_json::from_str(&b).unwrap();
    assert_eq!(v["components"]["cm_a"]["neurons"], 50);
    assert_eq!(v["rows"]["heave"], 6 * 3 * 40);
    assert_eq!(
        v["lag_poles"],
        serde_json::json!([0.45]),
        "the default pole"
    );
    // An empty `lag_poles` is none: networks of the instantaneous motion alone.
    let (st, _, b) = s.call(
        "POST",
        "/models/csv-plain/train?width=31&air_density=1.2&neurons=50&regularization=0.01&lag_poles=",
        Some(&csv),
        &csv_ct,
    );
    assert_eq!(st, 201, "{b}");
    let v: Value = serde_json::from_str(&b).unwrap();
    assert_eq!(v["lag_poles"], serde_json::json!([]));
    let (st, ct, b) = s.call(
        "POST",
        "/models/csv-deck/train?width=31",
        Some(&csv),
        &csv_ct,
    );
    assert_eq!((st, ct.as_str()), (422, "application/problem+json"), "{b}");
    assert!(b.contains("/query/air_density"));
    let broken = csv.replacen("displacement", "displ", 1);
    let (st, _, b) = s.call(
        "POST",
        "/models/csv-deck/train?width=31&air_density=1.2",
        Some(&broken),
        &csv_ct,
    );
    assert_eq!(st, 422, "{b}");
    assert!(b.contains("displacement"), "{b}");
    let (st, _, _) = s.call(
        "POST",
        "/models/csv-deck/train?width=31&air_density=1.2",
        Some(&csv),
        &[("content-type", "text/plain")],
    );
    assert_eq!(st, 415);
    let _ = std::fs::remove_dir_all(&dir);
}
