//! Flutter: on the model in the path, or (`POST /flutter`) on a stored model or a
//! derivative table.

use crate::aero::derivatives::extract;
use crate::control::Control;
use crate::dynamics::frequency::frequency_domain;
use crate::dynamics::search::{SearchOptions, check_options, time_domain_search};
use crate::dynamics::structure::{Modal, Structure};
use crate::http::dto::{
    FlutterRequest, FlutterResponse, Method, ModelFlutterRequest, TableFlutterRequest,
    parse_model_flutter,
};
use crate::http::error::{BodyProblems, HeavyProblems, ModelProblems, Problem};
use crate::http::extract::{Body, ModelId};
use crate::http::jobs::{JobView, Kind};
use crate::http::state::AppState;
use crate::http::work::TimeLimit;
use crate::store::{StoredModel, valid_id};
use axum::Json;
use axum::extract::State;
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use faer::Par;
use serde_json::Value;
use std::sync::Arc;
use std::time::Instant;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(model_flutter))
        .routes(routes!(flutter))
}

/// Critical flutter wind speed of the model on a 2-DOF structure.
#[utoipa::path(post, path = "/models/{id}/flutter", operation_id = "model_flutter", tag = "flutter",
    params(
        ModelId,
        ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job (202 + Location: /jobs/{id})"),
    ),
    request_body = ModelFlutterRequest,
    responses(
        (status = 200, description = "Result", body = FlutterResponse),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        HeavyProblems,
    ))]
async fn model_flutter(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    headers: HeaderMap,
    Body(body): Body<Value>,
) -> Result<Response, Problem> {
    let req = parse_model_flutter(body)?;
    let m = st.models.get(&id)?;
    run_flutter(&st, &headers, m, req).await
}

/// Flutter on a stored model (`model`) or on a derivative table (`section` +
/// `derivatives`, frequency domain).
#[utoipa::path(post, path = "/flutter", operation_id = "flutter", tag = "flutter",
    params(("Prefer" = Option<String>, Header, description = "`respond-async` runs a model's search as a job (202 + Location: /jobs/{id})")),
    request_body = FlutterRequest,
    responses(
        (status = 200, description = "Result", body = FlutterResponse),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        HeavyProblems,
    ))]
async fn flutter(
    State(st): State<Arc<AppState>>,
    headers: HeaderMap,
    Body(body): Body<Value>,
) -> Result<Response, Problem> {
    match FlutterRequest::parse(body)? {
        FlutterRequest::Model(req) => {
            let (id, req) = req.split();
            if !valid_id(&id) {
                return Err(Problem::invalid("/model", "is not a valid model id"));
            }
            let m = st.models.get(&id)?;
            run_flutter(&st, &headers, m, req).await
        }
        FlutterRequest::Table(req) => table_flutter(&st, *req).await,
    }
}

fn modal(s: crate::http::dto::StructureDto) -> Result<Modal, Problem> {
    Ok(Structure::from(s).modal("structure")?)
}

async fn table_flutter(st: &Arc<AppState>, req: TableFlutterRequest) -> Result<Response, Problem> {
    let s = modal(req.structure)?;
    let (table, section) = (req.derivatives.into(), req.section.into());
    let range = req.wind_speed_range;
    let t = Instant::now();
    let result = st
        .analysis(move |_| Ok(frequency_domain(&table, &section, &s, range)?))
        .await?;
    let seconds = t.elapsed().as_secs_f64();
    Ok(Json(FlutterResponse::new(
        result,
        Method::FrequencyDomain,
        seconds,
    ))
    .into_response())
}

async fn run_flutter(
    st: &Arc<AppState>,
    headers: &HeaderMap,
    m: Arc<StoredModel>,
    req: ModelFlutterRequest,
) -> Result<Response, Problem> {
    let s = modal(req.structure)?;
    let opts = SearchOptions {
        range: req.wind_speed_range,
        tolerance: req.tolerance.unwrap_or(SearchOptions::default().tolerance),
        ..SearchOptions::default()
    };
    check_options(&opts)?;
    let method = req.method;
    st.maybe_async(
        headers,
        Kind::Flutter,
        StatusCode::OK,
        move |st, job| async move {
            st.heavy(job, TimeLimit::Analysis, move |par, ctl| {
                flutter_work(&m, &s, &opts, method, ctl, par)
            })
            .await
        },
    )
    .await
}

fn flutter_work(
    m: &StoredModel,
    s: &Modal,
    opts: &SearchOptions,
    method: Method,
    ctl: Control<'_>,
    par: Par,
) -> Result<FlutterResponse, Problem> {
    let t = Instant::now();
    let result = match method {
        Method::TimeDomain => time_domain_search(&m.model, s, opts, ctl, par)?,
        Method::FrequencyDomain => {
            let [lo, hi] = m.model.pitch.domain.reduced_velocity;
            let n = 60;
            let grid: Vec<f64> = (0..=n)
                .map(|i| lo + (hi - lo) * i as f64 / n as f64)
                .collect();
            let ex = extract(&m.model, &grid, None, None, ctl)?;
            frequency_domain(&ex.table, &m.model.section, s, opts.range)?
        }
    };
    Ok(FlutterResponse::new(
        result,
        method,
        t.elapsed().as_secs_f64(),
    ))
}
