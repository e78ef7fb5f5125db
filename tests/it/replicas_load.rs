//! Replicas under load (issue 15): a queue of trainings drained by three replicas
//! against one, and the database stopped and restarted while two replicas serve
//! predictions and retrainings. On a private throw-away cluster; skipped loudly without
//! PostgreSQL (`AEROELM_PG_REQUIRED=1` in CI makes that a failure).

#![cfg(unix)]

use crate::common::fresh_dir;
use crate::common::pg::Cluster;
use crate::common::process::Process;
use crate::common::replica::*;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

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
            to.start_job(&path, body)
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
    /// The body of an answer the test does not expect, to say why in its failure.
    unexpected: Option<String>,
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
            unexpected: (![200, 201, 503].contains(&r.status)).then(|| r.body.clone()),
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
            (w, st) => panic!(
                "{w} answered {st} during the outage: {}",
                x.unexpected.as_deref().unwrap_or_default()
            ),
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
fn an_outage_longer_than_the_heartbeat_timeout_does_not_fail_live_replicas_jobs() {
    let Some(db) = Cluster::start("long-outage") else {
        return;
    };
    let dir = fresh_dir("replicas-long-outage");
    let timeout = ["--job-heartbeat-timeout", "2s"];
    let a = replica(&db, &dir, "a", &timeout);
    let b = replica(&db, &dir, "b", &timeout);
    let id = a.start_job("/models/long/train", &long_body(&a));
    let running = b.poll_job(&id, 1000, 10, |s| s != "queued");
    assert_eq!(running["status"], "running", "{running}");
    // Its progress reaches every replica with the heartbeats.
    until(Duration::from_secs(20), "progress reported", || {
        get(&a, &format!("/jobs/{id}")).1["progress"].as_f64() != Some(0.0)
    });
    // Twice the heartbeat timeout without a database: every heartbeat is stale when it
    // returns, but the owner is alive and heartbeats again within a second.
    db.stop();
    std::thread::sleep(Duration::from_secs(4));
    db.restart();
    for p in [&a, &b] {
        until(Duration::from_secs(10), "ready again", || {
            get(p, "/health/ready").0 == 200
        });
    }
    std::thread::sleep(Duration::from_secs(3));
    let (st, view) = get(&b, &format!("/jobs/{id}"));
    assert_eq!((st, &view["status"]), (200, &json!("running")), "{view}");
    assert_eq!(
        b.json("DELETE", &format!("/jobs/{id}"), &Value::Null).0,
        200
    );
    let done = b.poll_job(&id, 3000, 10, |s| s != "running");
    assert_eq!(done["status"], "cancelled", "{done}");
}
