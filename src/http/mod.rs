//! The HTTP edge: axum routes over the domain. Only this module knows JSON, status codes
//! and axum; [`error::Problem`] is the one place where failures become responses.

pub mod csv;
pub mod dto;
pub mod error;
pub mod jobs;
pub mod metrics;

use crate::aero::derivatives::{DerivativeTable, extract};
use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::metrics::{CompareOptions, compare};
use crate::aero::model::{PredictionInput, train};
use crate::aero::theodorsen::flat_plate_derivatives;
use crate::control::Control;
use crate::dynamics::frequency::frequency_domain;
use crate::dynamics::search::{SearchOptions, time_domain_search};
use crate::store::{ModelStore, Skipped, StoredModel, valid_id};
use axum::extract::rejection::JsonRejection;
use axum::extract::{FromRequest, Path, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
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
use std::time::Instant;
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
}

/// Shared state of the server.
pub struct AppState {
    models: RwLock<HashMap<String, Arc<StoredModel>>>,
    store: Arc<dyn ModelStore>,
    config: Config,
    ready: AtomicBool,
    skipped: RwLock<Vec<Skipped>>,
    heavy: Semaphore,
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
            heavy: Semaphore::new(config.workers.max(1)),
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

    /// Runs heavy blocking work under the worker semaphore with a bounded queue; with a
    /// job, its cancellation flag and progress are wired into the work's [`Control`].
    async fn heavy<T: Send + 'static>(
        &self,
        job: Option<Arc<Job>>,
        work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
    ) -> Result<T, Problem> {
        let permit = match self.heavy.try_acquire() {
            Ok(p) => p,
            Err(_) => {
                if self.waiting.fetch_add(1, Ordering::SeqCst) >= self.config.queue {
                    self.waiting.fetch_sub(1, Ordering::SeqCst);
                    return Err(Problem::busy(
                        "all workers are busy and the queue is full",
                        5,
                    ));
                }
                let p = self.heavy.acquire().await;
                self.waiting.fetch_sub(1, Ordering::SeqCst);
                p.map_err(|_| Problem::internal("worker pool closed"))?
            }
        };
        let par = Par::rayon(self.config.job_threads.max(1));
        let out = tokio::task::spawn_blocking(move || match job {
            Some(job) => {
                job.start();
                let progress = |f: f64| job.set_progress(f);
                work(
                    par,
                    Control::none()
                        .with_cancel(&job.cancel)
                        .with_progress(&progress),
                )
            }
            None => work(par, Control::none()),
        })
        .await;
        drop(permit);
        out.map_err(|e| Problem::internal(format!("worker failed: {e}")))?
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
        _ if status == StatusCode::PAYLOAD_TOO_LARGE => Problem::new(
            status,
            "too-large",
            "request body exceeds the configured limit",
        ),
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
    Router::new()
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
        .layer(axum::middleware::from_fn_with_state(state.clone(), track))
        .layer(axum::extract::DefaultBodyLimit::max(limit))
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
            .map_err(|_| {
                Problem::new(
                    StatusCode::PAYLOAD_TOO_LARGE,
                    "too-large",
                    "request body exceeds the configured limit",
                )
            })?;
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
        .heavy(job, move |par, ctl| {
            train(&req.section, &req.records, &opts, ctl, par)
                .map_err(|e| Problem::from_aero(e, ""))
        })
        .await?;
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
    let p = if n <= INLINE_SAMPLES {
        run()?
    } else {
        tokio::task::spawn_blocking(run)
            .await
            .map_err(|e| Problem::internal(e.to_string()))??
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
    let ex = extract(
        &m.model,
        &req.reduced_velocities,
        req.heave_amplitude,
        req.pitch_amplitude,
    )
    .map_err(|e| Problem::from_aero(e, ""))?;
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
            st.heavy(job, move |par, ctl| {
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
                extract(&m.model, &grid, None, None)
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
    Body(req): Body<FlutterRequest>,
) -> Result<Response, Problem> {
    match (&req.model, &req.derivatives) {
        (Some(id), None) => {
            id_checked(id).map_err(|_| Problem::invalid("/model", "is not a valid model id"))?;
            let m = st.model(id)?;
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
            let result = frequency_domain(table, &section, &s, req.wind_speed_range)
                .map_err(|e| Problem::from_aero(e, ""))?;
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
    Body(req): Body<CompareRequest>,
) -> Result<Json<crate::aero::metrics::Metrics>, Problem> {
    let opts = CompareOptions {
        phase_time_scale: req.phase_time_scale,
        band: None,
    };
    let m =
        tokio::task::spawn_blocking(move || compare(&req.reference, &req.candidate, req.dt, &opts))
            .await
            .map_err(|e| Problem::internal(e.to_string()))?
            .map_err(|e| Problem::from_aero(e, ""))?;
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
    if req.reduced_velocities.is_empty() {
        return Err(Problem::invalid("/reduced_velocities", "must not be empty"));
    }
    let mut table = DerivativeTable::default();
    for (i, &v) in req.reduced_velocities.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(Problem::invalid(
                format!("/reduced_velocities/{i}"),
                "must be a finite number > 0",
            ));
        }
        table.push(v, &flat_plate_derivatives(v));
    }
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

/// Counts every request under its matched route template.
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
    let start = Instant::now();
    let resp = next.run(req).await;
    st.metrics.record(
        &route,
        resp.status().as_u16(),
        start.elapsed().as_secs_f64(),
    );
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
