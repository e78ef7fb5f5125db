//! Errors of the aerodynamic domain.

use crate::elm::ElmError;
use thiserror::Error;

/// A fault in aerodynamic input or in the training beneath it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AeroError {
    /// A value of the request is invalid. `path` names the field as slash-separated
    /// segments from the request's root (`records/3/dt`, `section/width`).
    #[error("{path}: {reason}")]
    Invalid {
        /// Which field.
        path: String,
        /// Why, in words.
        reason: String,
    },
    /// The learning engine refused (bad hyper-parameters) or failed.
    #[error("{context}: {source}")]
    Engine {
        /// Where in the section model (e.g. `training/heave`).
        context: String,
        /// The engine's error.
        source: ElmError,
    },
    /// Cancelled through the control flag.
    #[error("cancelled")]
    Cancelled,
}

impl AeroError {
    /// Shorthand for [`AeroError::Invalid`].
    pub fn invalid(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid {
            path: path.into(),
            reason: reason.into(),
        }
    }
}

/// Checks that `v` is finite and > 0.
pub fn positive(path: &str, v: f64) -> Result<f64, AeroError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(AeroError::invalid(
            path,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

/// Checks that every value is finite.
pub fn finite_all(path: &str, v: &[f64]) -> Result<(), AeroError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(AeroError::invalid(
            format!("{path}/{i}"),
            "must be a finite number",
        )),
        None => Ok(()),
    }
}

/// Largest chord width accepted (m): beyond every bridge deck, and well inside the range
/// where forces (0.5 rho U^2 B^2) stay finite in f64.
pub const MAX_WIDTH: f64 = 1.0e3;
/// Largest air density accepted (kg/m^3).
pub const MAX_AIR_DENSITY: f64 = 1.0e2;
/// Largest wind speed accepted (m/s).
pub const MAX_WIND_SPEED: f64 = 1.0e3;

/// Checks that `v` is finite, > 0 and <= `max` (a sanity bound that keeps every derived
/// force finite).
pub fn positive_at_most(path: &str, v: f64, max: f64) -> Result<f64, AeroError> {
    let v = positive(path, v)?;
    if v > max {
        return Err(AeroError::invalid(
            path,
            format!("{v} exceeds the largest accepted value {max}"),
        ));
    }
    Ok(v)
}

/// Reduced velocities accepted, U/(fB): K = 2 pi / v_r from 0.006 to 630, beyond every
/// forced-oscillation test, and where harmonic motion and its fit stay finite.
pub const REDUCED_VELOCITY_RANGE: [f64; 2] = [1.0e-2, 1.0e3];

/// Checks that `v` is finite and in `[range[0], range[1]]`.
pub fn within(path: &str, v: f64, range: [f64; 2]) -> Result<f64, AeroError> {
    if v.is_finite() && v >= range[0] && v <= range[1] {
        Ok(v)
    } else {
        Err(AeroError::invalid(
            path,
            format!(
                "must be a number in [{:e}, {:e}], got {v}",
                range[0], range[1]
            ),
        ))
    }
}
