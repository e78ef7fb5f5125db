//! Wire forms of sections, records and train requests, and their conversions into the
//! domain's unchecked forms (the domain validates those). The reference generators'
//! requests are in `reference.rs`.

use super::bounds;
use super::models::{HiddenFeatures, ModelForm};
use super::selection::SelectionCriterion;
use crate::aero::records::{RecordInput, Sampling, Section};
use crate::aero::training::{Choice, FormChoice, TrainingOptions};
use crate::elm::hidden::Features;
use crate::elm::probe::Criterion;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A deck cross-section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Section)]
pub struct SectionDto {
    /// Chord width B (m).
    #[schema(schema_with = bounds::width)]
    pub width: f64,
    /// Air density rho (kg/m^3).
    #[schema(schema_with = bounds::air_density)]
    pub air_density: f64,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
}

impl From<SectionDto> for Section {
    fn from(s: SectionDto) -> Self {
        Section {
            width: s.width,
            air_density: s.air_density,
            description: s.description,
        }
    }
}

impl From<&Section> for SectionDto {
    fn from(s: &Section) -> Self {
        SectionDto {
            width: s.width,
            air_density: s.air_density,
            description: s.description.clone(),
        }
    }
}

/// One forced-oscillation record. A single-motion record (`heave` or `pitch`) gives
/// `displacement`; a `coupled` record gives both motions at once, `heave` and `pitch`.
/// Exactly one force pair: `lift` + `moment` (N/m, N m/m) or `cl` + `cm`; velocities,
/// accelerations and frequency are estimated when absent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Record)]
pub struct RecordDto {
    /// `heave`, `pitch` or `coupled`.
    #[schema(pattern = "^(heave|pitch|coupled)$")]
    pub motion: String,
    /// Wind speed U (m/s).
    #[schema(schema_with = bounds::wind_speed)]
    pub wind_speed: f64,
    /// Sampling interval (s).
    #[schema(schema_with = bounds::dt)]
    pub dt: f64,
    /// Displacement of a single-motion record (m for heave, rad for pitch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(schema_with = bounds::optional_history)]
    pub displacement: Option<Vec<f64>>,
    /// Velocity of a single-motion record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// Acceleration of a single-motion record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<Vec<f64>>,
    /// h(t) (m) of a coupled record.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(schema_with = bounds::optional_history)]
    pub heave: Option<Vec<f64>>,
    /// h'(t) of a coupled record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave_velocity: Option<Vec<f64>>,
    /// h''(t) of a coupled record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave_acceleration: Option<Vec<f64>>,
    /// a(t) (rad) of a coupled record, same length as `heave`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(schema_with = bounds::optional_history)]
    pub pitch: Option<Vec<f64>>,
    /// a'(t) of a coupled record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_velocity: Option<Vec<f64>>,
    /// a''(t) of a coupled record; estimated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_acceleration: Option<Vec<f64>>,
    /// Lift (N/m), with `moment`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift: Option<Vec<f64>>,
    /// Moment (N m/m), with `lift`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<Vec<f64>>,
    /// Lift coefficient L / (0.5 rho U^2 B), with `cm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cl: Option<Vec<f64>>,
    /// Moment coefficient M / (0.5 rho U^2 B^2), with `cl`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cm: Option<Vec<f64>>,
    /// Oscillation frequency (Hz); estimated from the displacement spectrum when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

impl From<RecordDto> for RecordInput {
    fn from(r: RecordDto) -> Self {
        RecordInput {
            motion: r.motion,
            wind_speed: r.wind_speed,
            dt: r.dt,
            displacement: r.displacement.unwrap_or_default(),
            velocity: r.velocity,
            acceleration: r.acceleration,
            heave: r.heave,
            heave_velocity: r.heave_velocity,
            heave_acceleration: r.heave_acceleration,
            pitch: r.pitch,
            pitch_velocity: r.pitch_velocity,
            pitch_acceleration: r.pitch_acceleration,
            lift: r.lift,
            moment: r.moment,
            cl: r.cl,
            cm: r.cm,
            frequency: r.frequency,
        }
    }
}

impl From<RecordInput> for RecordDto {
    fn from(r: RecordInput) -> Self {
        RecordDto {
            motion: r.motion,
            wind_speed: r.wind_speed,
            dt: r.dt,
            displacement: (!r.displacement.is_empty()).then_some(r.displacement),
            velocity: r.velocity,
            acceleration: r.acceleration,
            heave: r.heave,
            heave_velocity: r.heave_velocity,
            heave_acceleration: r.heave_acceleration,
            pitch: r.pitch,
            pitch_velocity: r.pitch_velocity,
            pitch_acceleration: r.pitch_acceleration,
            lift: r.lift,
            moment: r.moment,
            cl: r.cl,
            cm: r.cm,
            frequency: r.frequency,
        }
    }
}

/// `int | "auto"` and `number | "auto"`.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum AutoOr<T> {
    /// A fixed value.
    Value(T),
    /// The word "auto": chosen by cross-validation.
    Word(AutoWord),
}

