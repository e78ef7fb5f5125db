//! Prometheus text metrics: requests by route and status, latency histograms per route,
//! jobs queued and running, models loaded. Hand-written exposition: four metric families
//! do not need a registry crate.

use super::state::AppState;
use axum::extract::{MatchedPath, Request, State};
use axum::middleware::Next;
use axum::response::Response;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Upper bounds (s) of the latency buckets.
const BUCKETS: [f64; 12] = [
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 5.0, 30.0,
];

#[derive(Default)]
struct Histogram {
    counts: [u64; BUCKETS.len()],
    total: u64,
    sum: f64,
}

/// Request counters and latency histograms.
#[derive(Default)]
pub struct Metrics {
    requests: Mutex<BTreeMap<(String, u16), u64>>,
    latency: Mutex<BTreeMap<String, Histogram>>,
}

impl Metrics {
    /// Records one request on `route` (the matched route template, never the raw path,
    /// so that ids do not explode the label set).
    pub fn record(&self, route: &str, status: u16, seconds: f64) {
        *self
            .requests
            .lock()
            .expect("lock")
            .entry((route.to_string(), status))
            .or_default() += 1;
        let mut lat = self.latency.lock().expect("lock");
        let h = lat.entry(route.to_string()).or_default();
        for (c, b) in h.counts.iter_mut().zip(BUCKETS) {
            if seconds <= b {
                *c += 1;
            }
        }
        h.total += 1;
        h.sum += seconds;
    }

    /// The exposition text.
    pub fn render(&self, queued: usize, running: usize, models: usize) -> String {
        let mut out = String::new();
        out.push_str("# HELP aeroelm_requests_total HTTP requests by route and status.\n");
        out.push_str("# TYPE aeroelm_requests_total counter\n");
        for ((route, status), n) in self.requests.lock().expect("lock").iter() {
            let _ = writeln!(
                out,
                "aeroelm_requests_total{{route=\"{route}\",status=\"{status}\"}} {n}"
            );
        }
        out.push_str("# HELP aeroelm_request_seconds Request latency by route.\n");
        out.push_str("# TYPE aeroelm_request_seconds histogram\n");
        for (route, h) in self.latency.lock().expect("lock").iter() {
            for (c, b) in h.counts.iter().zip(BUCKETS) {
                let _ = writeln!(
                    out,
                    "aeroelm_request_seconds_bucket{{route=\"{route}\",le=\"{b}\"}} {c}"
                );
            }
            let _ = writeln!(
                out,
                "aeroelm_request_seconds_bucket{{route=\"{route}\",le=\"+Inf\"}} {}",
                h.total
            );
            let _ = writeln!(
                out,
                "aeroelm_request_seconds_sum{{route=\"{route}\"}} {}",
                h.sum
            );
            let _ = writeln!(
                out,
                "aeroelm_request_seconds_count{{route=\"{route}\"}} {}",
                h.total
            );
        }
        for (name, help, v) in [
            (
                "aeroelm_jobs_queued",
                "Heavy jobs waiting for a worker.",
                queued,
            ),
            ("aeroelm_jobs_running", "Heavy jobs running.", running),
            ("aeroelm_models_loaded", "Models in memory.", models),
        ] {
            let _ = writeln!(out, "# HELP {name} {help}\n# TYPE {name} gauge\n{name} {v}");
        }
        out
    }
}

/// Middleware: counts every request under its matched route template and writes one
/// access-log line. The line holds method, path, status and duration only: never headers
/// (the bearer token), the query or the body (record data belongs to the design office
/// that sent it).
pub async fn track(State(st): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or("unmatched", |m| m.as_str())
        .to_string();
    let method = req.method().clone();
    let path = req.uri().path().to_string();
    let start = Instant::now();
    let resp = next.run(req).await;
    let seconds = start.elapsed().as_secs_f64();
    let status = resp.status().as_u16();
    st.metrics.record(&route, status, seconds);
    tracing::info!(%method, %path, %route, status, ms = seconds * 1e3, "request");
    resp
}
