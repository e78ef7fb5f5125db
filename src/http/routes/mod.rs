//! One router per resource; [`all`] merges them. Each handler's `#[utoipa::path]` is
//! registered with its route in one `routes!` call, so the contract lists exactly the
//! routes that exist.

mod analysis;
mod bridge;
mod flutter;
mod harmonics;
mod health;
mod jobs;
mod models;
mod page;
mod reference;
mod response;

use super::state::AppState;
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;

/// Every route with its documentation.
pub fn all() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .merge(health::router())
        .merge(models::router())
        .merge(analysis::router())
        .merge(flutter::router())
        .merge(jobs::router())
        .merge(reference::router())
        .merge(page::router())
        .merge(response::router())
        .merge(harmonics::router())
}
