//! The HTTP edge: axum routes over the domain. Only this module knows JSON, status codes
//! and axum; [`error::Problem`] is the one place where failures become responses.

pub mod csv;
pub mod dto;
pub mod error;
pub mod jobs;
mod limit;
pub mod metrics;
mod serve;

pub use serve::serve;

use crate::aero::derivatives::{DerivativeTable, extract};
use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::metrics::{CompareOptions, compare};
use crate::aero::model::{PredictionInput, SectionModel, train};
use crate::control::Control;
use crate::dynamics::frequency::frequency_domain;
use crate::dynamics::search::{SearchOptions, time_domain_search};
use crate::store::{ModelStore, Skipped, StoredModel, valid_id};
use axum::extract::rejection::JsonRejection;
use axum::extract::{FromRequest, Path, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use dto::*;
use error::Problem;
use faer::Par;
use jobs::{Job, Jobs};
use serde::de::DeserializeOwned;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, RwLock};
use std::time::{Duration, Instant};
use subtle::ConstantTimeEq;
use tokio::sync::Semaphore;

/// Service configuration.
#[derive(Debug, Clone)]
pub struct Config {
    /// Bearer token guarding writes; None: open.
    pub token: Option<String>,
    /// Largest request body (bytes).
    pub body_limit: usize,
    /// Heavy jobs (training, flutter searches) at once.
    pub workers: usize,
    /// Heavy jobs waiting at most; beyond that 503 + Retry-After.
    pub queue: usize,
    /// Threads one heavy job's dense algebra may use. Bounded so that predictions keep
    /// their latency while a training runs.
    pub job_threads: usize,
    /// Longest a synchronous analysis (large predictions, derivatives, flutter, compare) may
    /// take, queueing included; beyond it 504 and the work is cancelled. Jobs
    /// (`Prefer: respond-async`) and synchronous trainings are not bounded.
    pub analysis_timeout: Duration,
    /// Longest a client may take to send a request head (then it is disconnected, see
    /// [`serve`]) or pause between two pieces of a body (then 408): a slow or stalled
    /// client would otherwise hold a connection, and memory, indefinitely.
    pub client_timeout: Duration,
    /// Browser origins allowed by CORS (see [`cors_origin`]); empty: no CORS headers at
    /// all, so browsers keep the same-origin policy (the default).
    pub cors_origins: Vec<HeaderValue>,
}

/// Parses one CORS origin of the allow-list: `http(s)://host[:port]`, exactly as a browser
/// sends it in `Origin` (no path, no trailing slash). There is no wildcard: the API takes
/// bearer tokens, and an open origin list is a decision to make origin by origin.
pub fn cors_origin(s: &str) -> Result<HeaderValue, String> {
    let rest = s
        .strip_prefix("https://")
        .or_else(|| s.strip_prefix("http://"))
        .ok_or_else(|| format!("CORS origin {s:?} must start with http:// or https://"))?;
    if rest.is_empty() || rest.contains(['/', '*', ' ', ',']) {
        return Err(format!(
            "CORS origin {s:?} must be scheme://host[:port] with no path or wildcard"
        ));
    }
    HeaderValue::from_str(s).map_err(|_| format!("CORS origin {s:?} is not a valid header value"))
}

fn cors(origins: &[HeaderValue]) -> tower_http::cors::CorsLayer {
    use axum::http::{HeaderName, Method};
    tower_http::cors::CorsLayer::new()
        .allow_origin(tower_http::cors::AllowOrigin::list(origins.iter().cloned()))
        .allow_methods([Method::GET, Method::POST, Method::DELETE])
        .allow_headers([
            header::AUTHORIZATION,
            header::CONTENT_TYPE,
            header::ACCEPT,
            HeaderName::from_static("prefer"),
        ])
        .expose_headers([header::LOCATION, header::RETRY_AFTER])
        .max_age(Duration::from_secs(600))
}

