//! Background jobs for long work (training, flutter searches): `Prefer: respond-async`
//! turns a request into a job that can be polled and cancelled.

use super::error::Problem;
use serde::Serialize;
use serde_json::Value;
use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use tokio::sync::OwnedSemaphorePermit;
use utoipa::ToSchema;

/// Finished jobs kept for polling.
const KEEP: usize = 200;

/// A job's status as the API shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Waiting for a worker.
    Queued,
    /// Running.
    Running,
    /// Finished with a result.
    Succeeded,
    /// Finished with an error.
    Failed,
    /// Stopped through DELETE.
    Cancelled,
}

/// What a job does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A training.
    Train,
    /// A flutter search.
    Flutter,
    /// A response history.
    Response,
    /// A bifurcation diagram.
    LimitCycles,
}

impl Kind {
    /// The wire name (as in the API).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Train => "train",
            Kind::Flutter => "flutter",
            Kind::Response => "response",
            Kind::LimitCycles => "limit-cycles",
        }
    }

    /// The kind of a wire name.
    pub fn parse(name: &str) -> Option<Kind> {
        [
            Kind::Train,
            Kind::Flutter,
            Kind::Response,
            Kind::LimitCycles,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }
}

impl Status {
    /// The status of a wire name.
    pub fn parse(name: &str) -> Option<Status> {
        Some(match name {
            "queued" => Status::Queued,
            "running" => Status::Running,
            "succeeded" => Status::Succeeded,
            "failed" => Status::Failed,
            "cancelled" => Status::Cancelled,
            _ => return None,
        })
    }
}

/// A job's state: the outcome lives in the variant that has one.
#[derive(Debug)]
enum State {
    Queued,
    Running,
    Succeeded(Value),
    Failed(Problem),
    Cancelled,
}

impl State {
    fn status(&self) -> Status {
        match self {
            State::Queued => Status::Queued,
            State::Running => Status::Running,
            State::Succeeded(_) => Status::Succeeded,
            State::Failed(_) => Status::Failed,
            State::Cancelled => Status::Cancelled,
        }
    }
}

/// One job.
pub struct Job {
    /// Id.
    pub id: String,
    /// What it does.
    pub kind: Kind,
    /// RFC 3339 creation time.
    pub created_at: String,
    state: Mutex<State>,
    progress: AtomicU64,
    /// Set by DELETE; polled by the computation.
    pub cancel: Arc<AtomicBool>,
    /// The worker permit of a job taken from the shared queue: taken while a worker was
    /// free, handed to the work (see `Workers::run`).
    permit: Mutex<Option<OwnedSemaphorePermit>>,
}

/// The job as the API shows it.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct JobView {
    /// Id (`/jobs/{id}`).
    id: String,
    kind: Kind,
    status: Status,
    /// Fraction done, in [0, 1].
    #[schema(minimum = 0, maximum = 1)]
    progress: f64,
    /// RFC 3339.
    #[schema(format = DateTime)]
    created_at: String,
    /// The answer the synchronous request would have given (succeeded jobs).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    result: Option<Value>,
    /// Why it failed (failed jobs).
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<Problem>,
    /// The replica that runs (or ran) it, with the database store.
    #[serde(skip_serializing_if = "Option::is_none")]
    replica: Option<String>,
}

impl JobView {
    /// The view of a job of the shared queue (`replica`: its owner, once taken).
    pub fn stored(
        (id, kind, status): (String, Kind, Status),
        progress: f64,
        created_at: String,
        (result, error): (Option<Value>, Option<Problem>),
        replica: Option<String>,
    ) -> JobView {
        JobView {
            id,
            kind,
            status,
            progress,
            created_at,
            result,
            error,
            replica,
        }
    }

    /// Its id.
    pub fn id(&self) -> &str {
        &self.id
    }
}

/// `GET /jobs`.
#[derive(Debug, Serialize, ToSchema)]
pub struct JobList {
    /// Recent jobs, newest first.
    pub jobs: Vec<JobView>,
}

impl Job {
    fn new(id: String, kind: Kind, created_at: String, state: State) -> Job {
        Job {
            id,
            kind,
            created_at,
            state: Mutex::new(state),
            progress: AtomicU64::new(0),
            cancel: Arc::new(AtomicBool::new(false)),
            permit: Mutex::new(None),
        }
    }

