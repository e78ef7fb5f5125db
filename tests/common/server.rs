//! An in-process server on 127.0.0.1:0 and a blocking client, for the HTTP tests.

use aeroelm::http::{AppState, Config, router};
use aeroelm::store::fs::FsStore;
use serde_json::Value;
use std::path::PathBuf;
use std::sync::Arc;

/// A running server.
pub struct Server {
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    /// Its models folder.
    pub dir: PathBuf,
    _rt: tokio::runtime::Runtime,
}

/// A configuration for tests.
pub fn config(token: Option<&str>, body_limit: usize) -> Config {
    Config {
        token: token.map(String::from),
        body_limit,
        workers: 2,
        queue: 8,
        job_threads: 1,
    }
}

/// Starts a server on `dir`.
pub fn start(dir: &PathBuf, cfg: Config) -> Server {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let store = Arc::new(FsStore::open(dir).unwrap());
    let base = rt.block_on(async {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let state = AppState::new(store, cfg);
        state.load().await;
        tokio::spawn(async move { axum::serve(listener, router(state)).await.unwrap() });
        format!("http://{addr}")
    });
    Server {
        base,
        dir: dir.clone(),
        _rt: rt,
    }
}

/// A fresh models folder holding a copy of the bundled model.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("aeroelm-http-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/models/flat-plate.aeroelm"),
        d.join("flat-plate.aeroelm"),
    )
    .unwrap();
    d
}

/// A client that returns 4xx/5xx as responses.
pub fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

impl Server {
    /// A request; returns status, content type and body.
    pub fn call(
        &self,
        method: &str,
        path: &str,
        body: Option<&str>,
        headers: &[(&str, &str)],
    ) -> (u16, String, String) {
        let url = format!("{}{path}", self.base);
        let a = agent();
        let mut resp = match (method, body) {
            ("GET", _) => {
                let mut r = a.get(&url);
                for (k, v) in headers {
                    r = r.header(*k, *v);
                }
                r.call()
            }
            ("DELETE", _) => {
                let mut r = a.delete(&url);
                for (k, v) in headers {
                    r = r.header(*k, *v);
                }
                r.call()
            }
            (_, b) => {
                let mut r = a.post(&url);
                for (k, v) in headers {
                    r = r.header(*k, *v);
                }
                r.send(b.unwrap_or(""))
            }
        }
        .unwrap();
        let ct = resp
            .headers()
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let status = resp.status().as_u16();
        (
            status,
            ct,
            resp.body_mut().read_to_string().unwrap_or_default(),
        )
    }

    /// POSTs with `Prefer: respond-async`, expects 202 and returns the job id.
    pub fn start_job(&self, path: &str, body: &str) -> String {
        let headers = [
            ("content-type", "application/json"),
            ("prefer", "respond-async"),
        ];
        let (st, _, text) = self.call("POST", path, Some(body), &headers);
        assert_eq!(st, 202, "{text}");
        serde_json::from_str::<Value>(&text).unwrap()["id"]
            .as_str()
            .unwrap()
            .to_string()
    }

    /// Polls a job every `ms` until `done(status)` or `tries` run out; the last view.
    pub fn poll_job(
        &self,
        id: &str,
        tries: usize,
        ms: u64,
        done: impl Fn(&Value) -> bool,
    ) -> Value {
        let mut view = Value::Null;
        for _ in 0..tries {
            view = self.json("GET", &format!("/jobs/{id}"), &Value::Null).1;
            if done(&view["status"]) {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(ms));
        }
        view
    }

    /// A JSON request; returns status and parsed body (Null when not JSON).
    pub fn json(&self, method: &str, path: &str, body: &Value) -> (u16, Value) {
        let (s, _, text) = self.call(
            method,
            path,
            Some(&body.to_string()),
            &[("content-type", "application/json")],
        );
        (s, serde_json::from_str(&text).unwrap_or(Value::Null))
    }
}