/// Shared state of the server.
pub struct AppState {
    models: RwLock<HashMap<String, Arc<StoredModel>>>,
    store: Arc<dyn ModelStore>,
    config: Config,
    ready: AtomicBool,
    skipped: RwLock<Vec<Skipped>>,
    heavy: Arc<Semaphore>,
    waiting: AtomicUsize,
    /// Serialises writes of one store (version numbers must not race).
    writes: tokio::sync::Mutex<()>,
    jobs: Jobs,
    metrics: metrics::Metrics,
}

impl AppState {
    /// State over `store`; not ready until [`AppState::load`].
    pub fn new(store: Arc<dyn ModelStore>, config: Config) -> Arc<Self> {
        Arc::new(Self {
            models: RwLock::new(HashMap::new()),
            store,
            heavy: Arc::new(Semaphore::new(config.workers.max(1))),
            config,
            ready: AtomicBool::new(false),
            skipped: RwLock::new(Vec::new()),
            waiting: AtomicUsize::new(0),
            writes: tokio::sync::Mutex::new(()),
            jobs: Jobs::default(),
            metrics: metrics::Metrics::default(),
        })
    }

    /// Loads the store (blocking I/O off the async threads) and becomes ready.
    pub async fn load(self: &Arc<Self>) {
        let store = self.store.clone();
        let report = tokio::task::spawn_blocking(move || store.load_all())
            .await
            .unwrap_or_default();
        for s in &report.skipped {
            tracing::warn!(file = %s.file, reason = %s.reason, "model file skipped");
        }
        let mut map = self.models.write().expect("lock");
        for m in report.models {
            map.insert(m.id.clone(), Arc::new(m));
        }
        *self.skipped.write().expect("lock") = report.skipped;
        self.ready.store(true, Ordering::SeqCst);
    }

    /// Marks the server as draining (readiness 503).
    pub fn drain(&self) {
        self.ready.store(false, Ordering::SeqCst);
    }

    fn model(&self, id: &str) -> Result<Arc<StoredModel>, Problem> {
        self.models
            .read()
            .expect("lock")
            .get(id)
            .cloned()
            .ok_or_else(|| Problem::not_found("model", id))
    }

