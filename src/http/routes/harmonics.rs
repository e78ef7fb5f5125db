//! `POST /models/{id}/harmonics`: a record's harmonic content against the model's and
//! Scanlan's linear model's.

use super::analysis::svg_response;
use crate::aero::AeroError;
use crate::aero::harmonics::compare_record;
use crate::aero::records::RecordInput;
use crate::http::dto::{HarmonicsRequest, HarmonicsResponse};
use crate::http::error::{BodyProblems, ModelProblems, Problem, TimeoutProblems};
use crate::http::extract::{Body, ModelId, wants_svg};
use crate::http::figures;
use crate::http::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new().routes(routes!(harmonics))
}

/// Harmonics 1..n of a forced record's C_L and C_M, of the model's prediction for it and
/// of Scanlan's linear model (the model's derivatives at the record's v_r and amplitude),
/// with the seven comparison metrics of both against the record.
#[utoipa::path(post, path = "/models/{id}/harmonics", operation_id = "model_harmonics", tag = "analysis",
    params(ModelId),
    request_body = HarmonicsRequest,
    responses(
        (status = 200, description = "Comparison (JSON; with Accept: image/svg+xml the three force histories and harmonic amplitudes)", content(
            (HarmonicsResponse = "application/json"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        TimeoutProblems,
    ))]
async fn harmonics(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    headers: HeaderMap,
    Body(req): Body<HarmonicsRequest>,
) -> Result<Response, Problem> {
    let m = st.models.get(&id)?;
    let title = format!("{} v{}: harmonics", m.id, m.version);
    let n = req.harmonics.unwrap_or(5);
    let input = RecordInput::from(req.record);
    let answer = st
        .analysis(move |_| {
            // The record is validated as a train body's record 0 would be; its paths
            // are this body's.
            let rec = input.validate(0, &m.model.section).map_err(|e| match e {
                AeroError::Invalid { path, reason } => {
                    AeroError::invalid(path.replacen("records/0", "record", 1), reason)
                }
                e => e,
            })?;
            let c = compare_record(&m.model, &rec, n)?;
            Ok(HarmonicsResponse::new(c, rec.cl, rec.cm, rec.dt))
        })
        .await?;
    if wants_svg(&headers) {
        return svg_response(&figures::harmonics(&answer, title));
    }
    Ok(Json(answer).into_response())
}
