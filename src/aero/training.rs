//! Training a section model: options, the training arrays of each motion, selection,
//! ensemble members.

use super::calibration::{CalibrationInput, calibrate};
use super::error::AeroError;
use super::model::{MotionDomain, MotionModel, SectionModel};
use super::records::{Motion, Record, RecordInput, Sampling, Section};
use crate::control::Control;
use crate::elm::{self, Dataset, ElmError, FitParams, SelectionParams};
use faer::{Mat, Par};
use std::time::Instant;
/// A hyper-parameter that is either chosen by cross-validation or fixed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Choice<T> {
    /// Chosen by grouped K-fold cross-validation.
    #[default]
    Auto,
    /// Fixed by the user.
    Fixed(T),
}

/// How to train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingOptions {
    /// Neurons per motion type.
    pub neurons: Choice<usize>,
    /// Tikhonov lambda.
    pub regularization: Choice<f64>,
    /// Seed of the hidden layers and folds.
    pub seed: u64,
    /// Folds of the cross-validation.
    pub folds: usize,
    /// Neuron grid (default: [`SelectionParams::default_for`]).
    pub neuron_grid: Option<Vec<usize>>,
    /// Lambda grid (default 1e-10..1).
    pub regularization_grid: Option<Vec<f64>>,
    /// Sampling of the records.
    pub sampling: Sampling,
    /// Networks per motion that differ by seed (same hyper-parameters); the model
    /// predicts their mean.
    pub ensemble: usize,
    /// The selection rule's equivalence tolerance (default: [`SelectionParams::default_for`]).
    pub tolerance: Option<f64>,
}

/// Most rows per motion the selection sees: larger sets are thinned by a whole stride
/// for the cross-validation, and the chosen networks are then fitted on every row. The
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
            neurons: Choice::Auto,
            regularization: Choice::Auto,
            seed: 0,
            folds: 5,
            neuron_grid: None,
            regularization_grid: None,
            sampling: Sampling::default(),
            ensemble: 1,
            tolerance: None,
        }
    }
}

/// The training arrays of one motion type.
pub struct TrainingArrays {
    /// Features, rows x 3.
    pub inputs: Mat<f64>,
    /// Targets, rows x 2: C_L, C_M.
    pub targets: Mat<f64>,
    /// Cross-validation group of each row.
    pub groups: Vec<usize>,
    /// The reduced velocity of each group.
    pub group_reduced_velocity: Vec<f64>,
    /// The domain the rows span.
    pub domain: MotionDomain,
}

/// Applies sampling to validated records and returns the training arrays of one motion.
pub fn training_arrays(
    section: &Section,
    records: &[Record],
    motion: Motion,
    sampling: &Sampling,
) -> Result<TrainingArrays, AeroError> {
    let b = section.width;
    let mut feats: Vec<[f64; 3]> = Vec::new();
    let mut targets: Vec<[f64; 2]> = Vec::new();
    let mut groups = Vec::new();
    let (mut vr, mut amp) = (
        [f64::INFINITY, f64::NEG_INFINITY],
        [f64::INFINITY, f64::NEG_INFINITY],
    );
    let (mut fmin, mut fmax) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let (mut u_sum, mut count) = (0.0, 0usize);
    // Cross-validation groups: records at the same reduced velocity (to 0.5%) form one
    // group. For a linear section they are scaled copies of each other, so holding out
    // one while training on its twin would measure amplitude interpolation only and
    // reward fitting noise between frequencies.
    let mut group_vr: Vec<f64> = Vec::new();
    for (index, r) in records
        .iter()
        .enumerate()
        .filter(|(_, r)| r.motion == motion)
    {
        let keep = sampling.indices(r, index)?;
        let v = r.wind_speed / (r.frequency * b);
        let group = match group_vr.iter().position(|g| (g - v).abs() <= 5e-3 * v) {
            Some(g) => g,
            None => {
                group_vr.push(v);
                group_vr.len() - 1
            }
        };
        let a = keep
            .iter()
            .map(|&i| r.displacement[i].abs())
            .fold(0.0, f64::max);
        vr = [vr[0].min(v), vr[1].max(v)];
        amp = [amp[0].min(a), amp[1].max(a)];
        u_sum += r.wind_speed;
        count += 1;
        for i in keep {
            let f = motion.features(
                b,
                r.wind_speed,
                r.displacement[i],
                r.velocity[i],
                r.acceleration[i],
            );
            for d in 0..3 {
                fmin[d] = fmin[d].min(f[d]);
                fmax[d] = fmax[d].max(f[d]);
            }
            feats.push(f);
            targets.push([r.cl[i], r.cm[i]]);
            groups.push(group);
        }
    }
    if count == 0 {
        return Err(AeroError::invalid(
            "records",
            format!(
                "no {} records: a section model needs both heave and pitch records",
                motion.name()
            ),
        ));
    }
    let nd = |a: f64| if motion == Motion::Heave { a / b } else { a };
    let x = Mat::from_fn(feats.len(), 3, |i, d| feats[i][d]);
    let y = Mat::from_fn(targets.len(), 2, |i, j| targets[i][j]);
    let domain = MotionDomain {
        reduced_velocity: vr,
        amplitude: amp,
        amplitude_nondimensional: [nd(amp[0]), nd(amp[1])],
        feature_min: fmin,
        feature_max: fmax,
        mean_wind_speed: u_sum / count as f64,
    };
    Ok(TrainingArrays {
        inputs: x,
        targets: y,
        groups,
        group_reduced_velocity: group_vr,
        domain,
    })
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
    if inputs.is_empty() {
        return Err(AeroError::invalid("records", "must not be empty"));
    }
    let records = inputs
        .iter()
        .enumerate()
        .map(|(i, r)| r.validate(i, section))
        .collect::<Result<Vec<_>, _>>()?;
    let arrays = Motion::ALL
        .into_iter()
        .map(|motion| training_arrays(section, &records, motion, &options.sampling))
        .collect::<Result<Vec<_>, _>>()?;
    let mut models = Vec::with_capacity(2);
    for (m, (motion, arr)) in Motion::ALL.into_iter().zip(arrays).enumerate() {
        let sub = control.mapped(0.5 * m as f64, 0.5);
        models.push(train_motion(
            section.width,
            motion,
            arr,
            options,
            control.with_progress(&sub),
            par,
        )?);
    }
    let pitch = models.pop().expect("two motions");
    let heave = models.pop().expect("two motions");
    Ok(SectionModel {
        section: section.clone(),
        heave,
        pitch,
        seed: options.seed,
        training_seconds: start.elapsed().as_secs_f64(),
    })
}