    fn authorize(&self, headers: &HeaderMap) -> Result<(), Problem> {
        let Some(token) = &self.config.token else {
            return Ok(());
        };
        let given = headers
            .get(header::AUTHORIZATION)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.strip_prefix("Bearer "))
            .unwrap_or("");
        if bool::from(given.as_bytes().ct_eq(token.as_bytes())) {
            Ok(())
        } else {
            Err(Problem::new(
                StatusCode::UNAUTHORIZED,
                "unauthorized",
                "missing or wrong bearer token",
            ))
        }
    }

    /// Runs heavy blocking work under the worker semaphore with a bounded queue. A job's
    /// cancellation flag and progress are wired into the work's [`Control`]. Without a job
    /// the work is cancelled when the request ends early and, for an analysis (`bounded`),
    /// bounded by the analysis timeout (see [`AppState::timed`]); a synchronous training
    /// may take as long as it takes.
    async fn heavy<T: Send + 'static>(
        &self,
        job: Option<Arc<Job>>,
        bounded: bool,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        match job {
            Some(job) => {
                let cancel = job.cancel.clone();
                self.run_heavy(&cancel, move |par, ctl| {
                    job.start();
                    let progress = |f: f64| job.set_progress(f);
                    work(par, ctl.with_progress(&progress))
                })
                .await
            }
            None => {
                self.timed(
                    bounded.then_some(self.config.analysis_timeout),
                    "send `Prefer: respond-async` to run it as a job",
                    |flag| async move { self.run_heavy(&flag, work).await },
                )
                .await
            }
        }
    }

    async fn run_heavy<T: Send + 'static>(
        &self,
        cancel: &Arc<AtomicBool>,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        let permit = match self.heavy.clone().try_acquire_owned() {
            Ok(p) => p,
            Err(_) => {
                if self.waiting.fetch_add(1, Ordering::SeqCst) >= self.config.queue {
                    self.waiting.fetch_sub(1, Ordering::SeqCst);
                    return Err(Problem::busy(
                        "all workers are busy and the queue is full",
                        5,
                    ));
                }
                // The count must fall even when the wait is abandoned (timeout, client gone).
                let _waiting = Waiting(&self.waiting);
                self.heavy
                    .clone()
                    .acquire_owned()
                    .await
                    .map_err(|_| Problem::internal("worker pool closed"))?
            }
        };
        let par = Par::rayon(self.config.job_threads.max(1));
        let cancel = cancel.clone();
        tokio::task::spawn_blocking(move || {
            // The permit lives as long as the work, not the request: an abandoned request's
            // work still occupies its worker until it reaches a cancellation checkpoint.
            let _permit = permit;
            work(par, Control::none().with_cancel(&cancel))
        })
        .await
        .map_err(|e| Problem::internal(format!("worker failed: {e}")))?
    }

    /// Bounds synchronous work by `limit` (504 past it, `hint` says what to do instead).
    /// `work` gets a cancellation flag; when the request ends early, by the timeout or
    /// because the client went away, the flag is set so that the work stops at its next
    /// checkpoint instead of running on unobserved.
    async fn timed<T, F>(
        &self,
        limit: Option<Duration>,
        hint: &str,
        work: impl FnOnce(Arc<AtomicBool>) -> F,
    ) -> Result<T, Problem>
    where
        F: std::future::Future<Output = Result<T, Problem>>,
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

    /// A synchronous analysis in the blocking pool under the analysis timeout; its
    /// [`Control`] is cancelled when the request ends early.
    async fn analysis<T: Send + 'static>(
        &self,
        work: impl FnOnce(Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        let limit = Some(self.config.analysis_timeout);
        self.timed(limit, "split it into smaller requests", |flag| async move {
            tokio::task::spawn_blocking(move || work(Control::none().with_cancel(&flag)))
                .await
                .map_err(|e| Problem::internal(format!("worker failed: {e}")))?
        })
        .await
    }

    /// Whether a new job could wait for a worker now.
    fn has_capacity(&self) -> bool {
        self.heavy.available_permits() > 0
            || self.waiting.load(Ordering::SeqCst) < self.config.queue
    }

    /// Runs `work` as a job when the request says `Prefer: respond-async` (202 + Location),
    /// else waits for it (`status` + body).
    async fn maybe_async<T: serde::Serialize + Send + 'static, F>(
        self: &Arc<Self>,
        headers: &HeaderMap,
        kind: &'static str,
        status: StatusCode,
        work: impl FnOnce(Arc<Self>, Option<Arc<Job>>) -> F + Send + 'static,
    ) -> Result<Response, Problem>
    where
        F: std::future::Future<Output = Result<T, Problem>> + Send + 'static,
    {
        let prefer_async = headers
            .get_all("prefer")
            .iter()
            .filter_map(|v| v.to_str().ok())
            .any(|v| {
                v.split(',')
                    .any(|p| p.trim().eq_ignore_ascii_case("respond-async"))
            });
        if !prefer_async {
            let out = work(self.clone(), None).await?;
            return Ok((status, Json(out)).into_response());
        }
        if !self.has_capacity() {
            return Err(Problem::busy(
                "all workers are busy and the queue is full",
                5,
            ));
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
        let location = format!("/jobs/{}", job.id);
        Ok((
            StatusCode::ACCEPTED,
            [(header::LOCATION, location)],
            Json(view),
        )
            .into_response())
    }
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

/// JSON body whose rejections are problem details naming the field.
pub struct Body<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for Body<T> {
    type Rejection = Problem;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        match Json::<T>::from_request(req, state).await {
            Ok(Json(v)) => Ok(Body(v)),
            Err(rej) => Err(rejection(rej)),
        }
    }
}

