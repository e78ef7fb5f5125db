//! Analyses on a stored model: forces for motion histories and flutter derivatives; and
//! the comparison metrics of two histories.

use crate::aero::AeroError;
use crate::aero::derivatives::{Bands, DerivativeTable, Extraction, extract};
use crate::aero::metrics::{CompareOptions, compare};
use crate::aero::model::PredictionInput;
use crate::http::csv;
use crate::http::dto::Reference;
use crate::http::dto::{
    CompareRequest, DerivativesRequest, DerivativesResponse, FitR2, MetricsDto, PredictionDto,
    PredictionRequest,
};
use crate::http::error::{BodyProblems, ModelProblems, Problem, StorageProblems, TimeoutProblems};
use crate::http::extract::{Body, ModelId, ModelVersion, wants_csv, wants_svg};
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
    params(ModelId, ModelVersion),
    request_body = PredictionRequest,
    responses(
        (status = 200, description = "Forces (JSON; with Accept: image/svg+xml a plot of the motions and the predicted C_L and C_M with their components against time)", content(
            (PredictionDto = "application/json"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        TimeoutProblems,
    ))]
async fn predict(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    headers: HeaderMap,
    Body(req): Body<PredictionRequest>,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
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
    /// Tables at several amplitudes (the first is `table`), when asked for.
    pub by_amplitude: Vec<Extraction>,
}

/// A derivative table as JSON, CSV on `Accept: text/csv`, or an SVG plot on
/// `Accept: image/svg+xml`.
pub(super) fn table_response(headers: &HeaderMap, a: TableAnswer) -> Result<Response, Problem> {
    Ok(if wants_svg(headers) {
        let fig = if a.by_amplitude.is_empty() {
            figures::derivatives(&a.table, a.bands.as_ref(), a.reference.as_ref(), a.title)
        } else {
            figures::amplitude_derivatives(&a.by_amplitude, a.reference.as_ref(), a.title)
        };
        svg_response(&fig)?
    } else if wants_csv(headers) {
        let body = if a.by_amplitude.is_empty() {
            csv::table(&a.table, a.bands.as_ref())
        } else {
            csv::amplitude_tables(&a.by_amplitude)
        };
        ([(header::CONTENT_TYPE, "text/csv")], body).into_response()
    } else {
        Json(DerivativesResponse {
            table: a.table.into(),
            fit_r2: a.fit_r2,
            bands: a.bands.as_ref().map(Into::into),
            reference: a.reference.map(Into::into),
            by_amplitude: (!a.by_amplitude.is_empty())
                .then(|| a.by_amplitude.into_iter().map(Into::into).collect()),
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
    params(ModelId, ModelVersion),
    request_body = DerivativesRequest,
    responses(
        (status = 200, description = "Derivative table (JSON; CSV with Accept: text/csv; an SVG plot of the eight derivatives with their bands with Accept: image/svg+xml)", content(
            (DerivativesResponse = "application/json"),
            (String = "text/csv"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        TimeoutProblems,
    ))]
async fn derivatives(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    headers: HeaderMap,
    Body(req): Body<DerivativesRequest>,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
    let title = format!("{} v{}: flutter derivatives", m.id, m.version);
    let reference = req.reference;
    let (pairs, listed) = amplitude_pairs(&req)?;
    let mut all = st
        .analysis(move |ctl| {
            let v = &req.reduced_velocities;
            pairs
                .iter()
                .enumerate()
                .map(|(i, (h, a))| {
                    extract(&m.model, v, *h, *a, ctl).map_err(|e| match &e {
                        AeroError::Invalid { path, reason } if listed => {
                            let field = path.trim_end_matches("_amplitude");
                            AeroError::invalid(format!("amplitudes/{i}/{field}"), reason.clone())
                        }
                        _ => e,
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(Problem::from)
        })
        .await?;
    let by_amplitude = if listed { all.clone() } else { Vec::new() };
    let ex = all.swap_remove(0);
    let reference = match reference {
        Some(Reference::FlatPlate) => {
            Some(DerivativeTable::flat_plate(&ex.table.reduced_velocity)?)
        }
        None => None,
    };
    let mut warnings = ex.warnings.clone();
    for e in &by_amplitude {
        for w in &e.warnings {
            if !warnings.contains(w) {
                warnings.push(w.clone());
            }
        }
    }
    table_response(
        &headers,
        TableAnswer {
            table: ex.table,
            bands: ex.bands,
            reference,
            fit_r2: Some(ex.fit_r2.into()),
            warnings,
            title,
            by_amplitude,
        },
    )
}

/// Amplitude pairs per request at most.
const MAX_AMPLITUDES: usize = 20;

/// The amplitude pairs to extract at: the list (`amplitudes`) or the one pair; and
/// whether a list was given.
#[allow(clippy::type_complexity)]
fn amplitude_pairs(
    req: &DerivativesRequest,
) -> Result<(Vec<(Option<f64>, Option<f64>)>, bool), Problem> {
    match &req.amplitudes {
        None => Ok((vec![(req.heave_amplitude, req.pitch_amplitude)], false)),
        Some(_) if req.heave_amplitude.is_some() || req.pitch_amplitude.is_some() => {
            Err(Problem::invalid(
                "/amplitudes",
                "give amplitudes, or heave_amplitude and pitch_amplitude, not both",
            ))
        }
        Some(list) if list.is_empty() || list.len() > MAX_AMPLITUDES => Err(Problem::invalid(
            "/amplitudes",
            format!("give 1 to {MAX_AMPLITUDES} amplitude pairs"),
        )),
        Some(list) => Ok((list.iter().map(|a| (a.heave, a.pitch)).collect(), true)),
    }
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
