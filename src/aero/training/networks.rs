//! One network's training: the selection on at most [`SELECTION_ROWS`] rows (or the
//! fixed fit), the ensemble members on every row, the bands' calibration.

use super::arrays::{Inputs, TrainingArrays};
use super::probe::DerivativeProbe;
use super::{CALIBRATION_FOLDS, Choice, SELECTION_ROWS, TrainingOptions, engine, member_seed};
use crate::aero::calibration::measure::{GroupMeasure, Level, measure_groups};
use crate::aero::calibration::{Calibration, CalibrationInput, Scored, calibrate};
use crate::aero::error::AeroError;
use crate::aero::memory::Memory;
use crate::aero::model::{MotionDomain, Networks};
use crate::aero::records::Motion;
use crate::control::Control;
use crate::elm::select::TargetGrid;
use crate::elm::{self, Dataset, FitParams, SelectionParams, SelectionReport};
use faer::Par;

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

/// What every network of one training shares.
pub(super) struct Shared<'a> {
    /// Chord B (m).
    pub width: f64,
    /// Where heave and pitch were trained.
    pub domains: [&'a MotionDomain; 2],
    /// The lag states of the inputs.
    pub memory: &'a Memory,
}

/// What a selection leaves for the rest of a network's training.
struct Selected {
    /// The report the model keeps.
    report: SelectionReport,
    /// The groups it never held out (nor does the calibration).
    train_only: Vec<usize>,
    /// The rows it saw: every row, or one per stride.
    rows: Vec<usize>,
    /// What each group's records say, shared by the probe and the calibration.
    measures: Vec<GroupMeasure>,
    /// Each member's cells, on the selection's rows ([`elm::select::ranked_cell`]).
    cells: Vec<Vec<TargetGrid>>,
}

/// A network's ensemble: the selection (on at most [`SELECTION_ROWS`] rows) or the fixed
/// fit, then the members on every row; and, after a selection, the bands' calibration of
/// each motion the network's single-motion records show.
pub(super) fn train_networks(
    shared: &Shared<'_>,
    inputs: Inputs,
    arr: &TrainingArrays,
    options: &TrainingOptions,
    ctl: Control<'_>,
    par: Par,
) -> Result<(Networks, Vec<Calibration>), AeroError> {
    let Shared {
        width: section_width,
        domains,
        memory,
    } = *shared;
    let (x, y) = (&arr.inputs, &arr.targets);
    let group_reduced_velocity = &arr.group_reduced_velocity;
    let context = match inputs {
        Inputs::Single(m) => format!("training/{}", m.name()),
        Inputs::Both => "training/coupled".to_string(),
    };
    let data =
        Dataset::new(x.as_ref(), y.as_ref(), &arr.groups).map_err(engine(context.clone()))?;
    // The motions whose single-motion records the bands are calibrated on, with the
    // column of their first feature.
    let scored: Vec<Scored<'_>> = match inputs {
        Inputs::Single(m) => vec![Scored {
            motion: m,
            column: 0,
            domain: domains[m as usize],
        }],
        Inputs::Both => Motion::ALL
            .into_iter()
            .map(|m| Scored {
                motion: m,
                column: memory.width() * m as usize,
                domain: domains[m as usize],
            })
            .filter(|s| arr.kinds.iter().any(|k| k.single() == Some(s.motion)))
            .collect(),
    };
    let (first, selection) = match (options.neurons, options.regularization) {
        (Choice::Fixed(n), Choice::Fixed(l)) => {
            let p = FitParams {
                neurons: n,
                regularization: l,
                seed: options.seed,
                features: options.features,
            };
            let fit = elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par);
            (Some(fit.map_err(engine(context.clone()))?), None)
        }
        (n, l) => {
            let stride = x.nrows().div_ceil(SELECTION_ROWS);
            let thin: Vec<usize> = (0..x.nrows()).step_by(stride).collect();
            let (xs, ys, gs) = data.take_rows(&thin);
            let mut p = SelectionParams::default_for(xs.nrows(), options.seed);
            let train_only = edge_groups(group_reduced_velocity);
            let held = group_reduced_velocity.len() - train_only.len();
            p.folds = options.folds.min(held.max(2));
            p.train_only = train_only;
            p.tolerance = options.tolerance.unwrap_or(p.tolerance);
            p.features = options.features;
            p.criterion = options.criterion;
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
            let (kinds, records) = (&arr.kinds, &arr.records);
            let vr = group_reduced_velocity;
            let measures = measure_groups(&data, (kinds, records), vr, &scored, &Level::ALL);
            let reference: Vec<&GroupMeasure> = (measures.iter())
                .filter(|m| m.level == Level::Reference)
                .collect();
            let columns = data.inputs().ncols();
            let probe = DerivativeProbe::new(&reference, &scored, vr, columns, memory);
            let (elm, report) = elm::select_with(&sel, &p, Some(&probe), ctl, par)
                .map_err(engine(context.clone()))?;
            let cells = (0..options.ensemble)
                .map(|k| elm::select::ranked_cell(&report, k))
                .collect();
            let selected = Selected {
                report,
                train_only: p.train_only,
                rows: thin,
                measures,
                cells,
            };
            ((stride == 1).then_some(elm), Some(selected))
        }
    };
    // Member 0 has the training seed: the selection's own network when it saw every row.
    let mut members = Vec::with_capacity(options.ensemble);
    members.extend(first);
    for k in members.len()..options.ensemble {
        let member = match &selection {
            Some(sel) => {
                // Thinned: the selection saw a subset; a member on every row takes its
                // cell's regularisation per row.
                let targets = elm::select::member_targets(&sel.cells[k], sel.rows.len(), x.nrows());
                elm::select::refit_member(&data, choices(&targets, k, options), ctl, par)
            }
            None => {
                let fit = &members[0].fits[0];
                let p = FitParams {
                    neurons: fit.neurons,
                    regularization: fit.regularization,
                    seed: member_seed(options.seed, k),
                    features: options.features,
                };
                elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par)
            }
        };
        members.push(member.map_err(engine(context.clone()))?);
    }
    let calibration = match &selection {
        // A coupled network's bands need single-motion records of both motions.
        Some(sel) if inputs != Inputs::Both || scored.len() == 2 => calibrate(
            &CalibrationInput {
                data: &data,
                measures: &sel.measures,
                width: section_width,
                group_reduced_velocity,
                train_only: &sel.train_only,
                folds: CALIBRATION_FOLDS.min(group_reduced_velocity.len() - sel.train_only.len()),
                members: &(sel.cells.iter().enumerate())
                    .map(|(k, cells)| choices(cells, k, options))
                    .collect::<Vec<_>>(),
                scored: &scored,
                rows: &sel.rows,
                memory,
                deployed: &members,
                row_motion: &arr.kinds.iter().map(|k| k.single()).collect::<Vec<_>>(),
                row_record: &arr.records,
            },
            ctl,
            par,
        )
        .map_err(engine(format!("{context} (band calibration)")))?,
        _ => Vec::new(),
    };
    let (feature_min, feature_max) = arr.feature_bounds();
    let networks = Networks {
        members,
        selection: selection.map(|s| s.report),
        rows: x.nrows(),
        feature_min,
        feature_max,
    };
    Ok((networks, calibration))
}

/// Ensemble member `k`'s choices: `cells` on the member's seed.
fn choices<'a>(
    cells: &'a [TargetGrid],
    k: usize,
    options: &TrainingOptions,
) -> elm::select::Choices<'a> {
    elm::select::Choices {
        targets: cells,
        seed: member_seed(options.seed, k),
        features: options.features,
    }
}
