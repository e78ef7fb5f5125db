//! Flutter: on the model in the path, or (`POST /flutter`) on a stored model or a
//! derivative table; of a 2-DOF section (`structure`) or a whole bridge (`modal`).

use super::analysis::svg_response;
use super::bridge::{BridgePlan, GivenTable, Whole};
use crate::aero::derivatives::{extract, flutter_grid};
use crate::aero::model::SectionModel;
use crate::aero::records::Section;
use crate::control::Control;
use crate::dynamics::frequency::frequency_domain;
use crate::dynamics::interval::{divergence_with_interval, intervals};
use crate::dynamics::modal::{ModalInput, ModalStructure};
use crate::dynamics::multimode::StaticSlopes;
use crate::dynamics::search::{
    SearchOptions, check_options, start_in_flutter_mode, time_domain_search,
};
use crate::dynamics::start::{describe_start, one_amplitude_motions};
use crate::dynamics::structure::{Modal, Structure};
use crate::http::dto::{
    FlutterRequest, FlutterResponse, GivenLimits, Method, ModalDto, ModelFlutterRequest,
    SpanSectionDto, StructureDto, TableFlutterRequest, parse_model_flutter,
};
use crate::http::error::{BodyProblems, HeavyProblems, ModelProblems, Problem, StorageProblems};
use crate::http::extract::{Body, ModelId, ModelVersion, Submission, wants_csv, wants_svg};
use crate::http::figures;
use crate::http::jobs::{JobView, Kind};
use crate::http::state::AppState;
use crate::http::work::Outcome;
use crate::store::{StoredModel, valid_id};
use axum::Json;
use axum::extract::State;
use axum::http::{HeaderMap, header};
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

/// Critical flutter wind speed of the model on a 2-DOF structure or a whole bridge.
#[utoipa::path(post, path = "/models/{id}/flutter", operation_id = "model_flutter", tag = "flutter",
    params(
        ModelId,
        ModelVersion,
        ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job (202 + Location: /jobs/{id})"),
    ),
    request_body = ModelFlutterRequest,
    responses(
        (status = 200, description = "Result (the diagram as CSV with Accept: text/csv; with Accept: image/svg+xml a plot: V-f / V-g of the diagram, or the search's growth rates and frequencies, U_cr marked and its interval shaded)", content(
            (FlutterResponse = "application/json"),
            (String = "text/csv"),
            (String = "image/svg+xml"),
        )),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        HeavyProblems,
    ))]
async fn model_flutter(
    State(st): State<Arc<AppState>>,
    ModelId(id): ModelId,
    ModelVersion { version }: ModelVersion,
    sub: Submission,
    Body(body): Body<Value>,
) -> Result<Response, Problem> {
    let req = parse_model_flutter(body)?;
    let m = st.model_at(&id, version).await?;
    run_model_flutter(&st, &sub, m, req).await
}

/// Flutter on a stored model (`model`) or on a derivative table (`section` +
/// `derivatives`, frequency domain), of a 2-DOF section or a whole bridge.
#[utoipa::path(post, path = "/flutter", operation_id = "flutter", tag = "flutter",
    params(ModelVersion, ("Prefer" = Option<String>, Header, description = "`respond-async` runs it as a job (202 + Location: /jobs/{id})")),
    request_body = FlutterRequest,
    responses(
        (status = 200, description = "Result (the diagram as CSV with Accept: text/csv; with Accept: image/svg+xml a plot: V-f / V-g of the diagram, or the search's growth rates and frequencies, U_cr marked and its interval shaded)", content(
            (FlutterResponse = "application/json"),
            (String = "text/csv"),
            (String = "image/svg+xml"),
        )),
        (status = 202, description = "Running as a job", body = JobView,
            headers(("Location" = String, description = "/jobs/{id}"))),
        BodyProblems,
        ModelProblems,
        StorageProblems,
        HeavyProblems,
    ))]
