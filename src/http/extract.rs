//! Extractors: a JSON body whose errors name the field, a validated model id from the
//! path, and the write authorisation. A handler that takes [`Authorized`] cannot forget
//! the token check, and its signature shows that it needs one.

use super::error::Problem;
use super::jobs::Job;
use super::limit::RawBody;
use super::state::AppState;
use crate::store::{StoreError, valid_id};
use axum::body::Bytes;
use axum::extract::{FromRequest, FromRequestParts, Path, Request};
use axum::http::request::Parts;
use axum::http::{HeaderMap, Method, StatusCode, header};
use serde::de::DeserializeOwned;
use std::sync::Arc;
use subtle::ConstantTimeEq;

/// A JSON body whose rejections are problem details naming the field (a JSON pointer
/// built from the deserializer's own path, not from an error message's wording).
pub struct Body<T>(pub T);

fn is_json(headers: &HeaderMap) -> bool {
    let Some(ct) = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let essence = ct
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"))
}

/// A deserializer path (`records[0].dt`) as a JSON pointer (`/records/0/dt`).
fn pointer(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("/{index}")),
            Segment::Map { key } => {
                out.push('/');
                out.push_str(&key.replace('~', "~0").replace('/', "~1"));
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    out
}

/// Parses a JSON document into `T`; syntax faults are 400, shape and value faults 422.
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, Problem> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let at = pointer(e.path());
        let inner = e.into_inner();
        if inner.is_data() {
            Problem::invalid(at, strip_position(&inner.to_string()))
        } else {
            Problem::malformed(format!("the body is not valid JSON: {inner}"))
        }
    })?;
    de.end()
        .map_err(|e| Problem::malformed(format!("the body is not valid JSON: {e}")))?;
    Ok(value)
}

/// Parses an already parsed JSON value into `T`, naming the faulty field (422).
pub fn parse_value<T: DeserializeOwned>(value: serde_json::Value) -> Result<T, Problem> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let at = pointer(e.path());
        Problem::invalid(at, strip_position(&e.into_inner().to_string()))
    })
}

/// serde_json appends " at line L column C" to data errors; the pointer says where.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for Body<T> {
    type Rejection = Problem;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        if !is_json(req.headers()) {
            return Err(Problem::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-media-type",
                "expected Content-Type: application/json",
            ));
        }
        // The body is already buffered under the limit (see `limit::read_body`).
        let bytes = axum::body::Bytes::from_request(req, state)
            .await
            .map_err(|e| Problem::malformed(format!("reading the request body failed: {e}")))?;
        parse_json(&bytes).map(Body)
    }
}

/// A model id from the path, checked against the id rule (422 otherwise).
#[derive(utoipa::IntoParams)]
#[into_params(names("id"), parameter_in = Path)]
pub struct ModelId(
    /// Model id.
    #[param(pattern = r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")]
    pub String,
);

impl<S: Send + Sync> FromRequestParts<S> for ModelId {
    type Rejection = Problem;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Self::Rejection> {
        let Path(id) = Path::<String>::from_request_parts(parts, state)
            .await
            .map_err(|e| Problem::malformed(e.body_text()))?;
        if valid_id(&id) {
            Ok(ModelId(id))
        } else {
            Err(StoreError::InvalidId(id).into())
        }
    }
}

/// Proof that the request carries the server's bearer token (or that it has none): the
/// write routes take it.
pub struct Authorized;

impl FromRequestParts<Arc<AppState>> for Authorized {
    type Rejection = Problem;

    async fn from_request_parts(
        parts: &mut Parts,
        st: &Arc<AppState>,
    ) -> Result<Self, Self::Rejection> {
        let Some(token) = &st.config.token else {
            return Ok(Authorized);
        };
        // A job of the shared queue run here: its request was authorised when submitted.
        if parts.extensions.get::<Replay>().is_some() {
            return Ok(Authorized);
        }
        let given = parts
            .headers
            .get(header::AUTHORIZATION)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.strip_prefix("Bearer "))
            .unwrap_or("");
        if bool::from(given.as_bytes().ct_eq(token.as_bytes())) {
            Ok(Authorized)
        } else {
            Err(Problem::new(
                StatusCode::UNAUTHORIZED,
                "unauthorized",
                "missing or wrong bearer token",
            ))
        }
    }
}

/// Whether the client asked for an SVG plot (`Accept: image/svg+xml`).
pub fn wants_svg(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.contains("image/svg+xml"))
}

/// Whether the client asked for CSV (`Accept: text/csv`).
pub fn wants_csv(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.contains("text/csv"))
}

/// Marks a request as the run of a job taken from the shared queue (set only by this
/// replica's runner, never by a client: extensions do not cross the wire).
#[derive(Clone)]
pub struct Replay(pub Arc<Job>);

/// What [`AppState::maybe_async`] needs of a request: its headers (`Prefer`, `Accept`);
/// for a job of the shared queue, the request as it arrived (kept to be run by any
/// replica); and when the request is such a job being run here, the job.
pub struct Submission {
    /// The request's headers.
    pub headers: HeaderMap,
    /// Method.
    pub method: Method,
    /// Path and query.
    pub target: String,
    /// The body (`Prefer: respond-async` requests only).
    pub body: Option<Bytes>,
    /// The job this request runs (a replayed job of the shared queue).
    pub replay: Option<Arc<Job>>,
}

impl<S: Send + Sync> FromRequestParts<S> for Submission {
    type Rejection = Problem;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Self::Rejection> {
        Ok(Submission {
            headers: parts.headers.clone(),
            method: parts.method.clone(),
            target: parts
                .uri
                .path_and_query()
                .map_or_else(|| parts.uri.path().to_string(), |p| p.as_str().to_string()),
            body: parts.extensions.get::<RawBody>().map(|b| b.0.clone()),
            replay: parts.extensions.get::<Replay>().map(|r| r.0.clone()),
        })
    }
}

/// `?version=N`: a committed version of the model instead of the latest (kept by the
/// database store; the file store keeps only the latest). Other query keys are left to
/// the route.
#[derive(utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ModelVersion {
    /// A committed version (`GET /models/{id}/versions`); the latest when absent.
    #[param(minimum = 1)]
    pub version: Option<u64>,
}

impl<S: Send + Sync> FromRequestParts<S> for ModelVersion {
    type Rejection = Problem;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Self::Rejection> {
        let query = parts.uri.query().unwrap_or("");
        let mut version = None;
        for (k, v) in form_urlencoded::parse(query.as_bytes()) {
            if k == "version" {
                match v.parse::<u64>() {
                    Ok(n) if n >= 1 => version = Some(n),
                    _ => {
                        return Err(Problem::invalid(
                            "/query/version",
                            format!("{v:?} is not a version (a whole number from 1)"),
                        ));
                    }
                }
            }
        }
        Ok(ModelVersion { version })
    }
}