/// `records[0].dt` -> `/records/0/dt`.
fn serde_path_to_pointer(path: &str) -> String {
    let mut out = String::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            out.push('/');
            out.push_str(&rest[..i]);
            rest = &rest[i..];
            while let (Some(a), Some(b)) = (rest.find('['), rest.find(']')) {
                out.push('/');
                out.push_str(&rest[a + 1..b]);
                rest = &rest[b + 1..];
            }
        } else {
            out.push('/');
            out.push_str(rest);
        }
    }
    out
}

fn rejection(rej: JsonRejection) -> Problem {
    let status = rej.status();
    let text = rej.body_text();
    match rej {
        // axum has already told a length-limit failure apart (413, below); its error box
        // hides the LengthLimitError from a downcast.
        JsonRejection::BytesRejection(e) if status != StatusCode::PAYLOAD_TOO_LARGE => {
            limit::body_read_problem(&e)
        }
        JsonRejection::JsonDataError(_) => {
            // axum reports "<prefix>: <serde path>: <message>".
            let tail = text.split_once(": ").map_or(text.as_str(), |(_, t)| t);
            match tail.split_once(": ") {
                Some((path, msg)) if !path.contains(' ') => {
                    Problem::invalid(serde_path_to_pointer(path), msg.to_string())
                }
                _ => Problem::invalid("", tail.to_string()),
            }
        }
        JsonRejection::JsonSyntaxError(_) => {
            Problem::new(StatusCode::BAD_REQUEST, "malformed", text)
        }
        JsonRejection::MissingJsonContentType(_) => Problem::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported-media-type",
            "expected Content-Type: application/json",
        ),
        _ if status == StatusCode::PAYLOAD_TOO_LARGE => Problem::too_large(),
        _ => Problem::new(StatusCode::BAD_REQUEST, "malformed", text),
    }
}

fn id_checked(id: &str) -> Result<(), Problem> {
    if valid_id(id) {
        Ok(())
    } else {
        Err(Problem::from_store(crate::store::StoreError::InvalidId(
            id.into(),
        )))
    }
}

/// The repository's OpenAPI description, served at `/openapi.yaml`.
pub const OPENAPI: &str = include_str!("../../openapi.yaml");

/// The router.
pub fn router(state: Arc<AppState>) -> Router {
    let limit = state.config.body_limit;
    let origins = state.config.cors_origins.clone();
    let routes = Router::new()
        .route("/health/live", get(|| async { StatusCode::OK }))
        .route("/health/ready", get(ready))
        .route("/models", get(list_models))
        .route("/models/{id}", get(get_model).delete(delete_model))
        .route("/models/{id}/train", post(train_model))
        .route("/models/{id}/predict", post(predict))
        .route("/models/{id}/derivatives", post(derivatives))
        .route("/models/{id}/flutter", post(model_flutter))
        .route("/flutter", post(flutter))
        .route("/jobs", get(list_jobs))
        .route("/jobs/{id}", get(get_job).delete(cancel_job))
        .route("/compare", post(compare_series))
        .route("/reference/flat-plate/records", post(flat_plate_records))
        .route("/reference/flat-plate/derivatives", post(flat_plate_table))
        .route("/metrics", get(render_metrics))
        .route(
            "/openapi.yaml",
            get(|| async { ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI) }),
        )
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
        routes.layer(cors(&origins))
    };
    routes
        .layer(axum::extract::DefaultBodyLimit::max(limit))
        .layer(axum::middleware::from_fn_with_state(
            limit,
            limit::read_body,
        ))
        .layer(axum::middleware::from_fn_with_state(state.clone(), track))
        .layer(tower_http::timeout::RequestBodyTimeoutLayer::new(
            state.config.client_timeout,
        ))
        .with_state(state)
}

