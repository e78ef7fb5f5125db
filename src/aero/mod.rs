//! Aerodynamics of a deck section: records, features, section models, the flat-plate
//! oracle, derivative extraction and comparison metrics. Pure domain code.

pub mod calculus;
pub mod error;
pub mod theodorsen;

pub use error::AeroError;
