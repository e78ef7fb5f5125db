//! `/models`: list, read, delete, and train (JSON or CSV).

use super::analysis::svg_response;
use crate::aero::records::RecordInput;
use crate::aero::training::train;
use crate::http::csv::{self, CsvQuery};
use crate::http::dto::{ModelList, ModelSummary, ModelVersions, TrainRequest, VersionDto};
use crate::http::error::{
    AuthProblems, BodyProblems, BusyProblems, ModelProblems, Problem, StorageProblems,
};
use crate::http::extract::{Authorized, Body, ModelId, ModelVersion, Submission};
use crate::http::figures;
use crate::http::jobs::{Job, JobView, Kind};
use crate::http::state::AppState;
use crate::http::work::{Outcome, TimeLimit};
use axum::Json;
use axum::extract::{FromRequest, RawQuery, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(list_models))
        .routes(routes!(get_model, delete_model))
        .routes(routes!(train_model))
        .routes(routes!(selection_plot))
        .routes(routes!(model_versions))
}

/// Every committed version of a model, oldest first.
#[utoipa::path(get, path = "/models/{id}/versions", operation_id = "model_versions", tag = "models",
    params(ModelId),
    responses(
        (status = 200, description = "Versions", body = ModelVersions),
        ModelProblems,
        StorageProblems,
    ))]
async fn model_versions(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
) -> Result<Json<ModelVersions>, Problem> {
    let versions = st.versions(&id).await?;
    Ok(Json(ModelVersions {
        versions: versions.into_iter().map(VersionDto::from).collect(),
    }))
}

/// The selection's validation error over neurons x lambda, the choice marked (SVG).
#[utoipa::path(get, path = "/models/{id}/selection.svg", operation_id = "selection_plot", tag = "models",
    params(ModelId, ModelVersion),
    responses(
        (status = 200, description = "Validation MSE against lambda, a line per neuron count, per motion and target", body = String, content_type = "image/svg+xml"),
        ModelProblems,
        StorageProblems,
    ))]
async fn selection_plot(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
    let networks = m.model.form.networks();
    if networks.iter().all(|(_, n)| n.selection.is_none()) {
        return Err(Problem::new(
            StatusCode::NOT_FOUND,
            "no-selection",
            "this model's neurons and lambda were given, not selected: there is no selection to plot",
        ));
    }
    svg_response(&figures::selection(&m))
}

/// All models.
#[utoipa::path(get, path = "/models", operation_id = "list_models", tag = "models",
    responses((status = 200, description = "Model summaries, by id", body = ModelList)))]
async fn list_models(State(st): State<Arc<AppState>>) -> Json<ModelList> {
    Json(ModelList {
        models: st.models.summaries(),
    })
}

/// One model.
#[utoipa::path(get, path = "/models/{id}", operation_id = "get_model", tag = "models",
    params(ModelId, ModelVersion),
    responses(
        (status = 200, description = "Summary", body = ModelSummary),
        ModelProblems,
        StorageProblems,
    ))]
async fn get_model(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
) -> Result<Json<ModelSummary>, Problem> {
    let m = st.model_at(&id, version).await?;
    Ok(Json(ModelSummary::of(&m)))
}

/// Delete a model (needs the bearer token when the server has one).
#[utoipa::path(delete, path = "/models/{id}", operation_id = "delete_model", tag = "models",
    security(("bearer" = []), ()),
    params(ModelId),
    responses(
        (status = 204, description = "Deleted"),
        AuthProblems,
        ModelProblems,
        StorageProblems,
    ))]
async fn delete_model(
    _: Authorized,
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
) -> Result<StatusCode, Problem> {
    st.delete(id).await?;
    Ok(StatusCode::NO_CONTENT)
}

fn is_csv(headers: &HeaderMap) -> bool {
    headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.trim_start().to_ascii_lowercase().starts_with("text/csv"))
}

/// Train (or retrain, as version + 1) a section model from a JSON body, or from a CSV
/// body (one row per sample) with the section and options as query parameters.
#[utoipa::path(post, path = "/models/{id}/train", operation_id = "train_model", tag = "models",
    security(("bearer" = []), ()),
    params(
        ModelId,
        ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job (202 + Location: /jobs/{id})"),
        CsvQuery,
    ),
    request_body(content(
        (TrainRequest = "application/json"),
        (String = "text/csv", example = "record,motion,wind_speed,time,displacement,lift,moment\nr1,heave,40,0,0,0,0\n"),
    )),
    responses(
        (status = 201, description = "Trained", body = ModelSummary),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        AuthProblems,
        BodyProblems,
        BusyProblems,
    ))]
async fn train_model(
    _: Authorized,
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    RawQuery(raw): RawQuery,
    sub: Submission,
    request: Request,
) -> Result<Response, Problem> {
    let query = CsvQuery::parse(raw.as_deref())?;
    let req = if is_csv(&sub.headers) {
        // Already buffered under the body limit (see `limit::read_body`).
        let bytes = axum::body::to_bytes(request.into_body(), usize::MAX)
            .await
            .map_err(|e| Problem::malformed(format!("reading the request body failed: {e}")))?;
        csv::parse(&bytes, &query)?
    } else {
        let Body(req) = Body::<TrainRequest>::from_request(request, &()).await?;
        if !query.is_empty() {
            return Err(Problem::invalid(
                "/query",
                "query options apply to CSV bodies only: put them in the JSON body",
            ));
        }
        req
    };
    let outcome = st
        .maybe_async(&sub, Kind::Train, move |st, job| {
            train_and_store(st, id, req, job)
        })
        .await?;
    Ok(match outcome {
        Outcome::Done(summary) => (StatusCode::CREATED, Json(summary)).into_response(),
        Outcome::Accepted(r) => r,
    })
}

async fn train_and_store(
    st: Arc<AppState>,
    id: String,
    req: TrainRequest,
    job: Option<Arc<Job>>,
) -> Result<ModelSummary, Problem> {
    let opts = req.training.options();
    let section = req.section.into();
    let records: Vec<RecordInput> = req.records.into_iter().map(RecordInput::from).collect();
    let model = st
        .heavy(job, TimeLimit::Unbounded, move |par, ctl| {
            Ok(train(&section, &records, &opts, ctl, par)?)
        })
        .await?;
    st.commit(id, model).await
}
