//! Several replicas on one PostgreSQL database (issue 15): real `aeroelm` processes on a
//! private throw-away cluster ([`Cluster`]). Models trained through one replica answer
//! bit for bit from another; jobs are shared (polled and cancelled anywhere, taken by
//! whichever replica has a free worker, failed when their replica dies); the database
//! going away costs only documented 503s, and nothing is lost or duplicated.
//!
//! Skipped, loudly, where no PostgreSQL binaries exist (`AEROELM_PG_REQUIRED=1` in CI
//! makes that a failure).

#![cfg(unix)]

use crate::common::fresh_dir;
use crate::common::pg::Cluster;
use crate::common::process::{Process, spawn};
use serde_json::{Value, json};
use std::path::Path;
use std::time::{Duration, Instant};

const JSON: (&str, &str) = ("content-type", "application/json");
const ASYNC: [(&str, &str); 2] = [JSON, ("prefer", "respond-async")];

/// A replica on `db` with `extra` flags; its log under `dir`.
fn replica(db: &Cluster, dir: &Path, name: &str, extra: &[&str]) -> Process {
    let mut args = vec!["--database-url", &db.url, "--replica", name];
    args.extend_from_slice(extra);
    let models = dir.join(format!("{name}-models"));
    spawn(&models, &args, &dir.join(format!("{name}.log")))
}