/// The lowest and the highest reduced velocity's groups: never held out when at least
/// two groups remain between them (see [`SelectionParams::train_only`]).
fn edge_groups(group_vr: &[f64]) -> Vec<usize> {
    let order = |a: &usize, b: &usize| group_vr[*a].total_cmp(&group_vr[*b]);
    match (
        (0..group_vr.len()).min_by(order),
        (0..group_vr.len()).max_by(order),
    ) {
        (Some(lo), Some(hi)) if group_vr.len() >= 4 => vec![lo, hi],
        _ => Vec::new(),
    }
}

/// One motion's networks: the selection (on at most [`SELECTION_ROWS`] rows) or the
/// fixed fit, then the ensemble's members on every row.
fn train_motion(
    section_width: f64,
    motion: Motion,
    arr: TrainingArrays,
    options: &TrainingOptions,
    ctl: Control<'_>,
    par: Par,
) -> Result<MotionModel, AeroError> {
    let TrainingArrays {
        inputs: x,
        targets: y,
        groups,
        group_reduced_velocity,
        domain,
    } = arr;
    let context = format!("training/{}", motion.name());
    let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).map_err(engine(context.clone()))?;
    let (first, selection) = match (options.neurons, options.regularization) {
        (Choice::Fixed(n), Choice::Fixed(l)) => {
            let p = FitParams {
                neurons: n,
                regularization: l,
                seed: options.seed,
            };
            let fit = elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par);
            (Some(fit.map_err(engine(context.clone()))?), None)
        }
        (n, l) => {
            let stride = x.nrows().div_ceil(SELECTION_ROWS);
            let thin: Vec<usize> = (0..x.nrows()).step_by(stride).collect();
            let (xs, ys, gs) = data.take_rows(&thin);
            let mut p = SelectionParams::default_for(xs.nrows(), options.seed);
            let train_only = edge_groups(&group_reduced_velocity);
            let held = group_reduced_velocity.len() - train_only.len();
            p.folds = options.folds.min(held.max(2));
            p.train_only = train_only;
            p.tolerance = options.tolerance.unwrap_or(p.tolerance);
            p.neuron_grid = match n {
                Choice::Fixed(n) => vec![n],
                Choice::Auto => options.neuron_grid.clone().unwrap_or(p.neuron_grid),
            };
            p.regularization_grid = match l {
                Choice::Fixed(l) => vec![l],
                Choice::Auto => options
                    .regularization_grid
                    .clone()
                    .unwrap_or(p.regularization_grid),
            };
            let sel =
                Dataset::new(xs.as_ref(), ys.as_ref(), &gs).map_err(engine(context.clone()))?;
            let (elm, report) = elm::select(&sel, &p, ctl, par).map_err(engine(context.clone()))?;
            // Thinned: the selection's own refit saw a subset; every member is refitted.
            ((stride == 1).then_some(elm), Some((report, p)))
        }
    };
    let calibration = match &selection {
        Some((report, p)) => Some(
            calibrate(
                &CalibrationInput {
                    data: &data,
                    group_reduced_velocity: &group_reduced_velocity,
                    train_only: &p.train_only,
                    folds: CALIBRATION_FOLDS.min(group_reduced_velocity.len() - p.train_only.len()),
                    seed: options.seed,
                    targets: &report.targets,
                    width: section_width,
                    motion,
                    domain: &domain,
                    max_rows: SELECTION_ROWS,
                },
                ctl,
                par,
            )
            .map_err(engine(format!("{context} (band calibration)")))?,
        ),
        None => None,
    };
    let selection = selection.map(|(report, _)| report);
    // Member 0 has the training seed: the selection's own network when it saw every row.
    let mut members = Vec::with_capacity(options.ensemble);
    members.extend(first);
    for k in members.len()..options.ensemble {
        let seed = member_seed(options.seed, k);
        let member = match &selection {
            Some(report) => elm::select::refit_member(&data, &report.targets, seed, ctl, par),
            None => {
                let fit = &members[0].fits[0];
                let p = FitParams {
                    neurons: fit.neurons,
                    regularization: fit.regularization,
                    seed,
                };
                elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par)
            }
        };
        members.push(member.map_err(engine(context.clone()))?);
    }
    Ok(MotionModel {
        members,
        domain,
        selection,
        calibration,
        rows: x.nrows(),
    })
}
