//! The bundled default model: the flat plate trained with default selection on the
//! default generated data set. `aeroelm build-default-models` calls [`build_flat_plate`].

use crate::aero::flat_plate::FlatPlateRecords;
use crate::aero::training::{TrainingOptions, train};
use crate::control::Control;
use crate::store::StoredModel;
use faer::Par;

/// Id of the bundled flat-plate model.
pub const FLAT_PLATE_ID: &str = "flat-plate";

/// Fixed creation time of bundled models, so that rebuilding gives the same bytes.
pub const BUNDLED_CREATED_AT: &str = "2026-12-13T00:00:00Z";

/// Trains the bundled flat-plate model. Two threads regardless of the machine (faer's
/// blocked kernels split work by thread count, so a fixed count makes the bytes
/// reproducible on any machine with the same SIMD level); `training_seconds` is not
/// recorded (0) for the same reason.
pub fn build_flat_plate() -> StoredModel {
    let spec = FlatPlateRecords::default();
    let records = spec
        .generate()
        .expect("the default generator options are valid");
    let mut model = train(
        &spec.section(),
        &records,
        &TrainingOptions::default(),
        Control::none(),
        Par::rayon(2),
    )
    .expect("the default flat-plate data set trains");
    model.training_seconds = 0.0;
    model.section.description = Some("flat plate (Theodorsen), bundled default".into());
    StoredModel {
        id: FLAT_PLATE_ID.into(),
        version: 1,
        created_at: BUNDLED_CREATED_AT.into(),
        model,
    }
}