async fn ready(State(st): State<Arc<AppState>>) -> Response {
    let skipped = st.skipped.read().expect("lock").clone();
    let body = serde_json::json!({
        "ready": st.ready.load(Ordering::SeqCst),
        "models": st.models.read().expect("lock").len(),
        "skipped": skipped,
    });
    let status = if st.ready.load(Ordering::SeqCst) {
        StatusCode::OK
    } else {
        StatusCode::SERVICE_UNAVAILABLE
    };
    (status, Json(body)).into_response()
}

async fn list_models(State(st): State<Arc<AppState>>) -> Json<serde_json::Value> {
    let mut models: Vec<ModelSummary> = st
        .models
        .read()
        .expect("lock")
        .values()
        .map(|m| ModelSummary::of(m))
        .collect();
    models.sort_by(|a, b| a.id.cmp(&b.id));
    Json(serde_json::json!({ "models": models }))
}

async fn get_model(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<ModelSummary>, Problem> {
    id_checked(&id)?;
    let m = st.model(&id)?;
    Ok(Json(ModelSummary::of(&m)))
}

async fn delete_model(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<StatusCode, Problem> {
    st.authorize(&headers)?;
    id_checked(&id)?;
    st.model(&id)?;
    to_completion(async move {
        let _w = st.writes.lock().await;
        st.model(&id)?;
        let store = st.store.clone();
        let sid = id.clone();
        tokio::task::spawn_blocking(move || store.delete(&sid))
            .await
            .map_err(|e| Problem::internal(e.to_string()))?
            .map_err(Problem::from_store)?;
        st.models.write().expect("lock").remove(&id);
        Ok(StatusCode::NO_CONTENT)
    })
    .await
}

/// Runs a store mutation to its end on its own task, even when the request is dropped
/// midway (client gone): the file on disk and the map in memory must agree.
async fn to_completion<T: Send + 'static>(
    work: impl std::future::Future<Output = Result<T, Problem>> + Send + 'static,
) -> Result<T, Problem> {
    tokio::spawn(work)
        .await
        .map_err(|e| Problem::internal(format!("store task failed: {e}")))?
}

async fn train_model(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    axum::extract::Query(query): axum::extract::Query<HashMap<String, String>>,
    headers: HeaderMap,
    request: Request,
) -> Result<Response, Problem> {
    st.authorize(&headers)?;
    id_checked(&id)?;
    let is_csv = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.trim_start().to_ascii_lowercase().starts_with("text/csv"));
    let req = if is_csv {
        let bytes = axum::body::to_bytes(request.into_body(), st.config.body_limit)
            .await
            .map_err(|e| limit::body_read_problem(&e))?;
        let text = std::str::from_utf8(&bytes).map_err(|_| {
            Problem::new(
                StatusCode::BAD_REQUEST,
                "malformed",
                "CSV body is not UTF-8",
            )
        })?;
        csv::parse(text, &query)?
    } else {
        Body::<TrainRequest>::from_request(request, &()).await?.0
    };
    st.maybe_async(
        &headers,
        "train",
        StatusCode::CREATED,
        move |st, job| async move { train_and_store(st, id, req, job).await },
    )
    .await
}

async fn train_and_store(
    st: Arc<AppState>,
    id: String,
    req: TrainRequest,
    job: Option<Arc<Job>>,
) -> Result<ModelSummary, Problem> {
    let opts = req.training.options();
    let model = st
        .heavy(job, false, move |par, ctl| {
            train(&req.section, &req.records, &opts, ctl, par)
                .map_err(|e| Problem::from_aero(e, ""))
        })
        .await?;
    to_completion(commit(st, id, model)).await
}

