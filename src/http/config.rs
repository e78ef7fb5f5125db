//! Service configuration and the CORS allow-list built from it.

use axum::http::{HeaderName, HeaderValue, Method, header};
use std::time::Duration;
use tower_http::cors::{AllowOrigin, CorsLayer};

/// Service configuration.
#[derive(Debug, Clone)]
pub struct Config {
    /// Bearer token guarding writes; None: open.
    pub token: Option<String>,
    /// Largest request body (bytes).
    pub body_limit: usize,
    /// Heavy jobs (training, flutter searches) at once.
    pub workers: usize,
    /// Heavy jobs waiting at most; beyond that 503 + Retry-After.
    pub queue: usize,
    /// Threads one heavy job's dense algebra may use while other heavy work runs or waits.
    /// Bounded so that predictions keep their latency while trainings run.
    pub job_threads: usize,
    /// Threads a heavy job may use when it is the only one (nothing else running or
    /// queued): every core, since predictions run on the async threads beside it.
    pub solo_threads: usize,
    /// Longest a synchronous analysis (large predictions, derivatives, flutter, compare) may
    /// take, queueing included; beyond it 504 and the work is cancelled. Jobs
    /// (`Prefer: respond-async`) and synchronous trainings are not bounded.
    pub analysis_timeout: Duration,
    /// Longest a client may take to send a request head (then it is disconnected, see
    /// [`super::serve`]) or pause between two pieces of a body (then 408): a slow or
    /// stalled client would otherwise hold a connection, and memory, indefinitely.
    pub client_timeout: Duration,
    /// Browser origins allowed by CORS (see [`cors_origin`]); empty: no CORS headers at
    /// all, so browsers keep the same-origin policy (the default).
    pub cors_origins: Vec<HeaderValue>,
}

/// Parses one CORS origin of the allow-list: `http(s)://host[:port]`, exactly as a browser
/// sends it in `Origin` (no path, no trailing slash). There is no wildcard: the API takes
/// bearer tokens, and an open origin list is a decision to make origin by origin.
pub fn cors_origin(s: &str) -> Result<HeaderValue, String> {
    let rest = s
        .strip_prefix("https://")
        .or_else(|| s.strip_prefix("http://"))
        .ok_or_else(|| format!("CORS origin {s:?} must start with http:// or https://"))?;
    if rest.is_empty() || rest.contains(['/', '*', ' ', ',']) {
        return Err(format!(
            "CORS origin {s:?} must be scheme://host[:port] with no path or wildcard"
        ));
    }
    HeaderValue::from_str(s).map_err(|_| format!("CORS origin {s:?} is not a valid header value"))
}

/// The CORS layer for an allow-list of origins.
pub(super) fn cors(origins: &[HeaderValue]) -> CorsLayer {
    CorsLayer::new()
        .allow_origin(AllowOrigin::list(origins.iter().cloned()))
        .allow_methods([Method::GET, Method::POST, Method::DELETE])
        .allow_headers([
            header::AUTHORIZATION,
            header::CONTENT_TYPE,
            header::ACCEPT,
            HeaderName::from_static("prefer"),
        ])
        .expose_headers([header::LOCATION, header::RETRY_AFTER])
        .max_age(Duration::from_secs(600))
}
