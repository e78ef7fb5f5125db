//! The HTTP edge: axum routes over the domain. Only this module knows JSON, status codes
//! and axum; [`error::Problem`] is the one place where failures become responses.
//!
//! - [`config`]: the configuration and CORS; [`state`]: models in memory, the store,
//!   readiness; [`work`]: the worker pool, time limits, jobs' plumbing; [`jobs`]: the jobs;
//!   [`replicas`]: with the database, model propagation and the shared job queue.
//! - [`extract`]: JSON bodies naming the faulty field, model ids, authorisation;
//!   `limit` reads every body under the size limit before a handler runs.
//! - `routes`: one router per resource, each handler documented where it is defined;
//!   [`openapi`]: the contract generated from them; [`dto`]: the wire types; [`csv`]: CSV
//!   bodies in and tables out; [`figures`]: what each SVG answer draws; [`metrics`]: Prometheus and the access log; [`serve`]:
//!   the accept loop.

pub mod config;
pub mod csv;
pub mod dto;
pub mod error;
pub mod extract;
pub mod figures;
pub mod jobs;
mod limit;
pub mod metrics;
pub mod openapi;
pub mod replicas;
mod routes;
mod serve;
pub mod state;
pub mod work;

pub use config::{Config, cors_origin};
pub use serve::serve;
pub use state::AppState;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::StatusCode;
use axum::middleware::from_fn_with_state;
use error::Problem;
use std::sync::Arc;
use tower_http::timeout::RequestBodyTimeoutLayer;

/// The router: every documented route, the problem+json fallbacks, and the layers (from
/// the outside in: body timeout, metrics and access log, body limit, CORS).
pub fn router(state: Arc<AppState>) -> Router {
    let limit = state.config.body_limit;
    let origins = state.config.cors_origins.clone();
    let (routes, _) = openapi::documented().split_for_parts();
    let routes = routes
        .fallback(|| async { Problem::new(StatusCode::NOT_FOUND, "not-found", "no such route") })
        .method_not_allowed_fallback(|| async {
            Problem::new(
                StatusCode::METHOD_NOT_ALLOWED,
                "method-not-allowed",
                "this route does not take that method (see the Allow header)",
            )
        });
    // Inside `track`, so that preflight requests are counted too.
    let routes = if origins.is_empty() {
        routes
    } else {
        routes.layer(config::cors(&origins))
    };
    routes
        .layer(DefaultBodyLimit::max(limit))
        .layer(from_fn_with_state(limit, limit::read_body))
        .layer(from_fn_with_state(state.clone(), metrics::track))
        .layer(RequestBodyTimeoutLayer::new(state.config.client_timeout))
        .with_state(state)
}
