//! Several replicas on one PostgreSQL database (issue 15): real `aeroelm` processes on a
//! private throw-away cluster ([`Cluster`]). Models trained through one replica answer
//! bit for bit from another, every version kept; jobs are shared (polled and cancelled
//! anywhere, failed when their replica dies); a folder seeds the database once. Under
//! load: `replicas_load.rs`.
//!
//! Skipped, loudly, where no PostgreSQL binaries exist (`AEROELM_PG_REQUIRED=1` in CI
//! makes that a failure).

#![cfg(unix)]

use crate::common::fresh_dir;
use crate::common::pg::Cluster;
use crate::common::process::{Process, spawn};
use crate::common::replica::*;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

#[test]
fn a_model_trained_on_one_replica_answers_bit_for_bit_from_another() {
    let Some(db) = Cluster::start("propagation") else {
        return;
    };
    let dir = fresh_dir("replicas-propagation");
    let a = replica(&db, &dir, "a", &[]);
    let b = replica(&db, &dir, "b", &[]);
    let body = train_body(&a, 8, 2, 60);
    let (st, text) = post(&a, "/models/deck/train", &body);
    assert_eq!(st, 201, "{text}");
    let delay = until(Duration::from_secs(3), "B learns of the model", || {
        get(&b, "/models/deck").0 == 200
    });
    eprintln!("propagation of a new model: {} ms", delay.as_millis());
    let predict = predict_body();
    let on_a = post(&a, "/models/deck/predict", &predict);
    let on_b = post(&b, "/models/deck/predict", &predict);
    assert_eq!(on_a.0, 200, "{}", on_a.1);
    assert_eq!(on_a, on_b, "the two replicas' predictions differ");

    // A retrain through B is version 2 everywhere; version 1 stays readable.
    let mut body2: Value = serde_json::from_str(&body).unwrap();
    body2["training"]["seed"] = json!(4);
    let (st, text) = post(&b, "/models/deck/train", &body2.to_string());
    assert_eq!(st, 201, "{text}");
    until(Duration::from_secs(3), "A learns of version 2", || {
        get(&a, "/models/deck").1["version"] == 2
    });
    let (st, versions) = get(&a, "/models/deck/versions");
    assert_eq!(st, 200);
    let listed: Vec<u64> = (versions["versions"].as_array().unwrap().iter())
        .map(|v| v["version"].as_u64().unwrap())
        .collect();
    assert_eq!(listed, [1, 2], "{versions}");
    let checksum = versions["versions"][0]["checksum"].as_str().unwrap();
    assert!(
        checksum.starts_with("sha256:") && checksum.len() == 71,
        "{checksum}"
    );
    let v1 = post(&a, "/models/deck/predict?version=1", &predict);
    assert_eq!(v1, on_b, "version 1 answers as it did");
    assert_ne!(post(&a, "/models/deck/predict", &predict), on_b);
    let (st, text) = post(&a, "/models/deck/predict?version=3", &predict);
    assert_eq!(st, 404, "{text}");
    let (st, text) = post(&a, "/models/deck/predict?version=zero", &predict);
    assert_eq!(st, 422, "{text}");
    assert!(text.contains("/query/version"), "{text}");

    // A delete through A reaches B.
    assert_eq!(a.call("DELETE", "/models/deck", None, &[]).0, 204);
    let delay = until(Duration::from_secs(3), "B forgets the model", || {
        get(&b, "/models/deck").0 == 404
    });
    eprintln!("propagation of a delete: {} ms", delay.as_millis());
    a.kill();
    b.kill();
}

#[test]
fn a_job_submitted_to_one_replica_is_polled_and_cancelled_through_another() {
    let Some(db) = Cluster::start("jobs") else {
        return;
    };
    let dir = fresh_dir("replicas-jobs");
    let a = replica(&db, &dir, "a", &["--workers", "1"]);
    let b = replica(&db, &dir, "b", &["--workers", "1"]);
    let long = long_body(&a);
    let id = a.start_job("/models/long/train", &long);
    let running = b.poll_job(&id, 1000, 10, |s| s != "queued");
    assert_eq!(running["status"], "running", "{running}");
    let (st, view) = b.json("DELETE", &format!("/jobs/{id}"), &Value::Null);
    assert_eq!(st, 200, "{view}");
    let done = a.poll_job(&id, 3000, 10, |s| s != "running");
    assert_eq!(done["status"], "cancelled", "{done}");
    assert_eq!(
        get(&b, "/models/long").0,
        404,
        "a cancelled training stored nothing"
    );
    // Listed by both, with the same view.
    let listed = |p: &Process| get(p, "/jobs").1["jobs"][0]["id"].clone();
    assert_eq!(listed(&a), json!(id));
    assert_eq!(listed(&b), json!(id));
    let (st, _) = get(&b, "/jobs/job-unknown");
    assert_eq!(st, 404);

    // A short job submitted to B succeeds and its model is everywhere.
    let short = train_body(&a, 8, 2, 60);
    let id = b.start_job("/models/short/train", &short);
    let done = a.poll_job(&id, 3000, 10, |s| s == "succeeded" || s == "failed");
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["result"]["id"], "short", "{done}");
    until(Duration::from_secs(3), "both replicas hold it", || {
        get(&a, "/models/short").0 == 200 && get(&b, "/models/short").0 == 200
    });
    a.kill();
    b.kill();
}

