//! The grids and rule of a selection, validated before any fit (linfa's style: a
//! [`SelectionParams`] that passed [`SelectionParams::validated`] is what
//! [`super::select_with`] runs on).

use crate::elm::error::ElmError;
use crate::elm::hidden::Features;
use crate::elm::model::{check_lambda, check_neurons};
use crate::elm::probe::Criterion;

/// Grids and rule of a selection.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectionParams {
    /// Neuron counts to try (sorted and de-duplicated on validation), each 1..=5000.
    pub neuron_grid: Vec<usize>,
    /// Lambdas to try, each finite and >= 0.
    pub regularization_grid: Vec<f64>,
    /// Number of folds K >= 2 (at most the number of groups).
    pub folds: usize,
    /// Cells whose mean validation MSE is within this fraction of the best are
    /// equivalent; the smallest neuron count among them wins. Default 0.01.
    pub tolerance: f64,
    /// Seed of the hidden layer and of the fold assignment.
    pub seed: u64,
    /// Groups that are never held out: they train every fold (e.g. the lowest and highest
    /// reduced velocity, so that validation measures interpolation, which is what a model
    /// is asked for, and not extrapolation past the records).
    pub train_only: Vec<usize>,
    /// What the hidden neurons compute.
    pub features: Features,
    /// How the validation MSE and a probe's score (when [`super::select_with`] gets one) decide.
    pub criterion: Criterion,
}

/// Default neuron grid before the row cap: log-spaced over 10..1000. Larger networks
/// gained less in the sampling study than an ensemble of these, which costs less: each
/// count costs an O(n^3) SVD per fold (the old grid to 5000 took half an hour at 48,000
/// rows).
pub const DEFAULT_NEURONS: [usize; 9] = [10, 20, 50, 100, 200, 350, 500, 750, 1000];

/// Default lambda grid: 1e-10 ... 1 in half decades (the paper's range; the sweep costs
/// little next to the SVD each count needs, and whole decades were too coarse near the
/// optimum, measured in the sampling study).
pub fn default_regularization_grid() -> Vec<f64> {
    (-20..=0).map(|e| 10f64.powf(f64::from(e) / 2.0)).collect()
}

impl SelectionParams {
    /// The default selection for a data set of `rows` rows: [`DEFAULT_NEURONS`] up to
    /// rows / 4 (at least the first entry: a fold's training set then keeps three or more
    /// rows per neuron, and each count costs O(n^3) per fold), the default lambda grid,
    /// 5 folds, 1% tolerance, plain features (homogeneous ones fit harmonic records
    /// better but generalise badly to arbitrary motion: BENCHMARKS.md, "Homogeneous
    /// features").
    pub fn default_for(rows: usize, seed: u64) -> Self {
        let cap = (rows / 4).max(DEFAULT_NEURONS[0]);
        Self {
            neuron_grid: DEFAULT_NEURONS
                .iter()
                .copied()
                .filter(|&n| n <= cap)
                .collect(),
            regularization_grid: default_regularization_grid(),
            folds: 5,
            tolerance: 0.01,
            seed,
            train_only: Vec::new(),
            features: Features::Plain,
            criterion: Criterion::Mse,
        }
    }

    /// Checks every value and returns the grids sorted and de-duplicated.
    pub fn validated(&self) -> Result<Self, ElmError> {
        if self.neuron_grid.is_empty() {
            return Err(ElmError::Empty {
                what: "neuron_grid",
            });
        }
        if self.regularization_grid.is_empty() {
            return Err(ElmError::Empty {
                what: "regularization_grid",
            });
        }
        for &n in &self.neuron_grid {
            check_neurons("neuron_grid", n)?;
        }
        for &l in &self.regularization_grid {
            check_lambda("regularization_grid", l)?;
        }
        if self.folds < 2 {
            return Err(ElmError::OutOfRange {
                what: "folds",
                value: self.folds.to_string(),
                range: "an integer >= 2",
            });
        }
        if !(self.tolerance.is_finite() && (0.0..=1.0).contains(&self.tolerance)) {
            return Err(ElmError::OutOfRange {
                what: "tolerance",
                value: self.tolerance.to_string(),
                range: "a number in [0, 1]",
            });
        }
        let mut out = self.clone();
        out.neuron_grid.sort_unstable();
        out.neuron_grid.dedup();
        out.regularization_grid.sort_by(f64::total_cmp);
        out.regularization_grid.dedup();
        Ok(out)
    }
}
