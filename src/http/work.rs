//! Heavy work: a worker pool with a bounded queue on the blocking threads, cancellation
//! when a request ends early, the analysis time limit, and `Prefer: respond-async` jobs.

use super::config::Config;
use super::error::Problem;
use super::extract::Submission;
use super::jobs::{Job, JobView, Kind};
use super::state::AppState;
use crate::control::Control;
use axum::Json;
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use faer::Par;
use std::future::Future;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// How long synchronous work may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeLimit {
    /// An analysis: bounded by [`Config::analysis_timeout`] (504 past it).
    Analysis,
    /// A training: as long as it takes (cancelled only when the client goes away).
    Unbounded,
}

/// The heavy-work pool: `workers` at once, `queue` waiting at most.
pub struct Workers {
    permits: Arc<Semaphore>,
    waiting: AtomicUsize,
    queue: usize,
    workers: usize,
    job_threads: usize,
    solo_threads: usize,
}

impl Workers {
    /// The pool of a configuration.
    pub fn new(config: &Config) -> Self {
        Self {
            permits: Arc::new(Semaphore::new(config.workers.max(1))),
            waiting: AtomicUsize::new(0),
            queue: config.queue,
            workers: config.workers.max(1),
            job_threads: config.job_threads.max(1),
            solo_threads: config.solo_threads.max(config.job_threads).max(1),
        }
    }

    /// Requests waiting for a worker now.
    pub fn waiting(&self) -> usize {
        self.waiting.load(Ordering::SeqCst)
    }

    /// A worker permit if one is free now (the shared queue's runner takes jobs with it).
    pub fn try_permit(&self) -> Option<OwnedSemaphorePermit> {
        self.permits.clone().try_acquire_owned().ok()
    }

    /// Whether a new job could wait for a worker now.
    fn has_capacity(&self) -> bool {
        self.permits.available_permits() > 0 || self.waiting() < self.queue
    }

    /// Runs `work` on the blocking pool once a worker is free; 503 when the queue is full.
    /// A job taken from the shared queue brings the permit it was taken with (`held`).
    async fn run<T: Send + 'static>(
        &self,
        held: Option<OwnedSemaphorePermit>,
        cancel: &Arc<AtomicBool>,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        let permit = match held.map_or_else(|| self.permits.clone().try_acquire_owned(), Ok) {
            Ok(p) => p,
            Err(_) => {
                if self.waiting.fetch_add(1, Ordering::SeqCst) >= self.queue {
                    self.waiting.fetch_sub(1, Ordering::SeqCst);
                    return Err(busy());
                }
                // The count must fall even when the wait is abandoned (timeout, client gone).
                let _waiting = Waiting(&self.waiting);
                self.permits
                    .clone()
                    .acquire_owned()
                    .await
                    .map_err(|_| Problem::internal("worker pool closed"))?
            }
        };
        // Alone (this job holds the only permit taken and nobody waits): every core. The
        // choice holds for the whole job; work arriving later gets `job_threads`.
        let alone = self.permits.available_permits() + 1 == self.workers && self.waiting() == 0;
        let par = Par::rayon(if alone {
            self.solo_threads
        } else {
            self.job_threads
        });
        let cancel = cancel.clone();
        tokio::task::spawn_blocking(move || {
            // The permit lives as long as the work, not the request: an abandoned request's
            // work still occupies its worker until it reaches a cancellation checkpoint.
            let _permit = permit;
            work(par, Control::none().with_cancel(&cancel))
        })
        .await?
    }
}

pub(super) fn busy() -> Problem {
    Problem::busy("all workers are busy and the queue is full", 5)
}

/// Counts one request waiting for a worker while it exists.
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Sets a cancellation flag when dropped.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Whether the request says `Prefer: respond-async`.
pub(super) fn prefers_async(headers: &HeaderMap) -> bool {
    headers
        .get_all("prefer")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .any(|v| {
            v.split(',')
                .any(|p| p.trim().eq_ignore_ascii_case("respond-async"))
        })
}

