//! The engine's error type: small, flat, and saying which argument is wrong.

use thiserror::Error;

/// Everything that can go wrong when fitting or applying an ELM.
///
/// Every variant is a fault of the caller's data or parameters except
/// [`ElmError::Numerical`], which means a decomposition failed to converge.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ElmError {
    /// The data set has no rows (or no columns where columns are required).
    #[error("{what} is empty")]
    Empty {
        /// Which argument is empty.
        what: &'static str,
    },
    /// A value is NaN or infinite.
    #[error("{what} has a non-finite value at row {row}, column {col}")]
    NonFinite {
        /// Which argument holds it.
        what: &'static str,
        /// Zero-based row.
        row: usize,
        /// Zero-based column.
        col: usize,
    },
    /// Two arguments that must agree in size do not.
    #[error("shape mismatch: {what} (expected {expected}, got {got})")]
    Shape {
        /// What was compared.
        what: &'static str,
        /// The size that was required.
        expected: usize,
        /// The size that was given.
        got: usize,
    },
    /// A hyper-parameter or grid value is outside its allowed range.
    #[error("{what} = {value} is out of range: {range}")]
    OutOfRange {
        /// The parameter's name.
        what: &'static str,
        /// The offending value, formatted.
        value: String,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// Grouped K-fold needs at least K groups.
    #[error("{folds}-fold cross-validation needs at least {folds} groups (records), got {groups}")]
    TooFewGroups {
        /// Requested folds.
        folds: usize,
        /// Distinct groups in the data.
        groups: usize,
    },
    /// A dense decomposition did not converge (a fault of the numerics, not of the data).
    #[error("numerical failure: {0}")]
    Numerical(&'static str),
    /// The work was cancelled through its cancellation flag.
    #[error("cancelled")]
    Cancelled,
}
