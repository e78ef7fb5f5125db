//! The extreme-learning-machine engine: pure numerics, no I/O.
//!
//! * [`hidden`]: the seeded random layer; [`activation`]: the sigmoid and the dot product
//!   of the single-sample path.
//! * [`factor`]: streaming QR / Gram summaries of [H | Y] and the Tikhonov solves.
//! * [`model`]: one fit with fixed hyper-parameters, the trained [`Elm`], prediction.
//! * [`probe`]: a selection's second judge, the caller's score of the fold networks.
//! * [`select`](mod@select): grouped K-fold selection of neurons x lambda from one factorisation
//!   per fold.

pub mod activation;
pub mod data;
pub mod error;
pub mod factor;
pub mod hidden;
pub mod model;
pub mod probe;
pub mod random;
pub mod scaling;
pub mod select;

pub use data::Dataset;
pub use error::ElmError;
pub use model::{Elm, FitParams, PathChoice, Scratch, SolvePath, TargetFit, fit, fit_with};
pub use select::{SelectionParams, SelectionReport, select, select_with};