impl AppState {
    /// Runs heavy blocking work on a worker. A job's cancellation flag and progress are
    /// wired into the work's [`Control`]. Without a job the work is cancelled when the
    /// request ends early and bounded as `limit` says.
    pub async fn heavy<T: Send + 'static>(
        &self,
        job: Option<Arc<Job>>,
        limit: TimeLimit,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        match job {
            Some(job) => {
                let cancel = job.cancel.clone();
                self.workers
                    .run(job.take_permit(), &cancel, move |par, ctl| {
                        job.start();
                        let progress = |f: f64| job.set_progress(f);
                        work(par, ctl.with_progress(&progress))
                    })
                    .await
            }
            None => {
                let limit = (limit == TimeLimit::Analysis).then_some(self.config.analysis_timeout);
                let hint = "send `Prefer: respond-async` to run it as a job";
                timed(limit, hint, |flag| async move {
                    self.workers.run(None, &flag, work).await
                })
                .await
            }
        }
    }

    /// A synchronous analysis in the blocking pool (no worker permit: it is light enough
    /// to run beside the heavy work) under the analysis timeout; its [`Control`] is
    /// cancelled when the request ends early.
    pub async fn analysis<T: Send + 'static>(
        &self,
        work: impl FnOnce(Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        let limit = Some(self.config.analysis_timeout);
        timed(limit, "split it into smaller requests", |flag| async move {
            tokio::task::spawn_blocking(move || work(Control::none().with_cancel(&flag))).await?
        })
        .await
    }

    /// Runs `work` as a job when the request says `Prefer: respond-async` (202 +
    /// Location: [`Outcome::Accepted`]), else waits for it ([`Outcome::Done`]). With the
    /// database, the job goes to the shared queue and any replica with a free worker
    /// runs the request as it arrived; the replayed request (`sub.replay`) then runs
    /// `work` here with the job's progress and cancellation.
    pub async fn maybe_async<T: serde::Serialize + Send + 'static, F>(
        self: &Arc<Self>,
        sub: &Submission,
        kind: Kind,
        work: impl FnOnce(Arc<Self>, Option<Arc<Job>>) -> F + Send + 'static,
    ) -> Result<Outcome<T>, Problem>
    where
        F: Future<Output = Result<T, Problem>> + Send + 'static,
    {
        if let Some(job) = &sub.replay {
            return Ok(Outcome::Done(work(self.clone(), Some(job.clone())).await?));
        }
        if kind == Kind::Train {
            // A training's answer is stored: refuse it now rather than after the work.
            self.writable()?;
        }
        if !prefers_async(&sub.headers) {
            return Ok(Outcome::Done(work(self.clone(), None).await?));
        }
        if let Some(shared) = &self.shared {
            return Ok(Outcome::Accepted(accepted(shared.submit(sub, kind).await?)));
        }
        if !self.workers.has_capacity() {
            return Err(busy());
        }
        let job = self.jobs.create(kind);
        let view = job.view();
        let (st, j) = (self.clone(), job.clone());
        tokio::spawn(async move {
            let out = work(st, Some(j.clone())).await;
            j.finish(out.and_then(|v| {
                serde_json::to_value(v).map_err(|e| Problem::internal(e.to_string()))
            }));
        });
        Ok(Outcome::Accepted(accepted(view)))
    }

    /// Heavy analysis work on a worker under the analysis time limit, or as a job
    /// (`Prefer: respond-async`, unbounded): what the flutter, response and limit-cycle
    /// routes share before rendering their synchronous answers.
    pub async fn analysis_job<T: serde::Serialize + Send + 'static>(
        self: &Arc<Self>,
        sub: &Submission,
        kind: Kind,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<Outcome<T>, Problem> {
        self.maybe_async(sub, kind, move |st, job| async move {
            st.heavy(job, TimeLimit::Analysis, work).await
        })
        .await
    }
}

/// 202 with the job's view and its Location.
fn accepted(view: JobView) -> Response {
    let location = format!("/jobs/{}", view.id());
    (
        StatusCode::ACCEPTED,
        [(header::LOCATION, location)],
        Json(view),
    )
        .into_response()
}

/// What [`AppState::maybe_async`] gives back.
pub enum Outcome<T> {
    /// The synchronous answer, for the handler to render.
    Done(T),
    /// 202 with the job's view and Location.
    Accepted(Response),
}

