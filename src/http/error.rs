//! The one place where failures become HTTP responses: RFC 9457 problem details
//! (`application/problem+json`), 4xx for every fault of the request, 5xx only for the
//! server's own.

use crate::aero::AeroError;
use crate::elm::ElmError;
use crate::store::StoreError;
use axum::Json;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// One field-level fault.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, ToSchema)]
pub struct FieldError {
    /// JSON pointer into the request body (`/records/3/dt`).
    pub pointer: String,
    /// What is wrong.
    pub detail: String,
}

/// A problem response (RFC 9457 problem details, `application/problem+json`). It is
/// also read back: a shared job's problem is stored as JSON.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Problem {
    /// Problem type URI (a stable tag).
    #[serde(rename = "type")]
    pub kind: String,
    /// Short title.
    pub title: String,
    /// HTTP status.
    pub status: u16,
    /// Human-readable detail naming the field.
    pub detail: String,
    /// Field errors.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<FieldError>,
    #[serde(skip)]
    #[schema(ignore)]
    retry_after: Option<u64>,
}

impl Problem {
    /// A problem with a status, a type tag and a detail.
    pub fn new(status: StatusCode, kind: &str, detail: impl Into<String>) -> Self {
        Self {
            kind: format!("urn:aeroelm:problem:{kind}"),
            title: status.canonical_reason().unwrap_or("error").to_string(),
            status: status.as_u16(),
            detail: detail.into(),
            errors: Vec::new(),
            retry_after: None,
        }
    }

    /// 422 naming one field (the pointer "" is the whole body: the detail alone).
    pub fn invalid(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        let (pointer, detail) = (pointer.into(), detail.into());
        let summary = match pointer.as_str() {
            "" => detail.clone(),
            at => format!("{at}: {detail}"),
        };
        let mut p = Self::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid-value", summary);
        p.errors.push(FieldError { pointer, detail });
        p
    }

    /// 404 for an unknown model or job.
    pub fn not_found(what: &str, id: &str) -> Self {
        Self::new(
            StatusCode::NOT_FOUND,
            "not-found",
            format!("no {what} {id:?}"),
        )
    }

    /// 413: the body is over the configured limit.
    pub fn too_large() -> Self {
        Self::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            "too-large",
            "request body exceeds the configured limit",
        )
    }

    /// 408: the body paused longer than the client timeout.
    pub fn body_timeout() -> Self {
        Self::new(
            StatusCode::REQUEST_TIMEOUT,
            "body-timeout",
            "the request body stalled longer than the server's client timeout",
        )
    }

    /// 400: the request cannot be read at all (syntax, encoding, a broken body).
    pub fn malformed(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "malformed", detail)
    }

    /// 503 with Retry-After (seconds).
    pub fn busy(detail: impl Into<String>, retry_after: u64) -> Self {
        let mut p = Self::new(StatusCode::SERVICE_UNAVAILABLE, "busy", detail);
        p.retry_after = Some(retry_after);
        p
    }

    /// 503 with Retry-After: the database cannot be reached now.
    pub fn unavailable(detail: impl Into<String>) -> Self {
        let detail = detail.into();
        tracing::warn!(%detail, "storage unavailable");
        let mut p = Self::new(StatusCode::SERVICE_UNAVAILABLE, "unavailable", detail);
        p.retry_after = Some(5);
        p
    }

    /// 500: a fault of the server, logged.
    pub fn internal(detail: impl Into<String>) -> Self {
        let detail = detail.into();
        tracing::error!(%detail, "internal error");
        Self::new(StatusCode::INTERNAL_SERVER_ERROR, "internal", detail)
    }
}

impl IntoResponse for Problem {
    fn into_response(self) -> Response {
        let status = StatusCode::from_u16(self.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let retry = self.retry_after;
        let mut resp = (status, Json(self)).into_response();
        resp.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        if let Some(s) = retry {
            resp.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(s));
        }
        resp
    }
}

/// Domain paths are slash-separated from the request root (`records/3/dt`); a JSON
/// pointer adds the leading slash.
impl From<AeroError> for Problem {
    fn from(e: AeroError) -> Self {
        match e {
            AeroError::Invalid { path, reason } if path.is_empty() => Self::invalid("", reason),
            AeroError::Invalid { path, reason } => Self::invalid(format!("/{path}"), reason),
            AeroError::Engine { context, source } => Self::from_elm(source, &context),
            AeroError::Cancelled => Self::cancelled(),
        }
    }
}