    /// A job of the shared queue that this replica took, holding the worker `permit`.
    pub fn taken(id: String, kind: Kind, created_at: String, permit: OwnedSemaphorePermit) -> Job {
        let job = Job::new(id, kind, created_at, State::Running);
        *job.permit.lock().expect("lock") = Some(permit);
        job
    }

    /// The worker permit the job holds, once.
    pub fn take_permit(&self) -> Option<OwnedSemaphorePermit> {
        self.permit.lock().expect("lock").take()
    }

    /// Progress in [0, 1].
    pub fn progress(&self) -> f64 {
        f64::from_bits(self.progress.load(Ordering::Relaxed))
    }

    /// Reports progress in [0, 1].
    pub fn set_progress(&self, f: f64) {
        self.progress
            .store(f.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
    }

    /// Marks the job running.
    pub fn start(&self) {
        let mut s = self.state.lock().expect("lock");
        if matches!(*s, State::Queued) {
            *s = State::Running;
        }
    }

    /// Records the outcome.
    pub fn finish(&self, outcome: Result<Value, Problem>) {
        let mut s = self.state.lock().expect("lock");
        *s = match outcome {
            Ok(v) => {
                self.set_progress(1.0);
                State::Succeeded(v)
            }
            Err(_) if self.cancel.load(Ordering::Relaxed) => State::Cancelled,
            Err(p) => State::Failed(p),
        };
    }

    /// The status alone (no copy of a result).
    pub fn status(&self) -> Status {
        self.state.lock().expect("lock").status()
    }

    /// The API view.
    pub fn view(&self) -> JobView {
        let s = self.state.lock().expect("lock");
        let (result, error) = match &*s {
            State::Succeeded(v) => (Some(v.clone()), None),
            State::Failed(p) => (None, Some(p.clone())),
            _ => (None, None),
        };
        JobView {
            id: self.id.clone(),
            kind: self.kind,
            status: s.status(),
            progress: self.progress(),
            created_at: self.created_at.clone(),
            result,
            error,
            replica: None,
        }
    }

    /// True once finished.
    pub fn done(&self) -> bool {
        !matches!(self.status(), Status::Queued | Status::Running)
    }
}

/// Jobs by id, their creation order, and the id counter.
#[derive(Default)]
struct Table {
    by_id: HashMap<String, Arc<Job>>,
    order: VecDeque<String>,
    counter: u64,
}

/// All jobs of the process.
#[derive(Default)]
pub struct Jobs {
    inner: Mutex<Table>,
}

impl Jobs {
    /// A new queued job.
    pub fn create(&self, kind: Kind) -> Arc<Job> {
        let mut g = self.inner.lock().expect("lock");
        g.counter += 1;
        let id = format!("job-{}-{}", g.counter, std::process::id());
        let created_at = humantime::format_rfc3339_seconds(std::time::SystemTime::now());
        let job = Arc::new(Job::new(
            id.clone(),
            kind,
            created_at.to_string(),
            State::Queued,
        ));
        g.by_id.insert(id.clone(), job.clone());
        g.order.push_back(id);
        // Forget the oldest finished jobs beyond the limit.
        while g.order.len() > KEEP {
            let Some(pos) = g
                .order
                .iter()
                .position(|j| g.by_id.get(j).is_none_or(|x| x.done()))
            else {
                break;
            };
            if let Some(old) = g.order.remove(pos) {
                g.by_id.remove(&old);
            }
        }
        job
    }

    /// A job by id.
    pub fn get(&self, id: &str) -> Option<Arc<Job>> {
        self.inner.lock().expect("lock").by_id.get(id).cloned()
    }

    /// Recent jobs, newest first.
    pub fn list(&self) -> Vec<JobView> {
        let g = self.inner.lock().expect("lock");
        g.order
            .iter()
            .rev()
            .filter_map(|id| g.by_id.get(id))
            .map(|j| j.view())
            .collect()
    }

    /// Jobs queued and running (reads statuses only: a scrape copies no results).
    pub fn counts(&self) -> (usize, usize) {
        let g = self.inner.lock().expect("lock");
        let mut c = (0, 0);
        for j in g.by_id.values() {
            match j.status() {
                Status::Queued => c.0 += 1,
                Status::Running => c.1 += 1,
                _ => {}
            }
        }
        c
    }
}