#[test]
fn a_killed_replica_s_job_fails_within_the_timeout_and_the_other_keeps_serving() {
    let Some(db) = Cluster::start("sigkill") else {
        return;
    };
    let dir = fresh_dir("replicas-sigkill");
    let timeout = ["--job-heartbeat-timeout", "3s"];
    let a = replica(&db, &dir, "a", &timeout);
    let long = long_body(&a);
    let id = a.start_job("/models/long/train", &long);
    let running = a.poll_job(&id, 1000, 10, |s| s != "queued");
    assert_eq!(running["status"], "running", "{running}");
    assert_eq!(running["replica"], "a", "{running}");
    // B joins after A took the job, then A dies mid-job.
    let b = replica(&db, &dir, "b", &timeout);
    let killed = Instant::now();
    a.kill();
    let failed = b.poll_job(&id, 2000, 10, |s| s != "running");
    let after = killed.elapsed();
    assert_eq!(failed["status"], "failed", "{failed}");
    let problem = &failed["error"];
    assert_eq!(
        problem["type"], "urn:aeroelm:problem:replica-lost",
        "{failed}"
    );
    assert!(
        problem["detail"].as_str().unwrap().contains("replica a"),
        "{failed}"
    );
    // The heartbeat timeout, plus a tick of the reaper, plus the poll.
    assert!(
        after < Duration::from_secs(8),
        "failed only after {after:?}"
    );
    eprintln!(
        "job of a killed replica failed after {} ms",
        after.as_millis()
    );
    let short = train_body(&b, 8, 2, 60);
    assert_eq!(post(&b, "/models/short/train", &short).0, 201);
    assert_eq!(post(&b, "/models/short/predict", &predict_body()).0, 200);
    b.kill();
}

#[test]
fn a_replica_s_folder_seeds_the_database_once_per_model() {
    let Some(db) = Cluster::start("seed") else {
        return;
    };
    let dir = fresh_dir("replicas-seed");
    let folder = dir.join("seeds");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(
        crate::common::BUNDLED_FILE,
        folder.join("flat-plate.aeroelm"),
    )
    .unwrap();
    std::fs::write(folder.join("broken.aeroelm"), b"not a model").unwrap();
    let args = ["--database-url", db.url.as_str()];
    let log = dir.join("seed.log");
    let (a, b) = (spawn(&folder, &args, &log), spawn(&folder, &args, &log));
    // A file that does not load seeds nothing, and the log says which and why.
    assert_eq!(get(&a, "/models/broken").0, 404);
    let text = std::fs::read_to_string(&log).unwrap();
    let line = text
        .lines()
        .find(|l| l.contains("seed model file skipped"))
        .unwrap_or_else(|| panic!("no warning in\n{text}"));
    assert!(line.contains("broken"), "{line}");
    let predict = predict_body();
    let want = post(&a, "/models/flat-plate/predict", &predict);
    assert_eq!(want.0, 200, "{}", want.1);
    assert_eq!(post(&b, "/models/flat-plate/predict", &predict), want);
    let (_, versions) = get(&a, "/models/flat-plate/versions");
    assert_eq!(
        versions["versions"].as_array().unwrap().len(),
        1,
        "{versions}"
    );
    // Deleted by a user, it stays deleted when a replica starts again with the folder.
    assert_eq!(a.call("DELETE", "/models/flat-plate", None, &[]).0, 204);
    a.kill();
    let c = spawn(&folder, &args, &log);
    assert_eq!(get(&c, "/models/flat-plate").0, 404);
    b.kill();
    c.kill();
}

#[test]
fn a_damaged_version_is_skipped_with_its_reason_and_the_replica_stays_ready() {
    let Some(db) = Cluster::start("damaged") else {
        return;
    };
    let dir = fresh_dir("replicas-damaged");
    let a = replica(&db, &dir, "a", &[]);
    let body = train_body(&a, 8, 2, 60);
    assert_eq!(post(&a, "/models/deck/train", &body).0, 201);
    assert_eq!(post(&a, "/models/good/train", &body).0, 201);
    assert_eq!(db.damage("deck", None), 1);
    let b = replica(&db, &dir, "b", &[]);
    let (st, ready) = get(&b, "/health/ready");
    assert_eq!(st, 200, "{ready}");
    assert_eq!(ready["skipped"][0]["file"], "deck", "{ready}");
    let reason = ready["skipped"][0]["reason"].as_str().unwrap();
    assert!(reason.contains("checksum"), "{reason}");
    assert_eq!(get(&b, "/models/deck").0, 404);
    assert_eq!(get(&b, "/models/good").0, 200);
    // A new version heals it.
    assert_eq!(post(&a, "/models/deck/train", &body).0, 201);
    until(Duration::from_secs(3), "B reads version 2", || {
        get(&b, "/models/deck").1["version"] == 2
    });
    assert_eq!(get(&b, "/health/ready").1["skipped"], json!([]));
    a.kill();
    b.kill();
}