async fn flutter(
    State(st): State<Arc<AppState>>,
    ModelVersion { version }: ModelVersion,
    sub: Submission,
    Body(body): Body<Value>,
) -> Result<Response, Problem> {
    match FlutterRequest::parse(body)? {
        FlutterRequest::Model(req) => {
            let (id, req) = (*req).split();
            if !valid_id(&id) {
                return Err(Problem::invalid("/model", "is not a valid model id"));
            }
            let m = st.model_at(&id, version).await?;
            run_model_flutter(&st, &sub, m, req).await
        }
        FlutterRequest::Table(req) => table_flutter(&st, &sub, *req).await,
    }
}

/// The structure of a request: a 2-DOF section or a bridge, exactly one.
enum Frame {
    Section(Modal),
    Bridge(ModalDto),
}

fn frame(structure: Option<StructureDto>, modal: Option<ModalDto>) -> Result<Frame, Problem> {
    match (structure, modal) {
        (Some(s), None) => Ok(Frame::Section(Structure::from(s).modal("structure")?)),
        (None, Some(m)) => Ok(Frame::Bridge(m)),
        (Some(_), Some(_)) => Err(Problem::invalid(
            "/modal",
            "give either structure (2-DOF) or modal (a bridge), not both",
        )),
        (None, None) => Err(Problem::invalid(
            "/structure",
            "give structure (2-DOF) or modal (a bridge)",
        )),
    }
}

/// The 2-DOF section as the modal form (two uniform modes over a unit span), for the
/// multimode solver (a diagram of a section); no sections.
fn section_as_bridge(s: &Modal) -> (ModalInput, Option<Vec<SpanSectionDto>>) {
    (ModalInput::from(&ModalStructure::from(s)), None)
}

/// A bridge request's structure and its sections.
fn bridge_parts(modal: ModalDto) -> (ModalInput, Option<Vec<SpanSectionDto>>) {
    (modal.structure(), modal.sections)
}

/// The answer as JSON, its plot on `Accept: image/svg+xml` (titled `title`), or its
/// diagram as CSV when asked for and present.
fn answer(headers: &HeaderMap, r: FlutterResponse, title: String) -> Result<Response, Problem> {
    if wants_svg(headers) {
        return svg_response(&figures::flutter(&r, title));
    }
    Ok(match (&r.diagram, wants_csv(headers)) {
        (Some(d), true) => ([(header::CONTENT_TYPE, "text/csv")], d.csv()).into_response(),
        _ => Json(r).into_response(),
    })
}