/// Stores a trained model as the next version of `id`, then swaps it in.
async fn commit(
    st: Arc<AppState>,
    id: String,
    model: SectionModel,
) -> Result<ModelSummary, Problem> {
    let _w = st.writes.lock().await;
    let version = st
        .models
        .read()
        .expect("lock")
        .get(&id)
        .map_or(1, |m| m.version + 1);
    let stored = StoredModel {
        id: id.clone(),
        version,
        created_at: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        model,
    };
    let store = st.store.clone();
    let to_write = stored.clone();
    tokio::task::spawn_blocking(move || store.put(&to_write))
        .await
        .map_err(|e| Problem::internal(e.to_string()))?
        .map_err(Problem::from_store)?;
    let summary = ModelSummary::of(&stored);
    // Readers hold an Arc of the old model or get the new one: never a mix.
    st.models
        .write()
        .expect("lock")
        .insert(id, Arc::new(stored));
    Ok(summary)
}

/// Predictions above this many samples leave the async threads.
const INLINE_SAMPLES: usize = 20_000;

async fn predict(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    Body(req): Body<PredictionInput>,
) -> Result<Response, Problem> {
    id_checked(&id)?;
    let m = st.model(&id)?;
    let n = req
        .heave
        .as_ref()
        .or(req.pitch.as_ref())
        .map_or(0, Vec::len);
    let run = move || {
        m.model
            .predict(&req, Par::Seq)
            .map_err(|e| Problem::from_aero(e, ""))
    };
    // The prediction itself has no checkpoints; its cost is bounded by the body limit.
    let p = if n <= INLINE_SAMPLES {
        run()?
    } else {
        st.analysis(move |_| run()).await?
    };
    Ok(Json(p).into_response())
}

fn wants_csv(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.contains("text/csv"))
}

