//! `/reference`: the flat plate (Theodorsen) as records to train on and as derivatives.

use super::analysis::{TableAnswer, table_response};
use crate::aero::derivatives::DerivativeTable;
use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::records::Section;
use crate::http::dto::{
    DerivativesResponse, FlatPlateDerivativesRequest, FlatPlateRecordsRequest, GeneratedRecords,
    NonlinearPlateRecordsRequest, RecordDto,
};
use crate::http::error::{BodyProblems, Problem, TimeoutProblems};
use crate::http::extract::Body;
use crate::http::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use std::sync::Arc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<Arc<AppState>> {
    OpenApiRouter::new()
        .routes(routes!(flat_plate_records))
        .routes(routes!(flat_plate_derivatives))
        .routes(routes!(nonlinear_plate_records))
}

/// Generated records of the non-linear reference section (the Jones-Wagner flat plate
/// whose circulatory input saturates at a_s): a train body ready to POST.
#[utoipa::path(post, path = "/reference/nonlinear-plate/records", operation_id = "nonlinear_plate_records", tag = "reference",
    request_body = NonlinearPlateRecordsRequest,
    responses(
        (status = 200, description = "Train body", body = GeneratedRecords),
        BodyProblems,
        TimeoutProblems,
    ))]
async fn nonlinear_plate_records(
    State(st): State<Arc<AppState>>,
    Body(req): Body<NonlinearPlateRecordsRequest>,
) -> Result<Json<GeneratedRecords>, Problem> {
    let spec = req.spec()?;
    spec.validate()?;
    // Validated work is bounded (samples and warm-up steps), but seconds, not micro-.
    let (records, section) = st
        .analysis(move |_| Ok((spec.generate()?, spec.section().section)))
        .await?;
    Ok(Json(GeneratedRecords {
        section: (&section).into(),
        records: records.into_iter().map(RecordDto::from).collect(),
    }))
}

/// Generated flat-plate (Theodorsen) records: a train body ready to POST.
#[utoipa::path(post, path = "/reference/flat-plate/records", operation_id = "flat_plate_records", tag = "reference",
    request_body = FlatPlateRecordsRequest,
    responses(
        (status = 200, description = "Train body", body = GeneratedRecords),
        BodyProblems,
    ))]
async fn flat_plate_records(
    Body(req): Body<FlatPlateRecordsRequest>,
) -> Result<Json<GeneratedRecords>, Problem> {
    let spec = FlatPlateRecords::from(req);
    let records = spec.generate()?;
    let section = Section {
        width: spec.width,
        air_density: spec.air_density,
        description: Some("flat plate (Theodorsen), generated".into()),
    };
    Ok(Json(GeneratedRecords {
        section: (&section).into(),
        records: records.into_iter().map(RecordDto::from).collect(),
    }))
}

/// Theodorsen's flat-plate derivatives.
#[utoipa::path(post, path = "/reference/flat-plate/derivatives", operation_id = "flat_plate_derivatives", tag = "reference",
    request_body = FlatPlateDerivativesRequest,
    responses(
        (status = 200, description = "Derivative table (JSON, or CSV with Accept: text/csv)", content(
            (DerivativesResponse = "application/json"),
            (String = "text/csv"),
            (String = "image/svg+xml"),
        )),
        BodyProblems,
    ))]
async fn flat_plate_derivatives(
    headers: HeaderMap,
    Body(req): Body<FlatPlateDerivativesRequest>,
) -> Result<Response, Problem> {
    let table = DerivativeTable::flat_plate(&req.reduced_velocities)?;
    table_response(
        &headers,
        TableAnswer {
            table,
            bands: None,
            reference: None,
            fit_r2: None,
            warnings: Vec::new(),
            title: "flat plate (Theodorsen): flutter derivatives".into(),
            by_amplitude: Vec::new(),
        },
    )
}
