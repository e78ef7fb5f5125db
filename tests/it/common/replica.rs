//! Helpers of the replica tests: real `aeroelm` processes on one database, and the
//! bodies they train on.

use super::pg::Cluster;
use super::process::{Process, spawn};
use serde_json::{Value, json};
use std::path::Path;
use std::time::{Duration, Instant};

pub const JSON: (&str, &str) = ("content-type", "application/json");

/// A replica on `db` with `extra` flags; its log under `dir`.
pub fn replica(db: &Cluster, dir: &Path, name: &str, extra: &[&str]) -> Process {
    let mut args = vec!["--database-url", &db.url, "--replica", name];
    args.extend_from_slice(extra);
    let models = dir.join(format!("{name}-models"));
    spawn(&models, &args, &dir.join(format!("{name}.log")))
}

/// Flat-plate records (`v_r` reduced velocities from 2, one amplitude per motion) with
/// fixed neurons and lambda: a training of about a second unoptimised, or longer with
/// more of everything.
pub fn train_body(p: &Process, reduced: usize, cycles: usize, neurons: usize) -> String {
    let spec = json!({
        "reduced_velocities": (0..reduced).map(|i| 2.0 + i as f64).collect::<Vec<_>>(),
        "heave_amplitudes": [0.31], "pitch_amplitudes": [0.02],
        "points_per_cycle": 40, "cycles": cycles,
    });
    let (st, mut body) = p.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200, "{body}");
    body["training"] = json!({"neurons": neurons, "regularization": 1e-3, "seed": 3});
    body.to_string()
}

/// A training with the default selection: tens of seconds even in a release build, so
/// that a cancellation or a kill always finds it running.
pub fn long_body(p: &Process) -> String {
    let mut body: Value = serde_json::from_str(&train_body(p, 16, 20, 1)).unwrap();
    body["training"] = json!({"seed": 3});
    body.to_string()
}

pub fn predict_body() -> String {
    let heave: Vec<f64> = (0..120).map(|i| 0.4 * (0.21 * i as f64).sin()).collect();
    let pitch: Vec<f64> = (0..120)
        .map(|i| 0.03 * (0.21 * i as f64 + 1.0).sin())
        .collect();
    json!({"wind_speed": 40.0, "dt": 0.05, "heave": heave, "pitch": pitch}).to_string()
}

pub fn post(p: &Process, path: &str, body: &str) -> (u16, String) {
    let (st, _, text) = p.call("POST", path, Some(body), &[JSON]);
    (st, text)
}

/// Waits until `f` holds, polling every 10 ms; the time it took.
pub fn until(within: Duration, what: &str, mut f: impl FnMut() -> bool) -> Duration {
    let t = Instant::now();
    while !f() {
        assert!(t.elapsed() < within, "not within {within:?}: {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
    t.elapsed()
}

pub fn get(p: &Process, path: &str) -> (u16, Value) {
    p.json("GET", path, &Value::Null)
}
