//! The shared job queue from a replica's side: submit, read, cancel; take jobs while a
//! worker is free and run each as the request that arrived (through this replica's own
//! router, marked as a [`Replay`] of the job); heartbeat the running ones; reap the
//! jobs of replicas that stopped heartbeating.

use super::{Shared, TICK};
use crate::http::error::Problem;
use crate::http::extract::{Replay, Submission};
use crate::http::jobs::{Job, JobView, Kind, Status};
use crate::http::state::AppState;
use crate::http::work::busy;
use crate::store::pg::jobs::{Claimed, JobRow, Submitted};
use axum::Router;
use axum::body::Body;
use axum::extract::Request;
use axum::http::{StatusCode, header};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};
use tower::ServiceExt;

/// Jobs waiting in the shared queue at most; beyond that 503 + Retry-After.
const MAX_QUEUED: i64 = 256;
/// Newest jobs `GET /jobs` lists.
const LIST: i64 = 200;
/// How often the running jobs' heartbeat (and progress) is written.
const HEARTBEAT: Duration = Duration::from_secs(1);

impl Shared {
    /// Queues a validated request as a job of the shared queue.
    pub async fn submit(&self, sub: &Submission, kind: Kind) -> Result<JobView, Problem> {
        let body = sub
            .body
            .as_ref()
            .ok_or_else(|| Problem::internal("the job's request body was not kept"))?;
        let job = Submitted {
            kind: kind.name().to_string(),
            method: sub.method.to_string(),
            target: sub.target.clone(),
            content_type: (sub.headers.get(header::CONTENT_TYPE))
                .and_then(|v| v.to_str().ok())
                .map(str::to_string),
            body: body.to_vec(),
        };
        let row = self.db.submit_job(&job, MAX_QUEUED).await?;
        view(row.ok_or_else(busy)?)
    }

    /// One job, whichever replica runs it.
    pub async fn job(&self, id: &str) -> Result<Option<JobView>, Problem> {
        self.db.job(id).await?.map(view).transpose()
    }

    /// The newest jobs, newest first.
    pub async fn jobs(&self) -> Result<Vec<JobView>, Problem> {
        self.db.jobs(LIST).await?.into_iter().map(view).collect()
    }

    /// Requests cancellation (reaching the replica running it by notification).
    pub async fn cancel(&self, id: &str) -> Result<Option<JobView>, Problem> {
        self.cancel_here(id);
        self.db.cancel_job(id).await?.map(view).transpose()
    }

    /// Jobs of the shared queue running here.
    pub fn running_here(&self) -> usize {
        self.running.lock().expect("lock").len()
    }