impl From<StoreError> for Problem {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::InvalidId(id) => Self::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "invalid-id",
                format!("model id {id:?} must match ^[A-Za-z0-9][A-Za-z0-9._-]{{0,63}}$"),
            ),
            StoreError::Io(m) => Self::internal(m),
            // Short: a replica's store recovers by itself when the database returns.
            StoreError::Unavailable(m) => Self::unavailable(m),
            StoreError::Conflict(m) => Self::new(StatusCode::CONFLICT, "conflict", m),
        }
    }
}

impl From<crate::plot::PlotError> for Problem {
    /// Drawing a computed result cannot fail on the request's account.
    fn from(e: crate::plot::PlotError) -> Self {
        Self::internal(e.to_string())
    }
}

impl From<tokio::task::JoinError> for Problem {
    fn from(e: tokio::task::JoinError) -> Self {
        Self::internal(format!("worker failed: {e}"))
    }
}

impl Problem {
    /// Maps an engine error; `context` says which part of the model it concerns.
    fn from_elm(e: ElmError, context: &str) -> Self {
        // Engine parameters all come from the request's `training` object.
        let field = |what: &str| format!("/training/{what}");
        match e {
            ElmError::OutOfRange { what, value, range } => {
                Self::invalid(field(what), format!("{value} is out of range: {range}"))
            }
            ElmError::TooFewGroups { folds, groups } => Self::invalid(
                "/training/folds",
                format!(
                    "{folds} folds need at least {folds} distinct reduced velocities per motion ({context} has {groups})"
                ),
            ),
            ElmError::Empty { what } => Self::invalid(field(what), "must not be empty"),
            ElmError::Cancelled => Self::cancelled(),
            ElmError::Numerical(m) => Self::internal(format!("{context}: {m}")),
            other @ (ElmError::NonFinite { .. } | ElmError::Shape { .. }) => Self::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "invalid-value",
                format!("{context}: {other}"),
            ),
        }
    }

    fn cancelled() -> Self {
        Self::new(StatusCode::CONFLICT, "cancelled", "the work was cancelled")
    }
}

/// The reusable response of every documented failure: a [`Problem`] as
/// `application/problem+json`.
pub struct ProblemResponse;

impl<'s> utoipa::ToResponse<'s> for ProblemResponse {
    fn response() -> (
        &'s str,
        utoipa::openapi::RefOr<utoipa::openapi::response::Response>,
    ) {
        use utoipa::openapi::{ContentBuilder, Ref, ResponseBuilder};
        let content = ContentBuilder::new()
            .schema(Some(Ref::from_schema_name("Problem")))
            .build();
        let response = ResponseBuilder::new()
            .description("Problem details (RFC 9457)")
            .content("application/problem+json", content)
            .build();
        ("Problem", response.into())
    }
}

/// Documented failures of a group of routes, each a [`ProblemResponse`]: the lists the
/// handlers' `#[utoipa::path]` attributes share.
macro_rules! problem_set {
    ($(#[$doc:meta])* $name:ident: $($status:literal),+) => {
        $(#[$doc])*
        pub struct $name;

        impl utoipa::IntoResponses for $name {
            fn responses() -> std::collections::BTreeMap<
                String,
                utoipa::openapi::RefOr<utoipa::openapi::response::Response>,
            > {
                [$($status),+]
                    .into_iter()
                    .map(|s: u16| {
                        (s.to_string(), utoipa::openapi::Ref::from_response_name("Problem").into())
                    })
                    .collect()
            }
        }
    };
}

problem_set!(
    /// A JSON or CSV body: malformed (400), stalled (408), too large (413), of the wrong
    /// media type (415), invalid (422).
    BodyProblems: 400, 408, 413, 415, 422
);
problem_set!(
    /// A model named by the request: unknown (404) or not a valid id (422).
    ModelProblems: 404, 422
);
problem_set!(
    /// Synchronous analysis past the server's limit (504).
    TimeoutProblems: 504
);
problem_set!(
    /// Heavy work beyond the workers and the queue (503 + Retry-After), or past the
    /// analysis limit (504).
    HeavyProblems: 503, 504
);
problem_set!(
    /// Beyond the workers and the queue (503 + Retry-After).
    BusyProblems: 503
);
problem_set!(
    /// A write without the server's token (401).
    AuthProblems: 401
);
problem_set!(
    /// With the database store: the database cannot be reached now (503 + Retry-After).
    StorageProblems: 503
);
