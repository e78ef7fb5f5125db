//! The service's limits over a real listener: 503 beyond the workers and queue, 504 on
//! slow synchronous analyses, CORS, stalled and oversized uploads.

use crate::common::server::{agent, config, scratch, start};
use crate::common::structure_json;
use aeroelm::http::Config;
use serde_json::{Value, json};

#[test]
fn heavy_work_beyond_workers_and_queue_gets_503_with_retry_after() {
    let dir = scratch("busy");
    let s = start(
        &dir,
        Config {
            workers: 1,
            queue: 0,
            ..config(None, 1 << 20)
        },
    );
    let req = json!({"structure": structure_json(0.01), "tolerance": 0.001}).to_string();
    let id = s.start_job("/models/flat-plate/flutter", &req);
    let status = s.poll_job(&id, 200, 5, |st| st != "queued")["status"].clone();
    // The search takes ~0.5 s at this tolerance; it is running when polled.
    assert_eq!(status, "running");
    let url = format!("{}/models/flat-plate/flutter", s.base);
    let resp = agent()
        .post(&url)
        .header("content-type", "application/json")
        .send(&req)
        .unwrap();
    assert_eq!(resp.status().as_u16(), 503);
    assert_eq!(resp.headers().get("retry-after").unwrap(), "5");
    assert_eq!(
        resp.headers().get("content-type").unwrap(),
        "application/problem+json"
    );
    // Predictions never wait for a worker.
    let heave: Vec<f64> = (0..64).map(|i| 0.5 * (i as f64 * 0.3).sin()).collect();
    let (st, _) = s.json(
        "POST",
        "/models/flat-plate/predict",
        &json!({"wind_speed": 40.0, "dt": 0.2, "heave": heave}),
    );
    assert_eq!(st, 200);
    assert_eq!(s.call("DELETE", &format!("/jobs/{id}"), None, &[]).0, 200);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn synchronous_analyses_time_out_with_504_and_jobs_do_not() {
    let dir = scratch("timeout");
    let s = start(
        &dir,
        Config {
            analysis_timeout: std::time::Duration::from_millis(1),
            workers: 1,
            ..config(None, 8 << 20)
        },
    );
    let flutter = json!({"structure": structure_json(0.01)});
    let v_r: Vec<f64> = (0..400).map(|i| 2.0 + 0.03 * i as f64).collect();
    for (path, body, hint) in [
        (
            "/models/flat-plate/flutter",
            flutter.clone(),
            "respond-async",
        ),
        (
            "/models/flat-plate/derivatives",
            json!({ "reduced_velocities": v_r }),
            "smaller requests",
        ),
    ] {
        let (st, ct, text) = s.call(
            "POST",
            path,
            Some(&body.to_string()),
            &[("content-type", "application/json")],
        );
        assert_eq!(st, 504, "{path}: {text}");
        assert_eq!(ct, "application/problem+json");
        let p: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(p["type"], "urn:aeroelm:problem:timeout");
        assert!(p["detail"].as_str().unwrap().contains(hint), "{p}");
    }
    // The abandoned search was cancelled and freed the one worker: a job gets it and runs
    // to the end, unbounded by the analysis timeout.
    let id = s.start_job("/models/flat-plate/flutter", &flutter.to_string());
    let view = s.poll_job(&id, 600, 20, |st| st != "running" && st != "queued");
    assert_eq!(view["status"], "succeeded", "{view}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cors_is_off_unless_origins_are_configured() {
    use aeroelm::http::cors_origin;
    let dir = scratch("cors");
    let origin = "https://design.example";
    let preflight = [
        ("origin", origin),
        ("access-control-request-method", "POST"),
        (
            "access-control-request-headers",
            "content-type,authorization",
        ),
    ];
    let off = start(&dir, config(None, 1 << 20));
    let r = off.request("OPTIONS", "/models/flat-plate/predict", None, &preflight);
    assert!(r.header("access-control-allow-origin").is_none());
    let r = off.request("GET", "/models", None, &[("origin", origin)]);
    assert_eq!(r.status, 200);
    assert!(r.header("access-control-allow-origin").is_none());

    let cfg = Config {
        cors_origins: vec![cors_origin(origin).unwrap()],
        ..config(None, 1 << 20)
    };
    let on = start(&dir, cfg);
    let r = on.request("OPTIONS", "/models/flat-plate/predict", None, &preflight);
    assert_eq!(r.status, 200);
    assert_eq!(r.header("access-control-allow-origin"), Some(origin));
    assert!(
        r.header("access-control-allow-methods")
            .unwrap()
            .contains("POST")
    );
    let allowed = r.header("access-control-allow-headers").unwrap();
    assert!(
        allowed.contains("authorization") && allowed.contains("prefer"),
        "{allowed}"
    );
    let r = on.request("GET", "/models", None, &[("origin", origin)]);
    assert_eq!(r.header("access-control-allow-origin"), Some(origin));
    assert!(
        r.header("access-control-expose-headers")
            .unwrap()
            .contains("location")
    );
    let other = [("origin", "https://elsewhere.example")];
    let r = on.request("GET", "/models", None, &other);
    assert_eq!(r.status, 200);
    assert!(r.header("access-control-allow-origin").is_none());

    for bad in [
        "*",
        "design.example",
        "https://design.example/",
        "https://a.example/x",
        "ftp://a",
    ] {
        assert!(cors_origin(bad).is_err(), "{bad}");
    }
    assert!(cors_origin("http://localhost:5173").is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Sends the head of a POST promising 2,000 body bytes (under the tests' 4 KiB limit) and
/// only `sent` of them, then waits for the answer; returns it whole.
fn stalled_upload(base: &str, path: &str, content_type: &str, sent: usize) -> String {
    use std::io::{Read, Write};
    let addr = base.trim_start_matches("http://");
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(std::time::Duration::from_secs(10)))
        .unwrap();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: {content_type}\r\nContent-Length: 2000\r\n\r\n{}",
        "1".repeat(sent)
    )
    .unwrap();
    let mut answer = String::new();
    let _ = s.read_to_string(&mut answer);
    answer
}

#[test]
fn stalled_clients_are_cut_off_and_an_oversized_csv_gets_413() {
    let dir = scratch("stalled");
    let s = start(
        &dir,
        Config {
            client_timeout: std::time::Duration::from_millis(300),
            ..config(None, 4 << 10)
        },
    );
    for (path, ct) in [
        ("/models/flat-plate/predict", "application/json"),
        ("/models/deck/train", "text/csv"),
    ] {
        let t = std::time::Instant::now();
        let answer = stalled_upload(&s.base, path, ct, 10);
        assert!(answer.starts_with("HTTP/1.1 408"), "{path}: {answer}");
        assert!(
            answer.contains("urn:aeroelm:problem:body-timeout"),
            "{answer}"
        );
        assert!(t.elapsed() < std::time::Duration::from_secs(5), "{path}");
    }
    // Half a request head: the connection is closed once the same limit has passed.
    {
        use std::io::{Read, Write};
        let t = std::time::Instant::now();
        let mut c = std::net::TcpStream::connect(s.base.trim_start_matches("http://")).unwrap();
        c.set_read_timeout(Some(std::time::Duration::from_secs(10)))
            .unwrap();
        c.write_all(b"GET /models HTTP/1.1\r\nHost: x\r\n").unwrap();
        let mut rest = Vec::new();
        let _ = c.read_to_end(&mut rest);
        let took = t.elapsed();
        assert!(
            took >= std::time::Duration::from_millis(250)
                && took < std::time::Duration::from_secs(5),
            "{took:?}"
        );
        let text = String::from_utf8_lossy(&rest);
        assert!(
            text.is_empty() || text.starts_with("HTTP/1.1 408"),
            "{text}"
        );
    }
    let big = "t,h,l,m\n".to_string() + &"0.1,0.2,0.3,0.4\n".repeat(1000);
    let (st, ct, _) = s.call(
        "POST",
        "/models/deck/train?motion=heave&wind_speed=10",
        Some(&big),
        &[("content-type", "text/csv")],
    );
    assert_eq!((st, ct.as_str()), (413, "application/problem+json"));
    // A chunked body that grows past the limit: the rest is read, then the 413 is sent, so
    // a client that writes everything before reading still gets the answer.
    {
        use std::io::{Read, Write};
        let mut c = std::net::TcpStream::connect(s.base.trim_start_matches("http://")).unwrap();
        c.set_read_timeout(Some(std::time::Duration::from_secs(10)))
            .unwrap();
        c.write_all(b"POST /compare HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n")
            .unwrap();
        let chunk = format!("{:x}\r\n{}\r\n", 8192, "1".repeat(8192));
        for _ in 0..200 {
            c.write_all(chunk.as_bytes()).unwrap();
        }
        c.write_all(b"0\r\n\r\n").unwrap();
        let mut head = [0u8; 12];
        c.read_exact(&mut head).unwrap();
        assert_eq!(&head, b"HTTP/1.1 413");
    }
    // A client that asks `Expect: 100-continue` gets the 413 without sending its body.
    {
        use std::io::{Read, Write};
        let mut c = std::net::TcpStream::connect(s.base.trim_start_matches("http://")).unwrap();
        c.set_read_timeout(Some(std::time::Duration::from_secs(10)))
            .unwrap();
        c.write_all(
            b"POST /compare HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 10000000\r\nExpect: 100-continue\r\n\r\n",
        )
        .unwrap();
        let mut head = [0u8; 12];
        c.read_exact(&mut head).unwrap();
        assert_eq!(&head, b"HTTP/1.1 413");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