    /// Sets the cancellation flag of job `id` if it runs here.
    pub(super) fn cancel_here(&self, id: &str) {
        if let Some(job) = self.running.lock().expect("lock").get(id) {
            job.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// Fails the jobs of silent replicas, forgets old finished jobs; only once this
    /// replica has reached the database for a whole heartbeat timeout (see `may_reap`).
    pub(super) async fn reap(&self) {
        if !self.may_reap() {
            return;
        }
        let template = serde_json::to_value(Problem::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "replica-lost",
            "",
        ))
        .expect("a problem serialises");
        let o = &self.options;
        match self
            .db
            .reap(o.heartbeat_timeout, o.job_retention, &template)
            .await
        {
            Ok((failed, _)) if failed > 0 => {
                tracing::warn!(failed, "failed jobs whose replica stopped heartbeating");
            }
            Ok(_) => {}
            Err(e) => tracing::debug!(error = %e, "reaping jobs failed"),
        }
    }
}

/// The API view of a stored job.
fn view(row: JobRow) -> Result<JobView, Problem> {
    let kind = Kind::parse(&row.kind)
        .ok_or_else(|| Problem::internal(format!("job {} has kind {:?}", row.id, row.kind)))?;
    let status = Status::parse(&row.status)
        .ok_or_else(|| Problem::internal(format!("job {} has status {:?}", row.id, row.status)))?;
    let error = row
        .problem
        .map(serde_json::from_value::<Problem>)
        .transpose()
        .map_err(|e| Problem::internal(format!("job {}: stored problem: {e}", row.id)))?;
    Ok(JobView::stored(
        (row.id, kind, status),
        row.progress,
        row.created_at,
        (row.result, error),
        row.owner,
    ))
}

/// Takes queued jobs while a worker is free, on a notification or every [`TICK`].
pub(super) async fn run_jobs(shared: Arc<Shared>, st: Arc<AppState>, app: Router) {
    loop {
        tokio::select! {
            _ = shared.wake.notified() => {}
            _ = tokio::time::sleep(TICK) => {}
        }
        // Draining or without its database, a replica takes no new work.
        while st.is_ready() {
            let Some(permit) = st.workers.try_permit() else {
                break;
            };
            let claimed = match shared.db.claim_job(&shared.options.replica).await {
                Ok(Some(c)) => c,
                Ok(None) => break,
                Err(e) => {
                    tracing::debug!(error = %e, "taking a job failed");
                    break;
                }
            };
            // The job may name a model committed just before it was submitted, whose
            // notification this replica has not handled yet: catch up first.
            if let Err(e) = shared.resync(&st.models).await {
                tracing::debug!(error = %e, "re-sync before a job failed");
            }
            let Some(kind) = Kind::parse(&claimed.request.kind) else {
                let p = Problem::internal(format!("unknown job kind {:?}", claimed.request.kind));
                finish(&shared, &claimed.id, "failed", None, Some(&p)).await;
                continue;
            };
            let job = Arc::new(Job::taken(
                claimed.id.clone(),
                kind,
                claimed.created_at.clone(),
                permit,
            ));
            tokio::spawn(run_one(shared.clone(), app.clone(), job, claimed));
        }
    }
}

/// Runs one taken job's request here and records its outcome.
async fn run_one(shared: Arc<Shared>, app: Router, job: Arc<Job>, claimed: Claimed) {
    let id = claimed.id;
    tracing::info!(job = %id, kind = job.kind.name(), "running a job of the shared queue");
    shared
        .running
        .lock()
        .expect("lock")
        .insert(id.clone(), job.clone());
    let r = claimed.request;
    let mut request = Request::builder().method(r.method.as_str()).uri(&r.target);
    if let Some(ct) = &r.content_type {
        request = request.header(header::CONTENT_TYPE, ct);
    }
    let outcome = match request.body(Body::from(r.body)) {
        Ok(mut request) => {
            request.extensions_mut().insert(Replay(job.clone()));
            let response = app.oneshot(request).await.unwrap_or_else(|e| match e {});
            let status = response.status();
            let bytes = axum::body::to_bytes(response.into_body(), usize::MAX)
                .await
                .unwrap_or_default();
            if status.is_success() {
                Ok(serde_json::from_slice(&bytes).unwrap_or(serde_json::Value::Null))
            } else {
                Err(
                    serde_json::from_slice::<Problem>(&bytes).unwrap_or_else(|_| {
                        Problem::internal(format!("the job's request answered {status}"))
                    }),
                )
            }
        }
        Err(e) => Err(Problem::internal(format!("the job's request: {e}"))),
    };
    match outcome {
        Ok(v) => finish(&shared, &id, "succeeded", Some(&v), None).await,
        Err(_) if job.cancel.load(Ordering::Relaxed) => {
            finish(&shared, &id, "cancelled", None, None).await
        }
        Err(p) => finish(&shared, &id, "failed", None, Some(&p)).await,
    }
    shared.running.lock().expect("lock").remove(&id);
    // Its worker is free again: take the next job now, not at the next tick.
    drop(job);
    shared.wake.notify_one();
}

/// Records an outcome, retrying while the database is away, for as long as the job is
/// still this replica's (until the heartbeat timeout; then the reaper has failed it).
async fn finish(
    shared: &Shared,
    id: &str,
    status: &str,
    result: Option<&serde_json::Value>,
    problem: Option<&Problem>,
) {
    let problem = problem.map(|p| serde_json::to_value(p).expect("a problem serialises"));
    let deadline = Instant::now() + shared.options.heartbeat_timeout;
    let owner = &shared.options.replica;
    loop {
        match (shared.db)
            .finish_job(id, owner, status, result, problem.as_ref())
            .await
        {
            Ok(true) => return,
            Ok(false) => {
                tracing::warn!(job = id, "the job was failed by the reaper meanwhile");
                return;
            }
            Err(e) if Instant::now() < deadline => {
                tracing::debug!(job = id, error = %e, "recording the outcome failed; retrying");
                tokio::time::sleep(TICK).await;
            }
            Err(e) => {
                tracing::error!(job = id, error = %e, "the job's outcome could not be recorded");
                return;
            }
        }
    }
}

/// Renews the running jobs every [`HEARTBEAT`], writing their progress, and picks up
/// cancellations whose notification was missed.
pub(super) async fn heartbeat(shared: Arc<Shared>) {
    loop {
        tokio::time::sleep(HEARTBEAT).await;
        let running: Vec<(String, f64)> = (shared.running.lock().expect("lock").iter())
            .map(|(id, j)| (id.clone(), j.progress()))
            .collect();
        match shared.db.heartbeat(&shared.options.replica, &running).await {
            Ok(cancelled) => cancelled.iter().for_each(|id| shared.cancel_here(id)),
            Err(e) => tracing::debug!(error = %e, "heartbeat failed"),
        }
    }
}
