//! What a network's selection measured, and the criterion a training asks for.

use crate::elm::probe::Criterion;
use crate::elm::select::{SelectionReport, TargetGrid};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// What the selection of neurons and lambda minimises over the held-out record groups.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SelectionCriterion {
    /// The validation MSE of the held-out groups' forces.
    Forces,
    /// The error of the held-out groups' derivatives at the reference amplitude (listed
    /// in the model's `domain`; relative to each component's magnitude, squared,
    /// averaged).
    Derivatives,
    /// Both, each relative to its best cell, added (the default: more accurate
    /// derivatives and flutter than either alone in the sampling study).
    Both,
}

impl From<Criterion> for SelectionCriterion {
    fn from(c: Criterion) -> Self {
        match c {
            Criterion::Mse => SelectionCriterion::Forces,
            Criterion::Probe => SelectionCriterion::Derivatives,
            Criterion::Sum => SelectionCriterion::Both,
        }
    }
}

impl From<SelectionCriterion> for Criterion {
    fn from(c: SelectionCriterion) -> Self {
        match c {
            SelectionCriterion::Forces => Criterion::Mse,
            SelectionCriterion::Derivatives => Criterion::Probe,
            SelectionCriterion::Both => Criterion::Sum,
        }
    }
}

/// One target's selection grid: validation MSE of the standardised target, mean and
/// standard deviation over folds, `[neuron][lambda]`.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = TargetGrid)]
pub struct TargetGridDto {
    /// Mean over folds.
    pub mean_mse: Vec<Vec<f64>>,
    /// Standard deviation over folds (population).
    pub std_mse: Vec<Vec<f64>>,
    /// Chosen neuron count.
    pub neurons: usize,
    /// Chosen lambda.
    pub regularization: f64,
    /// Mean validation MSE of the chosen cell.
    pub validation_mse: f64,
    /// The held-out groups' derivative error, mean over folds, `[neuron][lambda]`: the
    /// squared error of the component's two derivatives at the reference amplitude
    /// (listed in the model's `domain`), relative to its magnitude, averaged over the
    /// fold's groups (the `derivatives` criterion). Absent when no group could be scored,
    /// and for models trained before it was measured.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derivative_error: Option<Vec<Vec<f64>>>,
}

/// What a motion model's selection measured.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Selection {
    /// Neuron counts tried.
    pub neuron_grid: Vec<usize>,
    /// Lambdas tried.
    pub regularization_grid: Vec<f64>,
    /// Folds (whole reduced velocities held out).
    pub folds: usize,
    /// Equivalence tolerance of the selection rule.
    pub tolerance: f64,
    /// What the rule minimised.
    pub criterion: SelectionCriterion,
    /// Per target: C_L, C_M.
    pub targets: Vec<TargetGridDto>,
}

impl From<&TargetGrid> for TargetGridDto {
    fn from(t: &TargetGrid) -> Self {
        Self {
            mean_mse: t.mean_mse.clone(),
            std_mse: t.std_mse.clone(),
            neurons: t.neurons,
            regularization: t.regularization,
            validation_mse: t.validation_mse,
            derivative_error: t.probe_score.clone(),
        }
    }
}

impl From<&SelectionReport> for Selection {
    fn from(s: &SelectionReport) -> Self {
        Self {
            neuron_grid: s.neuron_grid.clone(),
            regularization_grid: s.regularization_grid.clone(),
            folds: s.folds,
            tolerance: s.tolerance,
            criterion: s.criterion.into(),
            targets: s.targets.iter().map(TargetGridDto::from).collect(),
        }
    }
}