/// Bounds synchronous work by `limit` (504 past it, `hint` says what to do instead).
/// `work` gets a cancellation flag; when the request ends early, by the timeout or
/// because the client went away, the flag is set so that the work stops at its next
/// checkpoint instead of running on unobserved.
async fn timed<T, F>(
    limit: Option<Duration>,
    hint: &str,
    work: impl FnOnce(Arc<AtomicBool>) -> F,
) -> Result<T, Problem>
where
    F: Future<Output = Result<T, Problem>>,
{
    let cancel = Arc::new(AtomicBool::new(false));
    let work = work(cancel.clone());
    // Setting the flag after the work has finished is harmless: nothing reads it then.
    let _cancel = CancelOnDrop(cancel);
    let Some(limit) = limit else {
        return work.await;
    };
    match tokio::time::timeout(limit, work).await {
        Ok(r) => r,
        Err(_) => Err(Problem::new(
            StatusCode::GATEWAY_TIMEOUT,
            "timeout",
            format!(
                "the analysis did not finish within the server's limit of {} s; {hint}",
                limit.as_secs_f64()
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::{LoadReport, ModelStore, StoreError, StoredModel};

    struct NoStore;

    impl ModelStore for NoStore {
        fn load_all(&self) -> LoadReport {
            LoadReport::default()
        }
        fn put(&self, _: &StoredModel) -> Result<(), StoreError> {
            Ok(())
        }
        fn delete(&self, _: &str) -> Result<bool, StoreError> {
            Ok(false)
        }
    }

    #[tokio::test]
    async fn a_job_alone_gets_every_core_and_shares_them_otherwise() {
        let config = Config {
            token: None,
            body_limit: 1 << 10,
            workers: 2,
            queue: 2,
            job_threads: 1,
            solo_threads: 2,
            analysis_timeout: Duration::from_secs(5),
            client_timeout: Duration::from_secs(1),
            cors_origins: Vec::new(),
        };
        let st = AppState::new(Arc::new(NoStore), config);
        let degree = |st: Arc<AppState>| async move {
            st.heavy(None, TimeLimit::Unbounded, |par, _| Ok(par.degree()))
                .await
                .unwrap()
        };
        assert_eq!(degree(st.clone()).await, 2, "alone");
        let other = st.workers.permits.clone().acquire_owned().await.unwrap();
        assert_eq!(degree(st.clone()).await, 1, "beside another job");
        drop(other);
        assert_eq!(degree(st).await, 2, "alone again");
    }

    #[tokio::test]
    async fn a_timed_out_analysis_is_cancelled_and_frees_its_worker() {
        let config = Config {
            token: None,
            body_limit: 1 << 10,
            workers: 1,
            queue: 1,
            job_threads: 1,
            solo_threads: 1,
            analysis_timeout: Duration::from_millis(20),
            client_timeout: Duration::from_secs(1),
            cors_origins: Vec::new(),
        };
        let st = AppState::new(Arc::new(NoStore), config);
        // Timed out while queued: the queue count falls back.
        let held = st.workers.permits.clone().acquire_owned().await.unwrap();
        let out = st.heavy(None, TimeLimit::Analysis, |_, _| Ok(())).await;
        assert_eq!(out.unwrap_err().status, 504);
        assert_eq!(st.workers.waiting(), 0);
        drop(held);
        // Timed out while running: the work is cancelled and gives its worker back.
        let stopped = Arc::new(AtomicBool::new(false));
        let seen = stopped.clone();
        let out = st
            .heavy(None, TimeLimit::Analysis, move |_, ctl| {
                // Work that only ends through its cancellation checkpoint.
                while ctl.checkpoint().is_ok() {
                    std::thread::sleep(Duration::from_millis(1));
                }
                seen.store(true, Ordering::SeqCst);
                Ok(())
            })
            .await;
        assert_eq!(out.unwrap_err().status, 504);
        let permit =
            tokio::time::timeout(Duration::from_secs(5), st.workers.permits.acquire()).await;
        assert!(permit.is_ok(), "the worker was not released");
        assert!(stopped.load(Ordering::SeqCst));
        assert_eq!(st.workers.waiting(), 0);
    }
}