/// Runs heavy flutter work on a worker, or as a job; renders the synchronous answer.
async fn run_heavy(
    st: &Arc<AppState>,
    sub: &Submission,
    title: String,
    work: impl FnOnce(Par, Control<'_>) -> Result<FlutterResponse, Problem> + Send + 'static,
) -> Result<Response, Problem> {
    match st.analysis_job(sub, Kind::Flutter, work).await? {
        Outcome::Done(r) => answer(&sub.headers, r, title),
        Outcome::Accepted(r) => Ok(r),
    }
}

async fn run_model_flutter(
    st: &Arc<AppState>,
    sub: &Submission,
    m: Arc<StoredModel>,
    req: ModelFlutterRequest,
) -> Result<Response, Problem> {
    let frame = frame(req.structure, req.modal)?;
    let slopes = (req.static_slopes.map(|d| d.slopes("static_slopes"))).transpose()?;
    let title = format!("{} v{}: flutter", m.id, m.version);
    let diagram = req.diagram.map(|d| d.wind_speeds);
    let (structure, sections) = match frame {
        Frame::Bridge(modal) => bridge_parts(modal),
        Frame::Section(s) if diagram.is_some() => section_as_bridge(&s),
        Frame::Section(s) => {
            // The 2-DOF section without a diagram: the paper's methods.
            // An initial pitch is the time domain's: asking for one asks for it.
            let (method, chosen) = match req.method {
                Some(method) => (method, None),
                None if req.initial_pitch.is_some() => (Method::TimeDomain, None),
                None => default_method(&m.model),
            };
            let mut opts = SearchOptions {
                range: req.wind_speed_range,
                tolerance: req.tolerance.unwrap_or(SearchOptions::default().tolerance),
                ..SearchOptions::default()
            };
            let a_max = m.model.pitch.amplitude[1];
            if let Some(a) = req.initial_pitch {
                if method == Method::FrequencyDomain {
                    return Err(Problem::invalid(
                        "/initial_pitch",
                        "is the time domain's initial displacement; the frequency domain has none",
                    ));
                }
                if !(a.is_finite() && a > 0.0 && a <= a_max) {
                    return Err(Problem::invalid(
                        "/initial_pitch",
                        format!(
                            "must be in (0, {a_max:.4}] rad, the largest trained pitch amplitude"
                        ),
                    ));
                }
                opts.simulation.initial_fraction = Some(a / a_max);
            }
            check_options(&opts)?;
            return run_heavy(st, sub, title, move |par, ctl| {
                let mut answer = section_flutter(&m, &s, opts, method, slopes, (ctl, par))?;
                answer.warnings.splice(0..0, chosen);
                Ok(answer)
            })
            .await;
        }
    };
    if req.initial_pitch.is_some() {
        return Err(Problem::invalid(
            "/initial_pitch",
            "is the time domain's initial displacement; a bridge (modal) or a diagram is solved in the frequency domain",
        ));
    }
    if req.method == Some(Method::TimeDomain) {
        return Err(Problem::invalid(
            "/method",
            "time-domain works on the 2-DOF structure without a diagram; a bridge (modal) or a diagram is solved in the frequency domain",
        ));
    }
    let plan = BridgePlan::new(
        st,
        structure,
        sections,
        Whole::Model(m),
        req.wind_speed_range,
        req.tolerance,
        diagram,
    )?
    .with_static_slopes(slopes)?;
    run_heavy(st, sub, title, move |par, ctl| plan.run(par, ctl)).await
}

/// The method of a 2-DOF section's flutter when the request names none: the time domain
/// (the paper's), or the frequency domain for a model with a motion trained on one
/// amplitude ([`one_amplitude_motions`]: the method to trust there), with a warning that
/// says why and how to ask for the other.
fn default_method(model: &SectionModel) -> (Method, Option<String>) {
    let motions = one_amplitude_motions(model);
    if motions.is_empty() {
        return (Method::TimeDomain, None);
    }
    let names: Vec<&str> = motions.iter().map(|m| m.name()).collect();
    let why = format!(
        "no method asked: the frequency domain, which reads the derivatives at the one amplitude the {} records have; on such records the time domain's U_cr was up to 11 % off where the frequency domain's stayed within 1.4 % (BENCHMARKS.md); ask \"method\": \"time-domain\" for the paper's simulation",
        names.join(" and ")
    );
    (Method::FrequencyDomain, Some(why))
}

async fn table_flutter(
    st: &Arc<AppState>,
    sub: &Submission,
    mut req: TableFlutterRequest,
) -> Result<Response, Problem> {
    let limits = req.derivatives.bands.take().map(GivenLimits::from);
    let given = GivenTable::new(req.derivatives.into(), limits, "derivatives/bands")?;
    let slopes = (req.static_slopes.map(|d| d.slopes("static_slopes"))).transpose()?;
    let section = Section::from(req.section);
    let title = "derivative table: flutter".to_string();
    let diagram = req.diagram.map(|d| d.wind_speeds);
    let (structure, sections) = match frame(req.structure, req.modal)? {
        Frame::Bridge(modal) => bridge_parts(modal),
        Frame::Section(s) if diagram.is_some() => section_as_bridge(&s),
        Frame::Section(s) => {
            // The 2-DOF determinant (the lateral terms and their bands have nothing to
            // act on).
            let (table, bands) = (given.table.two_dof(), given.bands);
            let range = req.wind_speed_range;
            let t = Instant::now();
            let (result, iv, (divergence, divergence_interval)) = st
                .analysis(move |_| {
                    let mut result = frequency_domain(&table, &section, &s, range)?;
                    let point = result.point();
                    let iv = match &bands {
                        Some(b) => intervals(&table, b, &section, &s, range, point, &mut result)?,
                        None => None,
                    };
                    let divergence = divergence_with_interval(
                        &table,
                        bands.as_ref(),
                        &section,
                        &s,
                        slopes,
                        &mut result.warnings,
                    )?;
                    Ok((result, iv, divergence))
                })
                .await?;
            let seconds = t.elapsed().as_secs_f64();
            let mut r = FlutterResponse::new(result, Method::FrequencyDomain, seconds);
            r.set_intervals(iv);
            r.set_divergence(divergence, divergence_interval);
            return answer(&sub.headers, r, title);
        }
    };
    let plan = BridgePlan::new(
        st,
        structure,
        sections,
        Whole::Table(Box::new(given), section),
        req.wind_speed_range,
        None,
        diagram,
    )?
    .with_static_slopes(slopes)?;
    run_heavy(st, sub, title, move |par, ctl| plan.run(par, ctl)).await
}

fn section_flutter(
    m: &StoredModel,
    s: &Modal,
    mut opts: SearchOptions,
    method: Method,
    slopes: Option<StaticSlopes>,
    (ctl, par): (Control<'_>, Par),
) -> Result<FlutterResponse, Problem> {
    let t = Instant::now();
    // The derivatives on the model's range: the frequency-domain solution, and the bands
    // the intervals of either method come from.
    let ex = extract(&m.model, &flutter_grid(&m.model), None, None, ctl)?;
    // The frequency domain of those derivatives: the answer of that method, the start of
    // the time domain's runs, and the point both methods' intervals span.
    let fd = frequency_domain(&ex.table, &m.model.section, s, opts.range)?;
    let fd_point = fd.point();
    let mut result = match method {
        Method::TimeDomain => {
            start_in_flutter_mode(&mut opts, &fd, &ex.table, &m.model.section, s)?;
            time_domain_search(&m.model, s, &opts, ctl, par)?
        }
        Method::FrequencyDomain => fd,
    };
    let iv = match &ex.bands {
        Some(b) => {
            let section = &m.model.section;
            intervals(&ex.table, b, section, s, opts.range, fd_point, &mut result)?
        }
        None => None,
    };
    // Which amplitudes the answer is at: for an amplitude-dependent section it matters.
    result.warnings.push(match method {
        Method::TimeDomain => describe_start(&m.model, &opts.simulation),
        Method::FrequencyDomain => format!(
            "derivatives at heave {:.4} m and pitch {:.4} rad (the reference amplitudes: the trained ones nearest the middle of each range among those recorded at the most reduced velocities); for an amplitude-dependent section see /derivatives with amplitudes",
            ex.heave_amplitude, ex.pitch_amplitude
        ),
    });
    let (divergence, divergence_interval) = divergence_with_interval(
        &ex.table,
        ex.bands.as_ref(),
        &m.model.section,
        s,
        slopes,
        &mut result.warnings,
    )?;
    if method == Method::TimeDomain && fd_point.is_none() && result.critical_wind_speed.is_some() {
        if let Some(d) = divergence {
            result.warnings.push(format!(
                "the frequency domain of the same model finds no flutter but divergence at {:.2} m/s: the time domain's instability may be that divergence (a static drift, not an oscillation), and its frequency then no flutter frequency",
                d.wind_speed
            ));
        }
    }
    let mut answer = FlutterResponse::new(result, method, t.elapsed().as_secs_f64());
    answer.set_intervals(iv);
    answer.set_divergence(divergence, divergence_interval);
    Ok(answer)
}
