//! Request and response bodies of the API that are not domain types themselves.

use crate::aero::derivatives::{DerivativeTable, FitQuality};
use crate::aero::model::{Choice, TrainingOptions};
use crate::aero::records::{RecordInput, Sampling, Section};
use crate::dynamics::frequency::FlutterResult;
use crate::dynamics::structure::Structure;
use crate::store::StoredModel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// `int | "auto"` and `number | "auto"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum AutoOr<T> {
    /// A fixed value.
    Value(T),
    /// The word "auto".
    Word(AutoWord),
}

/// The only accepted word.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AutoWord {
    /// Cross-validated.
    Auto,
}

impl<T> AutoOr<T> {
    fn choice(self) -> Choice<T> {
        match self {
            AutoOr::Value(v) => Choice::Fixed(v),
            AutoOr::Word(AutoWord::Auto) => Choice::Auto,
        }
    }
}

/// `training` of a train request.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TrainingDto {
    /// Neurons or "auto".
    pub neurons: Option<AutoOr<usize>>,
    /// Lambda or "auto".
    pub regularization: Option<AutoOr<f64>>,
    /// Seed (default 0).
    pub seed: Option<u64>,
    /// Folds (default 5).
    pub folds: Option<usize>,
    /// Neuron grid.
    pub neuron_grid: Option<Vec<usize>>,
    /// Lambda grid.
    pub regularization_grid: Option<Vec<f64>>,
    /// N_tp.
    pub points_per_cycle: Option<usize>,
    /// N_c.
    pub cycles: Option<usize>,
    /// Cycles to skip.
    pub skip_cycles: Option<usize>,
}

impl TrainingDto {
    /// The domain options.
    pub fn options(&self) -> TrainingOptions {
        let d = TrainingOptions::default();
        TrainingOptions {
            neurons: self.neurons.map_or(d.neurons, AutoOr::choice),
            regularization: self.regularization.map_or(d.regularization, AutoOr::choice),
            seed: self.seed.unwrap_or(d.seed),
            folds: self.folds.unwrap_or(d.folds),
            neuron_grid: self.neuron_grid.clone(),
            regularization_grid: self.regularization_grid.clone(),
            sampling: Sampling {
                points_per_cycle: self.points_per_cycle,
                cycles: self.cycles,
                skip_cycles: self.skip_cycles,
            },
        }
    }
}

/// `POST /models/{id}/train` (JSON).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainRequest {
    /// The section.
    pub section: Section,
    /// The records.
    pub records: Vec<RecordInput>,
    /// Options.
    #[serde(default)]
    pub training: TrainingDto,
}

/// One component in a summary.
#[derive(Debug, Clone, Serialize)]
pub struct ComponentSummary {
    /// Neurons.
    pub neurons: usize,
    /// Lambda.
    pub regularization: f64,
    /// Mean validation MSE of the standardised target (absent when not cross-validated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation_mse: Option<f64>,
}

/// The model summary of the API.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSummary {
    /// Id.
    pub id: String,
    /// Version.
    pub version: u64,
    /// RFC 3339.
    pub created_at: String,
    /// Section.
    pub section: Section,
    /// cl_h, cm_h, cl_a, cm_a.
    pub components: BTreeMap<&'static str, ComponentSummary>,
    /// Selection grids and choices per motion (when cross-validated).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub selection: BTreeMap<&'static str, serde_json::Value>,
    /// Training rows per motion.
    pub rows: BTreeMap<&'static str, usize>,
    /// Training domain.
    pub domain: serde_json::Value,
    /// Training wall time (s).
    pub training_seconds: f64,
    /// Seed.
    pub seed: u64,
}

impl ModelSummary {
    /// Summarises a stored model.
    pub fn of(m: &StoredModel) -> Self {
        let sm = &m.model;
        let mut components = BTreeMap::new();
        let mut selection = BTreeMap::new();
        for (motion, mm, names) in [
            ("heave", &sm.heave, ["cl_h", "cm_h"]),
            ("pitch", &sm.pitch, ["cl_a", "cm_a"]),
        ] {
            for (j, name) in names.into_iter().enumerate() {
                let fit = &mm.elm.fits[j];
                components.insert(
                    name,
                    ComponentSummary {
                        neurons: fit.neurons,
                        regularization: fit.regularization,
                        validation_mse: mm.selection.as_ref().map(|s| s.targets[j].validation_mse),
                    },
                );
            }
            if let Some(s) = &mm.selection {
                selection.insert(motion, serde_json::to_value(s).unwrap_or_default());
            }
        }
        let d = |mm: &crate::aero::model::MotionModel| mm.domain.clone();
        Self {
            id: m.id.clone(),
            version: m.version,
            created_at: m.created_at.clone(),
            section: sm.section.clone(),
            components,
            selection,
            rows: BTreeMap::from([("heave", sm.heave.rows), ("pitch", sm.pitch.rows)]),
            domain: serde_json::json!({
                "reduced_velocity": [
                    d(&sm.heave).reduced_velocity[0].max(d(&sm.pitch).reduced_velocity[0]),
                    d(&sm.heave).reduced_velocity[1].min(d(&sm.pitch).reduced_velocity[1]),
                ],
                "heave_amplitude": d(&sm.heave).amplitude,
                "pitch_amplitude": d(&sm.pitch).amplitude,
            }),
            training_seconds: sm.training_seconds,
            seed: sm.seed,
        }
    }
}

/// `POST /models/{id}/derivatives`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DerivativesRequest {
    /// v_r values.
    pub reduced_velocities: Vec<f64>,
    /// Heave amplitude (m).
    pub heave_amplitude: Option<f64>,
    /// Pitch amplitude (rad).
    pub pitch_amplitude: Option<f64>,
}

/// Derivatives response.
#[derive(Debug, Clone, Serialize)]
pub struct DerivativesResponse {
    /// The table, flattened into the response.
    #[serde(flatten)]
    pub table: DerivativeTable,
    /// Fit quality.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_r2: Option<FitQuality>,
    /// Warnings.
    pub warnings: Vec<String>,
}

/// Flutter method.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, Default, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's time-domain simulation.
    #[default]
    TimeDomain,
    /// Determinant from derivative tables.
    FrequencyDomain,
}

/// `POST /models/{id}/flutter` and the model form of `POST /flutter`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlutterRequest {
    /// Model id (only in `POST /flutter`).
    pub model: Option<String>,
    /// The structure.
    pub structure: Structure,
    /// Method.
    #[serde(default)]
    pub method: Method,
    /// Wind-speed bracket.
    pub wind_speed_range: Option<[f64; 2]>,
    /// Tolerance (m/s).
    pub tolerance: Option<f64>,
    /// Section (table form of `POST /flutter`).
    pub section: Option<Section>,
    /// Derivative table (table form of `POST /flutter`).
    pub derivatives: Option<DerivativeTable>,
}

/// Flutter response.
#[derive(Debug, Clone, Serialize)]
pub struct FlutterResponse {
    /// Result.
    #[serde(flatten)]
    pub result: FlutterResult,
    /// Method used.
    pub method: Method,
    /// Wall time (s).
    pub seconds: f64,
}

/// `POST /compare`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareRequest {
    /// Reference series.
    pub reference: Vec<f64>,
    /// Candidate series.
    pub candidate: Vec<f64>,
    /// dt (s).
    pub dt: f64,
    /// T_phase (s).
    pub phase_time_scale: Option<f64>,
}

/// `POST /reference/flat-plate/derivatives`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlatPlateDerivativesRequest {
    /// v_r values.
    pub reduced_velocities: Vec<f64>,
}
