//! Training a section model: options, the networks of its form (selection, ensemble
//! members), the bands' calibration. The training arrays are in `arrays`.

use super::error::AeroError;
use super::memory::Memory;
use super::model::{Calibrations, Form, SectionModel};
use super::records::{Motion, RecordInput, RecordKind, Sampling, Section};
use crate::control::Control;
use crate::elm::ElmError;
use crate::elm::hidden::Features;
use crate::elm::probe::Criterion;
use faer::Par;
use std::time::Instant;

mod arrays;
mod networks;
mod probe;

use networks::{Shared, train_networks};

pub use arrays::{Inputs, TrainingArrays, motion_domain, training_arrays};
/// A hyper-parameter that is either chosen by cross-validation or fixed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Choice<T> {
    /// Chosen by grouped K-fold cross-validation.
    #[default]
    Auto,
    /// Fixed by the user.
    Fixed(T),
}

/// The model form to train (see [`Form`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormChoice {
    /// An ensemble per motion, forces added.
    Superposed,
    /// One ensemble on both motions.
    Coupled,
}

/// How to train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingOptions {
    /// The form; default coupled when any record is coupled, else superposed.
    pub form: Option<FormChoice>,
    /// Neurons per motion type.
    pub neurons: Choice<usize>,
    /// Tikhonov lambda.
    pub regularization: Choice<f64>,
    /// Seed of the hidden layers and folds.
    pub seed: u64,
    /// Folds of the cross-validation.
    pub folds: usize,
    /// Neuron grid (default: [`crate::elm::SelectionParams::default_for`]).
    pub neuron_grid: Option<Vec<usize>>,
    /// Lambda grid (default 1e-10..1).
    pub regularization_grid: Option<Vec<f64>>,
    /// Sampling of the records.
    pub sampling: Sampling,
    /// Networks per motion; the model predicts their mean. After a selection, member k
    /// takes each target's k-th cell by the selection's rule
    /// ([`crate::elm::select::ranked_cell`]: member 0 the chosen one) on its own seed
    /// ([`member_seed`]); with fixed hyper-parameters, the members differ by seed alone.
    pub ensemble: usize,
    /// The selection rule's equivalence tolerance (default:
    /// [`crate::elm::SelectionParams::default_for`]).
    pub tolerance: Option<f64>,
    /// What the hidden neurons compute (default: [`crate::elm::SelectionParams::default_for`]'s,
    /// plain).
    pub features: Features,
    /// What the selection minimises: the held-out forces' MSE, the held-out groups'
    /// derivatives at the reference amplitudes (`DerivativeProbe`), or both
    /// (the default: in the sampling study both beat either alone, BENCHMARKS.md).
    pub criterion: Criterion,
    /// Poles (on K) of the lag states each motion's inputs carry ([`Memory`]), empty for
    /// none; default (`None`) [`DEFAULT_LAG_POLES`].
    pub lag_poles: Option<Vec<f64>>,
}

/// The lag-state poles both forms are trained with by default: one, at K = 0.45, chosen
/// from the sampling study (two seeds of 30 samplings, 0 / 1 / 5 % noise) and the
/// non-linear plate against none, 0.2, 0.3 and the pair 0.15 / 0.45 (BENCHMARKS.md,
/// "Lag-state inputs in the service"): a memory is what a network of the instantaneous
/// motion lacks to represent frequency-dependent aerodynamics, and one pole did best in
/// the time domain, whose histories meet states the records do not hold (fewer inputs to
/// extrapolate in). The coupled form has had it since 2026-12-21: on the saturated plate
/// its onset moved from 4.4-4.7 % early to 0.5-1.0 % late, and its limit cycles at 1.08
/// x the onset to within 7 % (with the two-member default since: 0.1-1.2 % late, within
/// 9 %; BENCHMARKS.md, "The coupled form's default: one pole at
/// 0.45").
pub const DEFAULT_LAG_POLES: &[f64] = &[0.45];

/// Most rows per motion the selection sees: larger sets are thinned by a whole stride
/// for the cross-validation, and the chosen networks are then fitted on every row (at
/// the selection's lambda per row: [`crate::elm::select::member_targets`]). The
/// choice of (N_n, lambda) depends on how well the records span the motion states, not on
/// their count once each group keeps hundreds of rows, and selection costs
/// O(rows x n^2) per fold.
pub const SELECTION_ROWS: usize = 8_000;

/// Folds of the band calibration (at most one per held-out group). More than the
/// selection's five: each fold network then misses a tenth of the groups, closer to the
/// deployed model, whose bands they set (five folds made the bands ~5x the median error
/// in the sampling study); the fits are on thinned rows and cost about a tenth of the
/// selection.
pub const CALIBRATION_FOLDS: usize = 10;

