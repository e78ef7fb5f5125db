//! Crash safety (issue 6, item 4): SIGKILL the real binary at random moments, and at the
//! moment a model file is being written, while it retrains an existing model and trains a
//! new one as jobs. After every restart: ready, nothing skipped, the existing and the
//! bundled model answer bit for bit as before, a new model is absent or complete, and no
//! temporary file is left or loaded. Finally damaged model files are skipped with a reason.
//!
//! `AEROELM_CRASH_ITERATIONS` (default 12) sets the number of kills.
//! SIGKILL loses the process, not the page cache: this checks the temp-file + rename
//! protocol; the fsyncs that make it survive a power cut are not exercised here.

#![cfg(unix)]

use crate::common::process::{Process, spawn};
use crate::common::{BUNDLED_FILE, fresh_dir};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde_json::{Value, json};
use std::path::Path;
use std::time::{Duration, Instant};

const JSON: (&str, &str) = ("content-type", "application/json");

fn temp_files(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .count()
}

fn post(p: &Process, path: &str, body: &str, headers: &[(&str, &str)]) -> (u16, String) {
    let (st, _, text) = p.call("POST", path, Some(body), headers);
    (st, text)
}

/// What every restart must show.
struct Expected {
    existing: String,
    bundled: String,
    predict: String,
}

/// Checks one restarted server; returns (version of `existing`, new models present).
fn check(p: &Process, models: &Path, want: &Expected, iteration: usize) -> (u64, usize) {
    let (st, ready) = p.json("GET", "/health/ready", &Value::Null);
    assert_eq!(st, 200);
    assert_eq!(
        ready["skipped"],
        json!([]),
        "iteration {iteration}: {ready}"
    );
    assert_eq!(temp_files(models), 0, "a temporary file survived the start");
    let (_, list) = p.json("GET", "/models", &Value::Null);
    let ids: Vec<String> = list["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap().to_string())
        .collect();
    let mut version = 0;
    let mut new = 0;
    for id in &ids {
        let answer = post(p, &format!("/models/{id}/predict"), &want.predict, &[JSON]);
        assert_eq!(answer.0, 200, "{id}: {}", answer.1);
        match id.as_str() {
            "flat-plate" => assert_eq!(answer.1, want.bundled, "bundled model changed"),
            // Same records, same seed, same thread count: a retrain or a new model
            // trained on them is the same model, bit for bit.
            "existing" => {
                assert_eq!(answer.1, want.existing, "existing model changed");
                let (_, m) = p.json("GET", "/models/existing", &Value::Null);
                version = m["version"].as_u64().unwrap();
            }
            other if other.starts_with("new-") => {
                assert_eq!(answer.1, want.existing, "{other} is not the complete model");
                new += 1;
            }
            other => panic!("unexpected model {other:?}"),
        }
    }
    assert!(
        ids.contains(&"existing".into()) && ids.contains(&"flat-plate".into()),
        "{ids:?}"
    );
    (version, new)
}

#[test]
fn sigkill_during_training_never_loses_or_corrupts_a_model() {
    let iterations: usize = std::env::var("AEROELM_CRASH_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12);
    let ws = fresh_dir("crash");
    let models = ws.join("models");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::copy(BUNDLED_FILE, models.join("flat-plate.aeroelm")).unwrap();
    let log = ws.join("log");
    let args = ["--workers", "2", "--drain-seconds", "0"];

    let p = spawn(&models, &args, &log);
    let spec = json!({"reduced_velocities": (0..16).map(|i| 2.0 + i as f64).collect::<Vec<_>>(),
                      "heave_amplitudes": [0.31, 0.62], "pitch_amplitudes": [0.02, 0.04],
                      "points_per_cycle": 30, "cycles": 3});
    let (st, mut body) = p.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200);
    body["training"] = json!({"neurons": 600, "regularization": 1e-3, "seed": 11});
    let train = body.to_string();
    let rec = &body["records"][0];
    let heave: Vec<f64> = (0..200).map(|i| 0.4 * (0.21 * i as f64).sin()).collect();
    let pitch: Vec<f64> = (0..200)
        .map(|i| 0.03 * (0.21 * i as f64 + 1.0).sin())
        .collect();
    let predict =
        json!({"wind_speed": rec["wind_speed"], "dt": rec["dt"], "heave": heave, "pitch": pitch})
            .to_string();
    let t = Instant::now();
    let (st, text) = post(&p, "/models/existing/train", &train, &[JSON]);
    assert_eq!(st, 201, "{text}");
    let train_time = t.elapsed();
    let want = Expected {
        existing: post(&p, "/models/existing/predict", &predict, &[JSON]).1,
        bundled: post(&p, "/models/flat-plate/predict", &predict, &[JSON]).1,
        predict,
    };
    p.kill();

    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut last_version, mut landed, mut torn) = (1, 0, 0);
    for i in 0..iterations {
        let p = spawn(&models, &args, &log);
        let (version, _) = check(&p, &models, &want, i);
        assert!(
            version >= last_version,
            "version went back: {version} < {last_version}"
        );
        landed += (version > last_version) as usize;
        last_version = version;
        let job = [JSON, ("prefer", "respond-async")];
        assert_eq!(post(&p, "/models/existing/train", &train, &job).0, 202);
        assert_eq!(
            post(&p, &format!("/models/new-{i}/train"), &train, &job).0,
            202
        );
        if i % 2 == 0 {
            // A random moment over twice the time one training takes.
            let f = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            std::thread::sleep(train_time.mul_f64(2.0 * f));
        } else {
            // The worst moment: while a model file is being written.
            let deadline = Instant::now() + train_time * 4;
            while temp_files(&models) == 0 && Instant::now() < deadline {
                std::thread::sleep(Duration::from_micros(100));
            }
        }
        p.kill();
        torn += (temp_files(&models) > 0) as usize;
    }
    let p = spawn(&models, &args, &log);
    let (version, new) = check(&p, &models, &want, iterations);
    landed += (version > last_version) as usize;
    p.kill();
    eprintln!(
        "{iterations} kills (training {:.0} ms): {torn} with a temporary file on disk, \
         {landed} retrains landed, {new} of {iterations} new models complete and the rest \
         absent; every restart clean",
        train_time.as_secs_f64() * 1e3,
    );
    // Not vacuous: some kills hit a write in progress.
    assert!(torn > 0, "no kill landed during a file write");

    // Damaged files are skipped with a reason, never a failed start.
    let image = std::fs::read(models.join("existing.aeroelm")).unwrap();
    std::fs::write(models.join("truncated.aeroelm"), &image[..image.len() / 2]).unwrap();
    std::fs::write(models.join("garbage.aeroelm"), b"not a model at all").unwrap();
    let p = spawn(&models, &args, &log);
    let (_, ready) = p.json("GET", "/health/ready", &Value::Null);
    let skipped = ready["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 2, "{ready}");
    for s in skipped {
        assert!(!s["reason"].as_str().unwrap().is_empty(), "{s}");
    }
    let answer = post(&p, "/models/existing/predict", &want.predict, &[JSON]);
    assert_eq!(answer.1, want.existing);
    p.kill();
    let _ = std::fs::remove_dir_all(&ws);
}
