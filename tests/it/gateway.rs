//! Two replicas behind a real gateway (issue 15): nginx round-robin over both, with the
//! shipped `deploy/compose/nginx.conf` (only its addresses changed), so consecutive
//! requests of one client land on different replicas. The async-job flow (submit, poll,
//! cancel) and the model it trains work through it as through one server.
//!
//! Needs nginx (Debian's package) and PostgreSQL; skipped loudly without them, unless
//! `AEROELM_GATEWAY_REQUIRED=1` (CI).

#![cfg(unix)]

use crate::common::fresh_dir;
use crate::common::pg::Cluster;
use crate::common::process::{free_port, spawn, status};
use crate::common::replica::until;
use crate::common::server::Client;
use serde_json::{Value, json};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

const NGINX: &str = "/usr/sbin/nginx";

/// nginx in the foreground on `conf`, killed on drop.
struct Gateway(Child);

impl Drop for Gateway {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn jobs_submitted_polled_and_cancelled_through_a_round_robin_gateway() {
    if !std::path::Path::new(NGINX).exists() {
        assert!(
            std::env::var("AEROELM_GATEWAY_REQUIRED").as_deref() != Ok("1"),
            "AEROELM_GATEWAY_REQUIRED=1 but {NGINX} is missing"
        );
        eprintln!("\n*** SKIPPED the gateway test: no nginx (apt-get install nginx) ***\n");
        return;
    }
    let Some(db) = Cluster::start("gateway") else {
        return;
    };
    let dir = fresh_dir("gateway");
    let args = ["--database-url", db.url.as_str()];
    let a = spawn(&dir.join("a"), &args, &dir.join("a.log"));
    let b = spawn(&dir.join("b"), &args, &dir.join("b.log"));

    let shipped = include_str!("../../deploy/compose/nginx.conf");
    let port = free_port();
    let site = shipped
        .replace("aeroelm-a:8080", &a.addr)
        .replace("aeroelm-b:8080", &b.addr)
        .replace("listen 8080;", &format!("listen 127.0.0.1:{port};"));
    assert_ne!(site, shipped);
    let d = dir.display();
    let conf = format!(
        "pid {d}/nginx.pid;\nerror_log {d}/nginx-error.log;\nevents {{}}\nhttp {{\n\
         access_log {d}/nginx-access.log;\nclient_body_temp_path {d}/body;\n\
         proxy_temp_path {d}/proxy;\n{site}\n}}\n"
    );
    std::fs::write(dir.join("nginx.conf"), conf).unwrap();
    let child = Command::new(NGINX)
        .arg("-p")
        .arg(&dir)
        .arg("-c")
        .arg(dir.join("nginx.conf"))
        .args(["-g", "daemon off;"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let _gateway = Gateway(child);
    let gw = Client {
        base: format!("http://127.0.0.1:{port}"),
    };
    until(Duration::from_secs(10), "the gateway comes up", || {
        status(&format!("127.0.0.1:{port}"), "/health/ready") == Some(200)
    });

    // A training as a job: submitted, polled and its model used, all through the gateway.
    let spec = json!({"reduced_velocities": [2.0, 4.0, 6.0, 8.0, 10.0, 12.0],
                      "heave_amplitudes": [0.31], "pitch_amplitudes": [0.02],
                      "points_per_cycle": 40, "cycles": 2});
    let (st, mut body) = gw.json("POST", "/reference/flat-plate/records", &spec);
    assert_eq!(st, 200);
    body["training"] = json!({"neurons": 60, "regularization": 1e-3, "seed": 5});
    let id = gw.start_job("/models/deck/train", &body.to_string());
    let done = gw.poll_job(&id, 3000, 5, |s| s == "succeeded" || s == "failed");
    assert_eq!(done["status"], "succeeded", "{done}");
    // The replica that did not run it learns of the model within the propagation bound.
    until(Duration::from_secs(3), "the model propagates", || {
        [&a, &b]
            .iter()
            .all(|p| p.json("GET", "/models/deck", &Value::Null).0 == 200)
    });
    for _ in 0..4 {
        let (st, view) = gw.json("GET", &format!("/jobs/{id}"), &Value::Null);
        assert_eq!((st, &view["status"]), (200, &json!("succeeded")), "{view}");
        let (st, m) = gw.json("GET", "/models/deck", &Value::Null);
        assert_eq!((st, &m["version"]), (200, &json!(1)), "{m}");
    }
    // The gateway spread the polls over both replicas (their access logs).
    for name in ["a.log", "b.log"] {
        let log = std::fs::read_to_string(dir.join(name)).unwrap();
        let polls = log.matches(&format!("\"path\":\"/jobs/{id}\"")).count();
        assert!(polls > 0, "{name}: no poll reached this replica");
    }

    // A long job cancelled through the gateway, whichever replica runs it.
    body["training"] = json!({"seed": 5});
    body["records"] = {
        let (_, more) = gw.json(
            "POST",
            "/reference/flat-plate/records",
            &json!({"reduced_velocities": (0..16).map(|i| 2.0 + i as f64).collect::<Vec<_>>(),
                    "heave_amplitudes": [0.31], "pitch_amplitudes": [0.02],
                    "points_per_cycle": 40, "cycles": 20}),
        );
        more["records"].clone()
    };
    let id = gw.start_job("/models/long/train", &body.to_string());
    let running = gw.poll_job(&id, 1000, 10, |s| s != "queued");
    assert_eq!(running["status"], "running", "{running}");
    let (st, _) = gw.json("DELETE", &format!("/jobs/{id}"), &Value::Null);
    assert_eq!(st, 200);
    let done = gw.poll_job(&id, 3000, 10, |s| s != "running");
    assert_eq!(done["status"], "cancelled", "{done}");
    a.kill();
    b.kill();
}
