//! An in-process server on 127.0.0.1:0 and a blocking client, for the HTTP tests.

use aeroelm::http::{AppState, Config, router};
use aeroelm::store::fs::FsStore;
use serde_json::Value;
use std::path::PathBuf;
use std::sync::Arc;

/// A running server.
pub struct Server {
    /// Requests to it.
    pub client: Client,
    /// Its models folder.
    pub dir: PathBuf,
    _rt: tokio::runtime::Runtime,
}

impl std::ops::Deref for Server {
    type Target = Client;
    fn deref(&self) -> &Client {
        &self.client
    }
}

/// A response: status, headers (names lower case) and body.
pub struct Reply {
    /// HTTP status.
    pub status: u16,
    /// Headers in arrival order.
    pub headers: Vec<(String, String)>,
    /// Body as text.
    pub body: String,
}

impl Reply {
    /// The first value of header `name` (lower case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A blocking client of one server.
pub struct Client {
    /// `http://127.0.0.1:PORT`.
    pub base: String,
}

/// A configuration for tests.
pub fn config(token: Option<&str>, body_limit: usize) -> Config {
    Config {
        token: token.map(String::from),
        body_limit,
        workers: 2,
        queue: 8,
        job_threads: 1,
        solo_threads: 1,
        analysis_timeout: std::time::Duration::from_secs(120),
        client_timeout: std::time::Duration::from_secs(30),
        cors_origins: Vec::new(),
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
        let head_timeout = cfg.client_timeout;
        let state = AppState::new(store, cfg);
        state.load().await;
        let app = router(state);
        tokio::spawn(aeroelm::http::serve(
            listener,
            app,
            head_timeout,
            std::future::pending(),
        ));
        format!("http://{addr}")
    });
    Server {
        client: Client { base },
        dir: dir.clone(),
        _rt: rt,
    }
}

/// A fresh models folder holding a copy of the bundled model.
pub fn scratch(name: &str) -> PathBuf {
    let d = super::fresh_dir(&format!("http-{name}"));
    std::fs::copy(super::BUNDLED_FILE, d.join("flat-plate.aeroelm")).unwrap();
    d
}

/// A client that returns 4xx/5xx as responses.
pub fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

impl Client {
    /// A request; returns status, content type and body.
    pub fn call(
        &self,
        method: &str,
        path: &str,
        body: Option<&str>,
        headers: &[(&str, &str)],
    ) -> (u16, String, String) {
        let r = self.request(method, path, body, headers);
        let ct = r.header("content-type").unwrap_or_default().to_string();
        (r.status, ct, r.body)
    }

    /// A request (GET, OPTIONS, DELETE or POST), with the response's headers.
    pub fn request(
        &self,
        method: &str,
        path: &str,
        body: Option<&str>,
        headers: &[(&str, &str)],
    ) -> Reply {
        let url = format!("{}{path}", self.base);
        let a = agent();
        macro_rules! without_body {
            ($builder:expr) => {{
                let mut r = $builder;
                for (k, v) in headers {
                    r = r.header(*k, *v);
                }
                r.call()
            }};
        }
        let mut resp = match method {
            "GET" => without_body!(a.get(&url)),
            "OPTIONS" => without_body!(a.options(&url)),
            "DELETE" => without_body!(a.delete(&url)),
            "POST" => {
                let mut r = a.post(&url);
                for (k, v) in headers {
                    r = r.header(*k, *v);
                }
                r.send(body.unwrap_or(""))
            }
            m => panic!("unsupported method {m}"),
        }
        .unwrap();
        let headers = resp
            .headers()
            .iter()
            .map(|(k, v)| (k.as_str().to_string(), v.to_str().unwrap_or("").to_string()))
            .collect();
        Reply {
            status: resp.status().as_u16(),
            headers,
            body: resp.body_mut().read_to_string().unwrap_or_default(),
        }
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

    /// Model `id`'s `/derivatives` answer (bands, fit_r2, warnings) on the grid its
    /// flutter answers read (61 points over the trained range): sent back as a table, it
    /// gives the model's own frequency-domain answers and intervals.
    pub fn flutter_table(&self, id: &str) -> Value {
        let (st, summary) = self.json("GET", &format!("/models/{id}"), &Value::Null);
        assert_eq!(st, 200, "{summary}");
        let [lo, hi] = [0, 1].map(|k| summary["domain"]["reduced_velocity"][k].as_f64().unwrap());
        let grid: Vec<f64> = (0..=60)
            .map(|i| lo + (hi - lo) * f64::from(i) / 60.0)
            .collect();
        let (st, d) = self.json(
            "POST",
            &format!("/models/{id}/derivatives"),
            &serde_json::json!({"reduced_velocities": grid}),
        );
        assert_eq!(st, 200, "{d}");
        d
    }

    /// A JSON request asking for a figure: its SVG, after checking that the answer is
    /// one (200, `image/svg+xml`).
    pub fn svg(&self, method: &str, path: &str, body: &Value) -> String {
        let (st, ct, svg) = self.call(
            method,
            path,
            Some(&body.to_string()),
            &[
                ("content-type", "application/json"),
                ("accept", "image/svg+xml"),
            ],
        );
        assert_eq!((st, ct.as_str()), (200, "image/svg+xml"), "{path}: {svg}");
        svg
    }
}
