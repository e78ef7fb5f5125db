//! Response histories and limit cycles of a model on a 2-DOF structure.

use super::analysis::svg_response;
use crate::control::Control;
use crate::dynamics::cycle_bands::{flutter_by_amplitude_or_warning, response_bands};
use crate::dynamics::describing::{amplitude_at, amplitude_interval};
use crate::dynamics::diagram::{check_diagram, limit_cycles};
use crate::dynamics::response::{ResponseOptions, respond};
use crate::dynamics::structure::Structure;
use crate::http::dto::{
    CycleRowDto, LimitCyclesRequest, LimitCyclesResponse, ResponseDto, ResponseRequest,
};
use crate::http::error::{BodyProblems, HeavyProblems, ModelProblems, Problem, StorageProblems};
use crate::http::extract::{Body, ModelId, ModelVersion, Submission, wants_svg};
use crate::http::figures;
use crate::http::jobs::{JobView, Kind};
use crate::http::state::AppState;
use crate::http::work::Outcome;
use crate::plot::Figure;
use axum::Json;
use axum::extract::State;
use axum::response::{IntoResponse, Response};
use faer::Par;
use serde::Serialize;
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(response))
        .routes(routes!(cycles))
}

/// Default simulated time per speed of a bifurcation diagram (s).
const DEFAULT_DURATION: f64 = 2000.0;
/// Speeds per diagram at most.
const MAX_SPEEDS: usize = 50;
/// Integration steps of a whole diagram at most (50 speeds of 2,000 s at T_a / 100 of
/// the reference deck are 2.8 million; about a minute of an unoptimised build).
const MAX_DIAGRAM_STEPS: f64 = 4e6;

/// Runs heavy work on a worker, or as a job; the synchronous answer as JSON, or as its
/// figure (built by `figure`, titled `title`) on `Accept: image/svg+xml`.
async fn run_plotted<T: Serialize + Send + 'static>(
    st: &Arc<AppState>,
    sub: &Submission,
    kind: Kind,
    title: String,
    figure: fn(&T, String) -> Figure,
    work: impl FnOnce(Par, Control<'_>) -> Result<T, Problem> + Send + 'static,
) -> Result<Response, Problem> {
    match st.analysis_job(sub, kind, work).await? {
        Outcome::Done(r) if wants_svg(&sub.headers) => svg_response(&figure(&r, title)),
        Outcome::Done(r) => Ok(Json(r).into_response()),
        Outcome::Accepted(r) => Ok(r),
    }
}

/// The section's response history at one wind speed under the model's forces, and the
/// limit cycle it settles on.
#[utoipa::path(post, path = "/models/{id}/response", operation_id = "model_response", tag = "flutter",
    params(
        ModelId,
        ModelVersion,
        ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job (202 + Location: /jobs/{id})"),
    ),
    request_body = ResponseRequest,
    responses(
        (status = 200, description = "History (JSON; with Accept: image/svg+xml a plot of heave, pitch, lift and moment against time, the limit-cycle envelope marked)", content(
            (ResponseDto = "application/json"),
            (String = "image/svg+xml"),
        )),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        HeavyProblems,
    ))]
async fn response(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    sub: Submission,
    Body(req): Body<ResponseRequest>,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
    let title = format!(
        "{} v{}: response at U = {} m/s",
        m.id, m.version, req.wind_speed
    );
    let s = Structure::from(req.structure).modal("structure")?;
    let opts = ResponseOptions {
        wind_speed: req.wind_speed,
        duration: req.duration,
        initial: [req.initial.heave, req.initial.pitch],
        dt: req.dt,
        every: req.every.unwrap_or(1),
    };
    opts.validate(&s)?;
    let work = move |par: Par, ctl: Control<'_>| {
        // Progress: the run, then what the bands say of where it settled.
        let (run, rest) = (ctl.mapped(0.0, 0.6), ctl.mapped(0.6, 0.4));
        let mut r = respond(&m.model, &s, &opts, ctl.with_progress(&run))?;
        let ctl = ctl.with_progress(&rest);
        let (intervals, warning) = response_bands(&m.model, &s, opts.wind_speed, &r, par, ctl)?;
        r.warnings.extend(warning);
        Ok(ResponseDto::new(r, intervals))
    };
    run_plotted(&st, &sub, Kind::Response, title, figures::response, work).await
}

/// The bifurcation diagram: steady amplitudes against wind speed (a response per speed).
#[utoipa::path(post, path = "/models/{id}/limit-cycles", operation_id = "model_limit_cycles", tag = "flutter",
    params(
        ModelId,
        ModelVersion,
        ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job with progress (202 + Location: /jobs/{id})"),
    ),
    request_body = LimitCyclesRequest,
    responses(
        (status = 200, description = "One row per speed (JSON; with Accept: image/svg+xml the diagram)", content(
            (LimitCyclesResponse = "application/json"),
            (String = "image/svg+xml"),
        )),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        HeavyProblems,
    ))]
async fn cycles(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    sub: Submission,
    Body(req): Body<LimitCyclesRequest>,
) -> Result<Response, Problem> {
    let m = st.model_at(&id, version).await?;
    let title = format!("{} v{}: limit cycles", m.id, m.version);
    let s = Structure::from(req.structure).modal("structure")?;
    let speeds = req.wind_speeds;
    if speeds.is_empty() || speeds.len() > MAX_SPEEDS {
        return Err(Problem::invalid(
            "/wind_speeds",
            format!("give 1 to {MAX_SPEEDS} wind speeds"),
        ));
    }
    let a_max = m.model.pitch.amplitude[1];
    let initial = req
        .initial
        .map_or([0.0, 0.25 * a_max], |i| [i.heave, i.pitch]);
    let duration = req.duration.unwrap_or(DEFAULT_DURATION);
    // Every speed's options are checked before any work, and the diagram's total.
    let total = check_diagram(&s, &speeds, initial, duration)?;
    if total > MAX_DIAGRAM_STEPS {
        return Err(Problem::invalid(
            "/duration",
            format!(
                "{total:.0} steps over all speeds; at most {MAX_DIAGRAM_STEPS:.0}: fewer speeds or a shorter duration"
            ),
        ));
    }
    let work = move |par: Par, ctl: Control<'_>| {
        // Progress: the runs, then the describing function (a sixth of the time or less).
        let (runs, rest) = (ctl.mapped(0.0, 0.85), ctl.mapped(0.85, 0.15));
        let (rows, mut warnings) = limit_cycles(
            &m.model,
            &s,
            &speeds,
            initial,
            duration,
            par,
            ctl.with_progress(&runs),
        )?;
        let ctl = ctl.with_progress(&rest);
        let (df, warning) = flutter_by_amplitude_or_warning(&m.model, &s, par, ctl)?;
        warnings.extend(warning);
        Ok(LimitCyclesResponse {
            limit_cycles: (rows.into_iter())
                .map(|r| {
                    let u = r.wind_speed;
                    CycleRowDto::new(r, (amplitude_at(&df, u), amplitude_interval(&df, u)))
                })
                .collect(),
            describing_function: df.into_iter().map(Into::into).collect(),
            warnings,
        })
    };
    run_plotted(
        &st,
        &sub,
        Kind::LimitCycles,
        title,
        figures::limit_cycles,
        work,
    )
    .await
}
