//! `/jobs`: background jobs, polled and cancelled.

use crate::http::error::{AuthProblems, Problem, ProblemResponse, StorageProblems};
use crate::http::extract::Authorized;
use crate::http::jobs::{JobList, JobView};
use crate::http::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(list_jobs))
        .routes(routes!(get_job, cancel_job))
}

/// Recent jobs, newest first.
#[utoipa::path(get, path = "/jobs", operation_id = "list_jobs", tag = "jobs",
    responses(
        (status = 200, description = "Jobs", body = JobList),
        StorageProblems,
    ))]
async fn list_jobs(State(st): State<Arc<AppState>>) -> Result<Json<JobList>, Problem> {
    let jobs = match &st.shared {
        Some(shared) => shared.jobs().await?,
        None => st.jobs.list(),
    };
    Ok(Json(JobList { jobs }))
}

/// One job.
#[utoipa::path(get, path = "/jobs/{id}", operation_id = "get_job", tag = "jobs",
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = 200, description = "Job", body = JobView),
        (status = 404, response = ProblemResponse),
        StorageProblems,
    ))]
async fn get_job(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, Problem> {
    let view = match &st.shared {
        Some(shared) => shared.job(&id).await?,
        None => st.jobs.get(&id).map(|j| j.view()),
    };
    view.map(Json).ok_or_else(|| Problem::not_found("job", &id))
}

/// Cancel a job (needs the bearer token when the server has one).
#[utoipa::path(delete, path = "/jobs/{id}", operation_id = "cancel_job", tag = "jobs",
    security(("bearer" = []), ()),
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = 200, description = "Cancellation requested", body = JobView),
        (status = 404, response = ProblemResponse),
        AuthProblems,
        StorageProblems,
    ))]
async fn cancel_job(
    _: Authorized,
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, Problem> {
    if let Some(shared) = &st.shared {
        let view = shared.cancel(&id).await?;
        return view.map(Json).ok_or_else(|| Problem::not_found("job", &id));
    }
    let job = st
        .jobs
        .get(&id)
        .ok_or_else(|| Problem::not_found("job", &id))?;
    job.cancel.store(true, Ordering::Relaxed);
    Ok(Json(job.view()))
}
