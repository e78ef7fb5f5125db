//! The real binary: SIGTERM drains (readiness 503 first, then exit 0), and its logs never
//! hold the bearer token or record data.

#![cfg(unix)]

use crate::common::process::{spawn, status};
use crate::common::{BUNDLED_FILE, fresh_dir};
use serde_json::{Value, json};
use std::process::Command;
use std::time::{Duration, Instant};

fn sigterm(p: &crate::common::process::Process) {
    let ok = Command::new("kill")
        .args(["-TERM", &p.child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn sigterm_drains_then_exits_cleanly() {
    let ws = fresh_dir("sigterm");
    let models = ws.join("models");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::copy(BUNDLED_FILE, models.join("flat-plate.aeroelm")).unwrap();
    let p = spawn(&models, &["--drain-seconds", "1"], &ws.join("log"));
    // An in-flight request that outlasts the 1 s drain: a synchronous training (~2.5 s).
    let spec = json!({"reduced_velocities": (0..24).map(|i| 2.0 + 0.5 * i as f64).collect::<Vec<_>>(),
                      "points_per_cycle": 40, "cycles": 4});
    let (st, mut body) = p.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200);
    body["training"] = json!({"neurons": 2000, "regularization": 1e-3});
    let text = body.to_string();
    let in_flight = std::thread::scope(|scope| {
        let request = scope.spawn(|| {
            let start = Instant::now();
            let (st, _, out) = p.call(
                "POST",
                "/models/in-flight/train",
                Some(&text),
                &[("content-type", "application/json")],
            );
            (st, out, start.elapsed())
        });
        std::thread::sleep(Duration::from_millis(300));
        sigterm(&p);
        let mut saw_503 = false;
        for _ in 0..40 {
            match status(&p.addr, "/health/ready") {
                Some(503) => {
                    saw_503 = true;
                    break;
                }
                _ => std::thread::sleep(Duration::from_millis(10)),
            }
        }
        assert!(saw_503, "readiness must report 503 while draining");
        assert_eq!(
            status(&p.addr, "/health/live"),
            Some(200),
            "still serving during the drain"
        );
        request.join().unwrap()
    });
    let (st, out, took) = in_flight;
    eprintln!("in-flight training answered {st} after {took:?}");
    assert_eq!(st, 201, "the in-flight training must finish: {out}");
    assert!(
        took > Duration::from_secs(1),
        "not in flight across the drain: {took:?}"
    );
    let mut p = p;
    let code = p.child.wait().unwrap();
    assert!(code.success(), "{code:?}");
    assert!(models.join("in-flight.aeroelm").exists());
    let _ = std::fs::remove_dir_all(&ws);
}

/// Every request kind that carries a token or record data, with right and wrong tokens and
/// with invalid values, then the whole log is searched for them.
#[test]
fn logs_hold_neither_token_nor_record_data() {
    let ws = fresh_dir("logs");
    let models = ws.join("models");
    std::fs::create_dir_all(&models).unwrap();
    let log = ws.join("log");
    let token = "tok-9f3c1e7a5b2d4680";
    let mut p = spawn(&models, &["--token", token, "--drain-seconds", "0"], &log);
    let spec = json!({"reduced_velocities": [2.0, 4.0, 6.0, 8.0, 10.0, 12.0],
                      "heave_amplitudes": [0.3137], "pitch_amplitudes": [0.0291]});
    let (st, mut body) = p.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200);
    // Probes: the leading digits of a few samples as serde_json writes them.
    let probes: Vec<String> = [("displacement", 7), ("lift", 11), ("moment", 13)]
        .iter()
        .flat_map(|(field, i)| {
            body["records"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(move |r| r[*field].get(*i).and_then(Value::as_f64))
                .take(1)
        })
        .map(|v| v.to_string()[..9].to_string())
        .collect();
    assert_eq!(probes.len(), 3, "{probes:?}");
    body["training"] = json!({"neurons": 40, "regularization": 1e-3, "seed": 5});
    let text = body.to_string();
    let bearer = format!("Bearer {token}");
    let train = |auth: &str| {
        p.call(
            "POST",
            "/models/logged/train",
            Some(&text),
            &[
                ("content-type", "application/json"),
                ("authorization", auth),
            ],
        )
        .0
    };
    assert_eq!(train("Bearer wrong-token"), 401);
    assert_eq!(train(&bearer), 201);
    let mut broken = body.clone();
    broken["records"][1]["dt"] = json!(-1.0);
    let (st, _, detail) = p.call(
        "POST",
        "/models/logged/train",
        Some(&broken.to_string()),
        &[
            ("content-type", "application/json"),
            ("authorization", &bearer),
        ],
    );
    assert_eq!(st, 422, "{detail}");
    let rec = &body["records"][0];
    let (st, _) = p.json(
        "POST",
        "/models/logged/predict",
        &json!({"wind_speed": rec["wind_speed"], "dt": rec["dt"], "heave": rec["displacement"]}),
    );
    assert_eq!(st, 200);
    sigterm(&p);
    assert!(p.child.wait().unwrap().success());
    let out = std::fs::read_to_string(&log).unwrap();
    // Not vacuous: the requests were logged.
    assert!(out.contains("/models/logged/train"), "{out}");
    assert!(out.contains("\"status\":401"), "{out}");
    assert!(!out.contains(token), "token in the log:\n{out}");
    assert!(!out.contains("wrong-token"), "token in the log:\n{out}");
    for probe in &probes {
        assert!(
            !out.contains(probe.as_str()),
            "record value {probe} in the log:\n{out}"
        );
    }
    let _ = std::fs::remove_dir_all(&ws);
}
