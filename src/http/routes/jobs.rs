//! `/jobs`: background jobs, polled and cancelled.

use crate::http::error::{AuthProblems, Problem, ProblemResponse};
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
    responses((status = 200, description = "Jobs", body = JobList)))]
async fn list_jobs(State(st): State<Arc<AppState>>) -> Json<JobList> {
    Json(JobList {
        jobs: st.jobs.list(),
    })
}

/// One job.
#[utoipa::path(get, path = "/jobs/{id}", operation_id = "get_job", tag = "jobs",
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = 200, description = "Job", body = JobView),
        (status = 404, response = ProblemResponse),
    ))]
async fn get_job(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, Problem> {
    st.jobs
        .get(&id)
        .map(|j| Json(j.view()))
        .ok_or_else(|| Problem::not_found("job", &id))
}

/// Cancel a job (needs the bearer token when the server has one).
#[utoipa::path(delete, path = "/jobs/{id}", operation_id = "cancel_job", tag = "jobs",
    security(("bearer" = []), ()),
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = 200, description = "Cancellation requested", body = JobView),
        (status = 404, response = ProblemResponse),
        AuthProblems,
    ))]
async fn cancel_job(
    _: Authorized,
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, Problem> {
    let job = st
        .jobs
        .get(&id)
        .ok_or_else(|| Problem::not_found("job", &id))?;
    job.cancel.store(true, Ordering::Relaxed);
    Ok(Json(job.view()))
}