/// Members of an ensemble by default: two, each on its own cell of the selection's grid
/// and its own seed. In the sampling study (noise-free) two members cut the 90th
/// percentile of the samplings' worst transfer-function error from 4.5 to 3.1 % (seed
/// 2026; four: 3.4 %, eight: 3.3 %) and from 5.0 to 3.6 % (seed 2027), and a second
/// member costs about a fifth of the default training at 48,000 rows (BENCHMARKS.md,
/// "Members over the selection's cells; the default, two"). It doubles a time-domain
/// run's cost, every member being evaluated at every step ("What the second member
/// costs a response").
pub const DEFAULT_ENSEMBLE: usize = 2;

/// Most members of an ensemble.
pub const MAX_ENSEMBLE: usize = 32;

/// The seed of ensemble member `k` (member 0 has the training seed): a golden-ratio
/// stride, so that nearby training seeds do not share members.
pub fn member_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

impl Default for TrainingOptions {
    fn default() -> Self {
        Self {
            form: None,
            neurons: Choice::Auto,
            regularization: Choice::Auto,
            seed: 0,
            folds: 5,
            neuron_grid: None,
            regularization_grid: None,
            sampling: Sampling::default(),
            ensemble: DEFAULT_ENSEMBLE,
            tolerance: None,
            features: Features::Plain,
            criterion: Criterion::Sum,
            lag_poles: None,
        }
    }
}

pub(crate) fn engine(context: String) -> impl FnOnce(ElmError) -> AeroError {
    move |source| match source {
        ElmError::Cancelled => AeroError::Cancelled,
        source => AeroError::Engine { context, source },
    }
}

/// Trains a section model from request records.
pub fn train(
    section: &Section,
    inputs: &[RecordInput],
    options: &TrainingOptions,
    control: Control<'_>,
    par: Par,
) -> Result<SectionModel, AeroError> {
    let start = Instant::now();
    section.validate("section")?;
    options.sampling.validate("training")?;
    if !(1..=MAX_ENSEMBLE).contains(&options.ensemble) {
        return Err(AeroError::invalid(
            "training/ensemble",
            format!("must be an integer in 1..={MAX_ENSEMBLE}"),
        ));
    }
    // A fixed value becomes a one-value grid of the selection: checked here, under the
    // field the request gave, not as the grid's.
    if let Choice::Fixed(n) = options.neurons {
        crate::elm::model::check_neurons("neurons", n).map_err(engine("training".into()))?;
    }
    if let Choice::Fixed(l) = options.regularization {
        crate::elm::model::check_lambda("regularization", l).map_err(engine("training".into()))?;
    }
    if inputs.is_empty() {
        return Err(AeroError::invalid("records", "must not be empty"));
    }
    let records = inputs
        .iter()
        .enumerate()
        .map(|(i, r)| r.validate(i, section))
        .collect::<Result<Vec<_>, _>>()?;
    let coupled = records.iter().position(|r| r.kind == RecordKind::Coupled);
    let form = match (options.form, coupled) {
        (Some(FormChoice::Superposed), Some(i)) => {
            return Err(AeroError::invalid(
                "training/form",
                format!(
                    "a superposed model learns from single-motion records only, and records/{i} is coupled: train the coupled form or leave the coupled records out"
                ),
            ));
        }
        (Some(f), _) => f,
        (None, Some(_)) => FormChoice::Coupled,
        (None, None) => FormChoice::Superposed,
    };
    let poles = (options.lag_poles.clone()).unwrap_or_else(|| DEFAULT_LAG_POLES.to_vec());
    let memory = Memory::new(poles)?;
    let sampling = &options.sampling;
    let heave = motion_domain(section, &records, Motion::Heave, sampling)?;
    let pitch = motion_domain(section, &records, Motion::Pitch, sampling)?;
    let fit = |inputs: Inputs, ctl: Control<'_>| {
        let arr = training_arrays(section, &records, inputs, sampling, &memory)?;
        let shared = Shared {
            width: section.width,
            domains: [&heave, &pitch],
            memory: &memory,
        };
        train_networks(&shared, inputs, &arr, options, ctl, par)
    };
    let (form, calibration) = match form {
        FormChoice::Superposed => {
            let half = |k: usize| control.mapped(0.5 * k as f64, 0.5);
            let (h, ch) = fit(
                Inputs::Single(Motion::Heave),
                control.with_progress(&half(0)),
            )?;
            let (p, cp) = fit(
                Inputs::Single(Motion::Pitch),
                control.with_progress(&half(1)),
            )?;
            let calibration = match (ch.into_iter().next(), cp.into_iter().next()) {
                (Some(heave), Some(pitch)) => Some(Calibrations { heave, pitch }),
                _ => None,
            };
            (Form::Superposed { heave: h, pitch: p }, calibration)
        }
        FormChoice::Coupled => {
            let (n, c) = fit(Inputs::Both, control)?;
            let calibration = match <[_; 2]>::try_from(c) {
                Ok([heave, pitch]) => Some(Calibrations { heave, pitch }),
                Err(_) => None,
            };
            (Form::Coupled(n), calibration)
        }
    };
    Ok(SectionModel {
        section: section.clone(),
        heave,
        pitch,
        form,
        memory,
        calibration,
        seed: options.seed,
        training_seconds: start.elapsed().as_secs_f64(),
    })
}
