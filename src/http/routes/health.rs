//! Health, metrics and the contract itself.

use crate::http::dto::{Readiness, SkippedFile};
use crate::http::openapi;
use crate::http::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(live))
        .routes(routes!(ready))
        .routes(routes!(metrics))
        .routes(routes!(contract))
}

/// Liveness.
#[utoipa::path(get, path = "/health/live", operation_id = "live", tag = "health",
    responses((status = 200, description = "The process is alive")))]
async fn live() -> StatusCode {
    StatusCode::OK
}

/// Readiness: 503 before the store is loaded, while draining, and while the database
/// (when there is one) does not answer, with the reason.
#[utoipa::path(get, path = "/health/ready", operation_id = "ready", tag = "health",
    responses(
        (status = 200, description = "Ready", body = Readiness),
        (status = 503, description = "Not ready", body = Readiness),
    ))]
async fn ready(State(st): State<Arc<AppState>>) -> Response {
    let body = Readiness {
        ready: st.is_ready(),
        models: st.models.len(),
        skipped: st.skipped().into_iter().map(SkippedFile::from).collect(),
        reason: st.unready_reason(),
    };
    let status = if body.ready {
        StatusCode::OK
    } else {
        StatusCode::SERVICE_UNAVAILABLE
    };
    (status, Json(body)).into_response()
}

/// Prometheus metrics.
#[utoipa::path(get, path = "/metrics", operation_id = "metrics", tag = "health",
    responses((status = 200, description = "Exposition text", content_type = "text/plain", body = String)))]
async fn metrics(State(st): State<Arc<AppState>>) -> Response {
    let (queued, running) = st.jobs.counts();
    let queued = queued.max(st.workers.waiting());
    // This replica's share of the shared queue (the queue itself is every replica's).
    let running = running + st.shared.as_ref().map_or(0, |s| s.running_here());
    (
        [(header::CONTENT_TYPE, "text/plain; version=0.0.4")],
        st.metrics.render(queued, running, st.models.len()),
    )
        .into_response()
}

/// This contract (generated from the code).
#[utoipa::path(get, path = "/openapi.yaml", operation_id = "openapi", tag = "health",
    responses((status = 200, description = "OpenAPI YAML", content_type = "application/yaml", body = Object)))]
async fn contract() -> Response {
    (
        [(header::CONTENT_TYPE, "application/yaml")],
        openapi::yaml(),
    )
        .into_response()
}
