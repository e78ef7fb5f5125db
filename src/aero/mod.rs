//! Aerodynamics of a deck section: records, features, section models, the flat-plate
//! oracle, derivative extraction and comparison metrics. Pure domain code.

pub mod calculus;
pub mod calibration;
pub mod derivatives;
pub mod error;
pub mod flat_plate;
pub mod harmonics;
pub mod memory;
pub mod metrics;
pub mod model;
pub mod nonlinear_plate;
pub mod records;
pub mod study;
pub mod theodorsen;
pub mod training;
pub mod wagner;

pub use error::AeroError;