fn table_csv(t: &DerivativeTable) -> String {
    let mut out = String::from("reduced_velocity,H1,H2,H3,H4,A1,A2,A3,A4\n");
    for i in 0..t.len() {
        let row: Vec<String> = std::iter::once(t.reduced_velocity[i])
            .chain(t.columns().iter().map(|(_, c)| c[i]))
            .map(|v| format!("{v:.10e}"))
            .collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

fn table_response(headers: &HeaderMap, body: DerivativesResponse) -> Response {
    if wants_csv(headers) {
        ([(header::CONTENT_TYPE, "text/csv")], table_csv(&body.table)).into_response()
    } else {
        Json(body).into_response()
    }
}

async fn derivatives(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    headers: HeaderMap,
    Body(req): Body<DerivativesRequest>,
) -> Result<Response, Problem> {
    id_checked(&id)?;
    let m = st.model(&id)?;
    let ex = st
        .analysis(move |ctl| {
            extract(
                &m.model,
                &req.reduced_velocities,
                req.heave_amplitude,
                req.pitch_amplitude,
                ctl,
            )
            .map_err(|e| Problem::from_aero(e, ""))
        })
        .await?;
    Ok(table_response(
        &headers,
        DerivativesResponse {
            table: ex.table,
            fit_r2: Some(ex.fit_r2),
            warnings: ex.warnings,
        },
    ))
}

async fn run_flutter(
    st: &Arc<AppState>,
    headers: &HeaderMap,
    m: Arc<StoredModel>,
    req: FlutterRequest,
) -> Result<Response, Problem> {
    let s = req
        .structure
        .modal("structure")
        .map_err(|e| Problem::from_aero(e, ""))?;
    let opts = SearchOptions {
        range: req.wind_speed_range,
        tolerance: req.tolerance.unwrap_or(SearchOptions::default().tolerance),
        ..SearchOptions::default()
    };
    crate::dynamics::search::check_options(&opts).map_err(|e| Problem::from_aero(e, ""))?;
    let method = req.method;
    st.maybe_async(
        headers,
        "flutter",
        StatusCode::OK,
        move |st, job| async move {
            st.heavy(job, true, move |par, ctl| {
                flutter_work(&m, &s, &opts, method, ctl, par)
            })
            .await
        },
    )
    .await
}

fn flutter_work(
    m: &StoredModel,
    s: &crate::dynamics::structure::Modal,
    opts: &SearchOptions,
    method: Method,
    ctl: Control<'_>,
    par: Par,
) -> Result<FlutterResponse, Problem> {
    let t = Instant::now();
    {
        let result = match method {
            Method::TimeDomain => time_domain_search(&m.model, s, opts, ctl, par),
            Method::FrequencyDomain => {
                let [lo, hi] = m.model.pitch.domain.reduced_velocity;
                let n = 60;
                let grid: Vec<f64> = (0..=n)
                    .map(|i| lo + (hi - lo) * i as f64 / n as f64)
                    .collect();
                extract(&m.model, &grid, None, None, ctl)
                    .and_then(|ex| frequency_domain(&ex.table, &m.model.section, s, opts.range))
            }
        }
        .map_err(|e| Problem::from_aero(e, ""))?;
        Ok(FlutterResponse {
            result,
            method,
            seconds: t.elapsed().as_secs_f64(),
        })
    }
}

async fn model_flutter(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    headers: HeaderMap,
    Body(req): Body<FlutterRequest>,
) -> Result<Response, Problem> {
    id_checked(&id)?;
    if req.model.is_some() || req.derivatives.is_some() || req.section.is_some() {
        return Err(Problem::invalid(
            "/model",
            "not allowed here: the model is the one in the path",
        ));
    }
    let m = st.model(&id)?;
    run_flutter(&st, &headers, m, req).await
}

async fn flutter(
    State(st): State<Arc<AppState>>,
    headers: HeaderMap,
    Body(mut req): Body<FlutterRequest>,
) -> Result<Response, Problem> {
    match (req.model.clone(), req.derivatives.take()) {
        (Some(id), None) => {
            id_checked(&id).map_err(|_| Problem::invalid("/model", "is not a valid model id"))?;
            let m = st.model(&id)?;
            run_flutter(&st, &headers, m, req).await
        }
        (None, Some(table)) => {
            let section = req
                .section
                .clone()
                .ok_or_else(|| Problem::invalid("/section", "required with derivatives"))?;
            let s = req
                .structure
                .modal("structure")
                .map_err(|e| Problem::from_aero(e, ""))?;
            let t = Instant::now();
            let result = st
                .analysis(move |_| {
                    frequency_domain(&table, &section, &s, req.wind_speed_range)
                        .map_err(|e| Problem::from_aero(e, ""))
                })
                .await?;
            Ok(Json(FlutterResponse {
                result,
                method: Method::FrequencyDomain,
                seconds: t.elapsed().as_secs_f64(),
            })
            .into_response())
        }
        (Some(_), Some(_)) => Err(Problem::invalid(
            "/derivatives",
            "give either model or derivatives, not both",
        )),
        (None, None) => Err(Problem::invalid(
            "/model",
            "give a model id or a derivative table",
        )),
    }
}

async fn compare_series(
    State(st): State<Arc<AppState>>,
    Body(req): Body<CompareRequest>,
) -> Result<Json<crate::aero::metrics::Metrics>, Problem> {
    let opts = CompareOptions {
        phase_time_scale: req.phase_time_scale,
        band: None,
    };
    // No checkpoints inside; the cost is bounded by the body limit and the DTW cap.
    let m = st
        .analysis(move |_| {
            compare(&req.reference, &req.candidate, req.dt, &opts)
                .map_err(|e| Problem::from_aero(e, ""))
        })
        .await?;
    Ok(Json(m))
}

async fn flat_plate_records(
    Body(spec): Body<FlatPlateRecords>,
) -> Result<Json<serde_json::Value>, Problem> {
    let records = spec.generate().map_err(|e| Problem::from_aero(e, ""))?;
    Ok(Json(serde_json::json!({
        "section": { "width": spec.width, "air_density": spec.air_density, "description": "flat plate (Theodorsen), generated" },
        "records": records,
    })))
}

async fn flat_plate_table(
    headers: HeaderMap,
    Body(req): Body<FlatPlateDerivativesRequest>,
) -> Result<Response, Problem> {
    let table = DerivativeTable::flat_plate(&req.reduced_velocities)
        .map_err(|e| Problem::from_aero(e, ""))?;
    Ok(table_response(
        &headers,
        DerivativesResponse {
            table,
            fit_r2: None,
            warnings: Vec::new(),
        },
    ))
}

async fn list_jobs(State(st): State<Arc<AppState>>) -> Json<serde_json::Value> {
    Json(serde_json::json!({ "jobs": st.jobs.list() }))
}

async fn get_job(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
) -> Result<Json<jobs::JobView>, Problem> {
    st.jobs
        .get(&id)
        .map(|j| Json(j.view()))
        .ok_or_else(|| Problem::not_found("job", &id))
}

async fn cancel_job(
    State(st): State<Arc<AppState>>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Json<jobs::JobView>, Problem> {
    st.authorize(&headers)?;
    let job = st
        .jobs
        .get(&id)
        .ok_or_else(|| Problem::not_found("job", &id))?;
    job.cancel.store(true, Ordering::Relaxed);
    Ok(Json(job.view()))
}

/// Counts every request under its matched route template and writes one access-log
/// line. The line holds method, path, status and duration only: never headers (the bearer
/// token), the query or the body (record data belongs to the design office that sent it).
async fn track(
    State(st): State<Arc<AppState>>,
    req: Request,
    next: axum::middleware::Next,
) -> Response {
    let route = req
        .extensions()
        .get::<axum::extract::MatchedPath>()
        .map_or("unmatched", |m| m.as_str())
        .to_string();
    let method = req.method().clone();
    let path = req.uri().path().to_string();
    let start = Instant::now();
    let resp = next.run(req).await;
    let seconds = start.elapsed().as_secs_f64();
    let status = resp.status().as_u16();
    st.metrics.record(&route, status, seconds);
    tracing::info!(%method, %path, %route, status, ms = seconds * 1e3, "request");
    resp
}

async fn render_metrics(State(st): State<Arc<AppState>>) -> Response {
    let (queued, running) = st.jobs.counts();
    let queued = queued.max(st.waiting.load(Ordering::SeqCst));
    let models = st.models.read().expect("lock").len();
    (
        [(header::CONTENT_TYPE, "text/plain; version=0.0.4")],
        st.metrics.render(queued, running, models),
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::{LoadReport, StoreError};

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
    async fn a_timed_out_analysis_is_cancelled_and_frees_its_worker() {
        let config = Config {
            token: None,
            body_limit: 1 << 10,
            workers: 1,
            queue: 1,
            job_threads: 1,
            analysis_timeout: Duration::from_millis(20),
            client_timeout: Duration::from_secs(1),
            cors_origins: Vec::new(),
        };
        let st = AppState::new(Arc::new(NoStore), config);
        // Timed out while queued: the queue count falls back.
        let held = st.heavy.clone().acquire_owned().await.unwrap();
        let out = st.heavy(None, true, |_, _| Ok(())).await;
        assert_eq!(out.unwrap_err().status, 504);
        assert_eq!(st.waiting.load(Ordering::SeqCst), 0);
        drop(held);
        // Timed out while running: the work is cancelled and gives its worker back.
        let stopped = Arc::new(AtomicBool::new(false));
        let seen = stopped.clone();
        let out = st
            .heavy(None, true, move |_, ctl| {
                // Work that only ends through its cancellation checkpoint.
                while ctl.checkpoint().is_ok() {
                    std::thread::sleep(Duration::from_millis(1));
                }
                seen.store(true, Ordering::SeqCst);
                Ok(())
            })
            .await;
        assert_eq!(out.unwrap_err().status, 504);
        let permit = tokio::time::timeout(Duration::from_secs(5), st.heavy.acquire()).await;
        assert!(permit.is_ok(), "the worker was not released");
        assert!(stopped.load(Ordering::SeqCst));
        assert_eq!(st.waiting.load(Ordering::SeqCst), 0);
    }
}