/// The only accepted word.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema)]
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

/// `training` of a train request; every field optional.
#[derive(Debug, Clone, Deserialize, Default, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Training)]
pub struct TrainingDto {
    /// Hidden neurons (1..=5000) or "auto".
    #[schema(value_type = Option<AutoOr<u64>>)]
    pub neurons: Option<AutoOr<usize>>,
    /// Tikhonov lambda (>= 0) or "auto".
    #[schema(value_type = Option<AutoOr<f64>>)]
    pub regularization: Option<AutoOr<f64>>,
    /// Seed of the hidden layer (default 0).
    pub seed: Option<u64>,
    /// Cross-validation folds (default 5).
    pub folds: Option<usize>,
    /// Neuron counts to try.
    pub neuron_grid: Option<Vec<usize>>,
    /// Lambdas to try.
    pub regularization_grid: Option<Vec<f64>>,
    /// Points per cycle N_tp to keep.
    pub points_per_cycle: Option<usize>,
    /// Cycles N_c to keep.
    pub cycles: Option<usize>,
    /// Cycles to skip at the start.
    pub skip_cycles: Option<usize>,
    /// Networks per motion, 1..=32 (default 2); the model predicts their mean. After a
    /// selection, member k takes each component's k-th (neurons, lambda) cell by the
    /// selection's rule (member 0 the chosen one) on its own seed, and the bands are
    /// calibrated on the ensemble; with fixed neurons and lambda, the members differ by
    /// seed alone.
    pub ensemble: Option<usize>,
    /// `superposed` (a network per motion, forces added) or `coupled` (one network on
    /// both motions); default coupled when any record is coupled, else superposed.
    #[serde(default)]
    pub form: Option<ModelForm>,
    /// What the hidden neurons compute: `plain` (default, the classic ELM) or
    /// `homogeneous` (derivatives and flutter from harmonic records more accurate,
    /// especially at small amplitudes; forces under arbitrary, non-harmonic motion much
    /// worse: see BENCHMARKS.md, "Homogeneous features").
    #[serde(default)]
    pub features: Option<HiddenFeatures>,
    /// What the selection of neurons and lambda minimises: `both` (default), `forces`
    /// or `derivatives`.
    #[serde(default)]
    pub selection_criterion: Option<SelectionCriterion>,
    /// Poles (on K = B omega / U, at most 4, each in [0.01, 100]) of lag states of each
    /// motion's displacement and velocity, z' = beta (x - z) in reduced time U t / B, given
    /// to the networks beside the instantaneous motion: a memory, for frequency-dependent
    /// aerodynamics. `[]` for none (a network of the instantaneous motion alone); default
    /// `[0.45]` for both forms (BENCHMARKS.md, "Lag-state inputs in the service").
    #[serde(default)]
    pub lag_poles: Option<Vec<f64>>,
}

impl TrainingDto {
    /// The domain options.
    pub fn options(&self) -> TrainingOptions {
        let d = TrainingOptions::default();
        TrainingOptions {
            form: self.form.map(|f| match f {
                ModelForm::Superposed => FormChoice::Superposed,
                ModelForm::Coupled => FormChoice::Coupled,
            }),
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
            ensemble: self.ensemble.unwrap_or(d.ensemble),
            features: self.features.map_or(d.features, Features::from),
            criterion: self
                .selection_criterion
                .map_or(d.criterion, Criterion::from),
            lag_poles: self.lag_poles.clone(),
            ..d
        }
    }
}

/// `POST /models/{id}/train` (JSON).
#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainRequest {
    /// The section.
    pub section: SectionDto,
    /// The records.
    pub records: Vec<RecordDto>,
    /// Options.
    #[serde(default)]
    pub training: TrainingDto,
}
