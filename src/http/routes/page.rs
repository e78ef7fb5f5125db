//! The page at `/`: one HTML file with its CSS and JavaScript inline, embedded in the
//! binary (no build step, no CDN; every URL it fetches is relative to the page, so it
//! works offline and under a gateway's path prefix).

use crate::http::state::AppState;
use axum::http::header;
use axum::response::IntoResponse;
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

const PAGE: &str = include_str!("page.html");

/// The page may talk to this origin only: inline script and style, plots as blob: images.
const POLICY: &str = "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; \
     img-src blob: data:; connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new().routes(routes!(page))
}

/// The browser page: models, training with progress, derivative and flutter plots.
#[utoipa::path(get, path = "/", operation_id = "page", tag = "page",
    responses((status = 200, description = "The page", body = String, content_type = "text/html")))]
async fn page() -> impl IntoResponse {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CONTENT_SECURITY_POLICY, POLICY),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        PAGE,
    )
}
