//! Analyses on a stored model: forces for motion histories and flutter derivatives; and
//! the comparison metrics of two histories.

use crate::aero::derivatives::{Bands, DerivativeTable, extract};
use crate::aero::metrics::{CompareOptions, compare};
use crate::aero::model::PredictionInput;
use crate::http::csv;
use crate::http::dto::Reference;
use crate::http::dto::{
    CompareRequest, DerivativesRequest, DerivativesResponse, FitR2, MetricsDto, PredictionDto,
    PredictionRequest,
};
use crate::http::error::{BodyProblems, ModelProblems, Problem, TimeoutProblems};
use crate::http::extract::{Body, ModelId, wants_csv, wants_svg};
use crate::http::figures;
use crate::http::state::AppState;
use crate::plot;
use axum::Json;
use axum::extract::State;
use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use faer::Par;
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(predict))
        .routes(routes!(derivatives))
        .routes(routes!(compare_series))
}

/// Predictions above this many samples leave the async threads.
const INLINE_SAMPLES: usize = 20_000;

/// Forces for motion histories.
#[utoipa::path(post, path = "/models/{id}/predict", operation_id = "predict", tag = "analysis",
    params(ModelId),
    request_body = PredictionRequest,
    responses(
        (status = 200, description = "Forces (JSON; with Accept: image/svg+xml a plot of the motions and the predicted C_L and C_M with their components against time)", content(
            (PredictionDto = "application/json"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        TimeoutProblems,
    ))]
async fn predict(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    headers: HeaderMap,
    Body(req): Body<PredictionRequest>,
) -> Result<Response, Problem> {
    let m = st.models.get(&id)?;
    let title = format!("{} v{}: forces", m.id, m.version);
    let req = PredictionInput::from(req);
    let n = req
        .heave
        .as_ref()
        .or(req.pitch.as_ref())
        .map_or(0, Vec::len);
    let run = move || {
        let p = m.model.predict(&req, Par::Seq)?;
        Ok((PredictionDto::from(p), req))
    };
    // The prediction itself has no checkpoints; its cost is bounded by the body limit.
    let (p, req) = if n <= INLINE_SAMPLES {
        run()?
    } else {
        st.analysis(move |_| run()).await?
    };
    if wants_svg(&headers) {
        let motion = [
            ("h (m)", req.heave.as_deref()),
            ("alpha (rad)", req.pitch.as_deref()),
        ];
        return svg_response(&figures::prediction(motion, req.dt, &p, title));
    }
    Ok(Json(p).into_response())
}

/// A derivative table and what comes with it, to answer in the format asked for.
pub(super) struct TableAnswer {
    /// The table.
    pub table: DerivativeTable,
    /// Its bands, if the model has them.
    pub bands: Option<Bands>,
    /// A reference table on the same reduced velocities, when asked for.
    pub reference: Option<DerivativeTable>,
    /// Fit quality (extracted tables).
    pub fit_r2: Option<FitR2>,
    /// Warnings.
    pub warnings: Vec<String>,
    /// The plot's title (what the table is of).
    pub title: String,
}

/// A derivative table as JSON, CSV on `Accept: text/csv`, or an SVG plot on
/// `Accept: image/svg+xml`.
pub(super) fn table_response(headers: &HeaderMap, a: TableAnswer) -> Result<Response, Problem> {
    Ok(if wants_svg(headers) {
        let fig = figures::derivatives(&a.table, a.bands.as_ref(), a.reference.as_ref(), a.title);
        svg_response(&fig)?
    } else if wants_csv(headers) {
        let body = csv::table(&a.table, a.bands.as_ref());
        ([(header::CONTENT_TYPE, "text/csv")], body).into_response()
    } else {
        Json(DerivativesResponse {
            table: a.table.into(),
            fit_r2: a.fit_r2,
            bands: a.bands.as_ref().map(Into::into),
            reference: a.reference.map(Into::into),
            warnings: a.warnings,
        })
        .into_response()
    })
}

/// A figure as an `image/svg+xml` answer.
pub(super) fn svg_response(fig: &plot::Figure) -> Result<Response, Problem> {
    let svg = plot::render(fig)?;
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
}

/// Scanlan's flutter derivatives H1*..A4* extracted from the model.
#[utoipa::path(post, path = "/models/{id}/derivatives", operation_id = "model_derivatives", tag = "analysis",
    params(ModelId),
    request_body = DerivativesRequest,
    responses(
        (status = 200, description = "Derivative table (JSON; CSV with Accept: text/csv; an SVG plot of the eight derivatives with their bands with Accept: image/svg+xml)", content(
            (DerivativesResponse = "application/json"),
            (String = "text/csv"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        TimeoutProblems,
    ))]
async fn derivatives(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    headers: HeaderMap,
    Body(req): Body<DerivativesRequest>,
) -> Result<Response, Problem> {
    let m = st.models.get(&id)?;
    let title = format!("{} v{}: flutter derivatives", m.id, m.version);
    let reference = req.reference;
    let ex = st
        .analysis(move |ctl| {
            Ok(extract(
                &m.model,
                &req.reduced_velocities,
                req.heave_amplitude,
                req.pitch_amplitude,
                ctl,
            )?)
        })
        .await?;
    let reference = match reference {
        Some(Reference::FlatPlate) => {
            Some(DerivativeTable::flat_plate(&ex.table.reduced_velocity)?)
        }
        None => None,
    };
    table_response(
        &headers,
        TableAnswer {
            table: ex.table,
            bands: ex.bands,
            reference,
            fit_r2: Some(ex.fit_r2.into()),
            warnings: ex.warnings,
            title,
        },
    )
}

/// Kavrakov-Kareem-Morgenthal comparison metrics of two time histories.
#[utoipa::path(post, path = "/compare", operation_id = "compare", tag = "analysis",
    request_body = CompareRequest,
    responses(
        (status = 200, description = "Metrics (JSON; with Accept: image/svg+xml an SVG plot of both histories with the metric values)", content(
            (MetricsDto = "application/json"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        TimeoutProblems,
    ))]
async fn compare_series(
    State(st): State<Arc<AppState>>,
    headers: HeaderMap,
    Body(req): Body<CompareRequest>,
) -> Result<Response, Problem> {
    let opts = CompareOptions {
        phase_time_scale: req.phase_time_scale,
        band: None,
    };
    // No checkpoints inside; the cost is bounded by the body limit and the DTW cap.
    let (m, req) = st
        .analysis(move |_| {
            let m = compare(&req.reference, &req.candidate, req.dt, &opts)?;
            Ok((MetricsDto::from(m), req))
        })
        .await?;
    if wants_svg(&headers) {
        return svg_response(&figures::compare(
            &req.reference,
            &req.candidate,
            req.dt,
            &m,
        ));
    }
    Ok(Json(m).into_response())
}