/// Flat-plate records (`v_r` reduced velocities from 2, one amplitude per motion) with
/// fixed neurons and lambda: a training of about a second unoptimised, or longer with
/// more of everything.
fn train_body(p: &Process, reduced: usize, cycles: usize, neurons: usize) -> String {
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
fn long_body(p: &Process) -> String {
    let mut body: Value = serde_json::from_str(&train_body(p, 16, 20, 1)).unwrap();
    body["training"] = json!({"seed": 3});
    body.to_string()
}

fn predict_body() -> String {
    let heave: Vec<f64> = (0..120).map(|i| 0.4 * (0.21 * i as f64).sin()).collect();
    let pitch: Vec<f64> = (0..120)
        .map(|i| 0.03 * (0.21 * i as f64 + 1.0).sin())
        .collect();
    json!({"wind_speed": 40.0, "dt": 0.05, "heave": heave, "pitch": pitch}).to_string()
}

fn post(p: &Process, path: &str, body: &str) -> (u16, String) {
    let (st, _, text) = p.call("POST", path, Some(body), &[JSON]);
    (st, text)
}

/// Waits until `f` holds, polling every 10 ms; the time it took.
fn until(within: Duration, what: &str, mut f: impl FnMut() -> bool) -> Duration {
    let t = Instant::now();
    while !f() {
        assert!(t.elapsed() < within, "not within {within:?}: {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
    t.elapsed()
}

fn get(p: &Process, path: &str) -> (u16, Value) {
    p.json("GET", path, &Value::Null)
}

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
    let (st, _, text) = a.call("POST", "/models/long/train", Some(&long), &ASYNC);
    assert_eq!(st, 202, "{text}");
    let id = serde_json::from_str::<Value>(&text).unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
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
    let (st, _, text) = b.call("POST", "/models/short/train", Some(&short), &ASYNC);
    assert_eq!(st, 202, "{text}");
    let id = serde_json::from_str::<Value>(&text).unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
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
    let (st, _, text) = a.call("POST", "/models/long/train", Some(&long), &ASYNC);
    assert_eq!(st, 202, "{text}");
    let id = serde_json::from_str::<Value>(&text).unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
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

/// Submits `n` trainings to `to` as jobs and waits for all; (seconds, replicas that ran them).
fn drain_queue(
    to: &Process,
    poll: &Process,
    body: &str,
    n: usize,
    tag: &str,
) -> (f64, Vec<String>) {
    let t = Instant::now();
    let ids: Vec<String> = (0..n)
        .map(|i| {
            let path = format!("/models/{tag}-{i}/train");
            let (st, _, text) = to.call("POST", &path, Some(body), &ASYNC);
            assert_eq!(st, 202, "{text}");
            serde_json::from_str::<Value>(&text).unwrap()["id"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    let mut owners = Vec::new();
    for id in &ids {
        let done = poll.poll_job(id, 60_000, 5, |s| s == "succeeded" || s == "failed");
        assert_eq!(done["status"], "succeeded", "{done}");
        owners.push(done["replica"].as_str().unwrap().to_string());
    }
    (t.elapsed().as_secs_f64(), owners)
}

#[test]
fn three_replicas_drain_a_queue_of_trainings_faster_than_one() {
    let Some(db) = Cluster::start("queue") else {
        return;
    };
    let dir = fresh_dir("replicas-queue");
    // One core and one worker each, as pods on nodes of their own would have: the
    // figure is about capacity, not about this machine's two cores.
    let one = ["--workers", "1", "--cores", "1"];
    let solo = replica(&db, &dir, "solo", &one);
    let body = train_body(&solo, 16, 10, 1000);
    let (t1, owners) = drain_queue(&solo, &solo, &body, 6, "one");
    assert!(owners.iter().all(|o| o == "solo"));
    solo.kill();
    let r: Vec<Process> = ["r1", "r2", "r3"]
        .iter()
        .map(|n| replica(&db, &dir, n, &one))
        .collect();
    let (t3, owners) = drain_queue(&r[0], &r[2], &body, 6, "three");
    let mut ran: Vec<&String> = owners.iter().collect();
    ran.sort();
    ran.dedup();
    eprintln!(
        "6 trainings: 1 replica {t1:.2} s, 3 replicas {t3:.2} s ({:.2}x); ran on {ran:?}",
        t1 / t3
    );
    // Capacity is work taken by every replica; the times are reported, not asserted
    // (other tests share these cores: BENCHMARKS.md has the figure measured alone).
    assert_eq!(ran.len(), 3, "every replica took work: {owners:?}");
    r.into_iter().for_each(Process::kill);
}

/// What one request of the load saw.
struct Seen {
    what: &'static str,
    status: u16,
    retry_after: bool,
    took: Duration,
    version: Option<u64>,
}

#[test]
fn the_database_stopped_and_restarted_under_load_costs_only_documented_503s() {
    let Some(db) = Cluster::start("outage") else {
        return;
    };
    let dir = fresh_dir("replicas-outage");
    let a = replica(&db, &dir, "a", &[]);
    let b = replica(&db, &dir, "b", &[]);
    let body = train_body(&a, 8, 2, 60);
    assert_eq!(post(&a, "/models/deck/train", &body).0, 201);
    until(Duration::from_secs(3), "B holds the model", || {
        get(&b, "/models/deck").0 == 200
    });
    let predict = predict_body();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let seen = std::sync::Mutex::new(Vec::<Seen>::new());
    let record = |what, r: crate::common::server::Reply, took| {
        let version = (r.status == 201)
            .then(|| serde_json::from_str::<Value>(&r.body).unwrap()["version"].as_u64())
            .flatten();
        seen.lock().unwrap().push(Seen {
            what,
            status: r.status,
            retry_after: r.header("retry-after").is_some(),
            took,
            version,
        });
    };
    std::thread::scope(|s| {
        for p in [&a, &b] {
            let (stop, record, predict) = (&stop, &record, &predict);
            // Reads: predictions and listings on both replicas.
            s.spawn(move || {
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    let t = Instant::now();
                    let r = p.request("POST", "/models/deck/predict", Some(predict), &[JSON]);
                    record("predict", r, t.elapsed());
                    let r = p.request("GET", "/models", None, &[]);
                    record("list", r, Instant::now() - t);
                    std::thread::sleep(Duration::from_millis(20));
                }
            });
            // Writes: retrainings of the same model through both replicas.
            let body = &body;
            s.spawn(move || {
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    let t = Instant::now();
                    let r = p.request("POST", "/models/deck/train", Some(body), &[JSON]);
                    record("train", r, t.elapsed());
                    std::thread::sleep(Duration::from_millis(100));
                }
            });
        }
        std::thread::sleep(Duration::from_secs(2));
        db.stop();
        let down = until(
            Duration::from_secs(5),
            "readiness reports the database",
            || {
                let (st, r) = get(&a, "/health/ready");
                st == 503 && r["reason"].as_str().is_some_and(|s| s.contains("database"))
            },
        );
        eprintln!(
            "readiness 503 {} ms after the database stopped",
            down.as_millis()
        );
        std::thread::sleep(Duration::from_secs(3));
        db.restart();
        for p in [&a, &b] {
            let up = until(Duration::from_secs(10), "ready again", || {
                get(p, "/health/ready").0 == 200
            });
            eprintln!("ready {} ms after the database restarted", up.as_millis());
        }
        std::thread::sleep(Duration::from_secs(2));
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
    });
    let seen = seen.into_inner().unwrap();
    let count = |what, status| {
        (seen.iter())
            .filter(|x| x.what == what && x.status == status)
            .count()
    };
    for x in &seen {
        match (x.what, x.status) {
            ("predict" | "list", 200) | ("train", 201) => {}
            ("train", 503) => {
                assert!(x.retry_after, "a 503 without Retry-After");
                assert!(x.took < Duration::from_secs(5), "a 503 after {:?}", x.took);
            }
            (w, st) => panic!("{w} answered {st} during the outage"),
        }
    }
    let trained: Vec<u64> = seen.iter().filter_map(|x| x.version).collect();
    let slowest = (seen.iter().filter(|x| x.status == 503))
        .map(|x| x.took)
        .max()
        .unwrap_or_default();
    eprintln!(
        "under the outage: {} predictions 200, {} trainings 201, {} trainings 503 \
         (the slowest after {} ms)",
        count("predict", 200),
        count("train", 201),
        count("train", 503),
        slowest.as_millis()
    );
    assert!(
        count("train", 503) > 0,
        "the outage was not seen by a write"
    );
    assert!(trained.len() > 2, "too few trainings landed: {trained:?}");
    // Every version answered 201 is stored once; versions are 1..n without gaps. A
    // commit cut off by the stop may be stored although its answer was a 503 (the
    // client cannot tell: in doubt), never the other way round.
    let (st, versions) = get(&b, "/models/deck/versions");
    assert_eq!(st, 200, "{versions}");
    let stored: Vec<u64> = (versions["versions"].as_array().unwrap().iter())
        .map(|v| v["version"].as_u64().unwrap())
        .collect();
    assert_eq!(stored, (1..=stored.len() as u64).collect::<Vec<_>>());
    let mut unique = trained.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(
        unique.len(),
        trained.len(),
        "a version answered twice: {trained:?}"
    );
    assert!(
        trained.iter().all(|v| stored.contains(v)),
        "{trained:?} vs {stored:?}"
    );
    let in_doubt = stored.len() - 1 - trained.len();
    assert!(in_doubt <= count("train", 503), "{stored:?} vs {trained:?}");
    a.kill();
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
    let args = ["--database-url", db.url.as_str()];
    let log = dir.join("seed.log");
    let (a, b) = (spawn(&folder, &args, &log), spawn(&folder, &args, &log));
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
