//! Schemas of bounded values, built from the same constants the domain validates with,
//! so that the contract cannot drift from the checks (utoipa's attributes take literals
//! only, hence these functions for `schema_with`).

use crate::aero::error::{MAX_AIR_DENSITY, MAX_WIDTH, MAX_WIND_SPEED, REDUCED_VELOCITY_RANGE};
use crate::aero::records::{MAX_DT, MIN_DT, MIN_SAMPLES};
use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, Schema, Type};
use utoipa::openapi::{RefOr, schema::SchemaType};

fn number(desc: &str) -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(SchemaType::new(Type::Number))
        .description(Some(desc))
}

/// A number in (0, max].
fn positive_at_most(max: f64, desc: &str) -> RefOr<Schema> {
    number(desc)
        .exclusive_minimum(Some(0.0))
        .maximum(Some(max))
        .into()
}

/// Chord width B (m).
pub fn width() -> RefOr<Schema> {
    positive_at_most(MAX_WIDTH, "Chord width B (m)")
}

/// Air density rho (kg/m^3).
pub fn air_density() -> RefOr<Schema> {
    positive_at_most(MAX_AIR_DENSITY, "Air density rho (kg/m^3)")
}

/// Wind speed U (m/s).
pub fn wind_speed() -> RefOr<Schema> {
    positive_at_most(MAX_WIND_SPEED, "Wind speed U (m/s)")
}

/// Sampling interval (s).
pub fn dt() -> RefOr<Schema> {
    number("Sampling interval dt (s)")
        .minimum(Some(MIN_DT))
        .maximum(Some(MAX_DT))
        .into()
}

/// A list of reduced velocities v_r = U / (f B), at least one.
pub fn reduced_velocities() -> RefOr<Schema> {
    let item = number("Reduced velocity v_r = U / (f B)")
        .minimum(Some(REDUCED_VELOCITY_RANGE[0]))
        .maximum(Some(REDUCED_VELOCITY_RANGE[1]));
    ArrayBuilder::new().items(item).min_items(Some(1)).into()
}

/// A time history of at least [`MIN_SAMPLES`] samples.
pub fn history() -> RefOr<Schema> {
    ArrayBuilder::new()
        .items(ObjectBuilder::new().schema_type(SchemaType::new(Type::Number)))
        .min_items(Some(MIN_SAMPLES))
        .into()
}

/// Optional time history of at least [`MIN_SAMPLES`] samples.
pub fn optional_history() -> RefOr<Schema> {
    ArrayBuilder::new()
        .schema_type(SchemaType::from_iter([Type::Array, Type::Null]))
        .items(ObjectBuilder::new().schema_type(SchemaType::new(Type::Number)))
        .min_items(Some(MIN_SAMPLES))
        .into()
}
