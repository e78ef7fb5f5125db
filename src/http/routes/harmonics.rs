//! `POST /models/{id}/harmonics`: a record's harmonic content against the model's and
//! Scanlan's linear model's.

use super::analysis::svg_response;
use crate::aero::AeroError;
use crate::aero::harmonics::{ForcedMotion, compare_motion, compare_record};
use crate::aero::records::{Motion, RecordInput};
use crate::http::dto::{ForcedMotionDto, HarmonicsRequest, HarmonicsResponse};
use crate::http::error::{BodyProblems, ModelProblems, Problem, StorageProblems, TimeoutProblems};
use crate::http::extract::{Body, ModelId, ModelVersion, wants_svg};
use crate::http::figures;
use crate::http::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// What to analyse.
enum Input {
    Record(Box<RecordInput>),
    Motion(ForcedMotion),
}

/// The forced motion with its defaults (the model's training wind speed, 64 points per
/// cycle, 2 cycles).
fn forced_motion(
    m: ForcedMotionDto,
    model: &crate::store::StoredModel,
) -> Result<ForcedMotion, Problem> {
    let motion = match m.motion.as_str() {
        "heave" => Motion::Heave,
        "pitch" => Motion::Pitch,
        _ => return Err(Problem::invalid("/motion/motion", "must be heave or pitch")),
    };
    Ok(ForcedMotion {
        motion,
        amplitude: m.amplitude,
        reduced_velocity: m.reduced_velocity,
        wind_speed: m.wind_speed.unwrap_or(model.model.heave.mean_wind_speed),
        points_per_cycle: m.points_per_cycle.unwrap_or(64),
        cycles: m.cycles.unwrap_or(2),
    })
}

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new().routes(routes!(harmonics))
}

/// Harmonics 1..n of a forced record's C_L and C_M, of the model's prediction for it and
/// of Scanlan's linear model (the model's derivatives at the record's v_r and amplitude),
/// with the seven comparison metrics of both against the record.
#[utoipa::path(post, path = "/models/{id}/harmonics", operation_id = "model_harmonics", tag = "analysis",
    params(ModelId, ModelVersion),
    request_body = HarmonicsRequest,
    responses(
        (status = 200, description = "Comparison (JSON; with Accept: image/svg+xml the three force histories and harmonic amplitudes)", content(
            (HarmonicsResponse = "application/json"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        TimeoutProblems,
    ))]
async fn harmonics(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    headers: HeaderMap,
    Body(req): Body<HarmonicsRequest>,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
    let title = format!("{} v{}: harmonics", m.id, m.version);
    let n = req.harmonics.unwrap_or(5);
    let input = match (req.record, req.motion) {
        (Some(r), None) => Input::Record(Box::new(RecordInput::from(r))),
        (None, Some(f)) => Input::Motion(forced_motion(f, &m)?),
        _ => {
            return Err(Problem::invalid(
                "/record",
                "give a record or a forced motion, exactly one",
            ));
        }
    };
    let answer = st
        .analysis(move |_| match input {
            Input::Record(input) => {
                // The record is validated as a train body's record 0 would be; its
                // paths are this body's.
                let rec = input.validate(0, &m.model.section).map_err(|e| match e {
                    AeroError::Invalid { path, reason } => {
                        AeroError::invalid(path.replacen("records/0", "record", 1), reason)
                    }
                    e => e,
                })?;
                let c = compare_record(&m.model, &rec, n)?;
                Ok(HarmonicsResponse::new(
                    c,
                    Some(rec.cl),
                    Some(rec.cm),
                    rec.dt,
                ))
            }
            Input::Motion(f) => {
                let c = compare_motion(&m.model, &f, n)?;
                let dt = 1.0 / (c.frequency * f.points_per_cycle as f64);
                Ok(HarmonicsResponse::new(c, None, None, dt))
            }
        })
        .await?;
    if wants_svg(&headers) {
        return svg_response(&figures::harmonics(&answer, title));
    }
    Ok(Json(answer).into_response())
}
