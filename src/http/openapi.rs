//! The OpenAPI contract, generated from the handlers' `#[utoipa::path]` attributes and
//! the wire types' schemas. `openapi.yaml` in the repository is this output, checked by
//! a test (`cargo run -- openapi > openapi.yaml` regenerates it).

use super::error::{Problem, ProblemResponse};
use super::routes;
use std::sync::OnceLock;
use utoipa::openapi::OpenApi as Doc;
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::{Modify, OpenApi};
use utoipa_axum::router::OpenApiRouter;

/// Everything of the contract that is not a route.
#[derive(OpenApi)]
#[openapi(
    info(
        title = "aeroelm",
        description = "Extreme-learning-machine models of the self-excited aerodynamic loads of bridge decks: \
training from forced-oscillation records, forces under arbitrary motion, Scanlan flutter derivatives and flutter. \
SI units, radians, Scanlan signs (h and lift positive downward, pitch and moment positive nose-up). \
Errors are RFC 9457 problem details. Train, model deletion and job cancellation need \
`Authorization: Bearer <token>` when the server has a token. Synchronous analyses are bounded by the \
server's analysis timeout (504 past it, the work is cancelled); `Prefer: respond-async` runs trainings \
and flutter searches as jobs, which are not bounded. A wrong method on a route is 405 with Allow; a \
request body that stalls longer than the server's client timeout is 408; one over the body limit is 413 \
(answered at once to `Expect: 100-continue`)."
    ),
    components(schemas(Problem), responses(ProblemResponse)),
    modifiers(&BearerScheme),
    tags(
        (name = "health", description = "Liveness, readiness, metrics, this contract"),
        (name = "models", description = "Stored section models"),
        (name = "analysis", description = "Forces, derivatives, comparison metrics"),
        (name = "flutter", description = "Critical flutter wind speed"),
        (name = "jobs", description = "Background jobs"),
        (name = "reference", description = "The flat plate (Theodorsen)"),
    )
)]
struct ApiDoc;

struct BearerScheme;

impl Modify for BearerScheme {
    fn modify(&self, doc: &mut Doc) {
        let scheme =
            SecurityScheme::Http(HttpBuilder::new().scheme(HttpAuthScheme::Bearer).build());
        doc.components
            .get_or_insert_with(Default::default)
            .add_security_scheme("bearer", scheme);
    }
}

/// The routes with the whole contract; [`super::router`] takes the router part.
pub(super) fn documented() -> OpenApiRouter<std::sync::Arc<super::AppState>> {
    let mut base = ApiDoc::openapi();
    base.info.version = env!("CARGO_PKG_VERSION").to_string();
    OpenApiRouter::with_openapi(base).merge(routes::all())
}

/// The contract.
pub fn contract() -> Doc {
    documented().split_for_parts().1
}

/// The contract as YAML (made once).
pub fn yaml() -> &'static str {
    static YAML: OnceLock<String> = OnceLock::new();
    YAML.get_or_init(|| {
        contract()
            .to_yaml()
            .unwrap_or_else(|e| format!("# the contract did not serialise: {e}\n"))
    })
}
