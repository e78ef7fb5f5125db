//! Grouped K-fold selection of the neuron count and lambda, per target.
//!
//! Folds hold out whole groups (forced-oscillation records): rows of one harmonic record
//! are near-duplicates, so row-wise folds reward fitting noise.
//!
//! Cost. One streaming QR of [H_Nmax | Y] per fold (together: one QR of all rows). The
//! training factor of fold k, R_{-k}, is the QR of the other folds' stacked R factors,
//! built from prefix and suffix products (3K - 4 small 2w x w QRs instead of K(K - 1)).
//! For every count n the leading n x n block of R_{-k} is the R of H's first n columns
//! and its SVD gives the whole lambda sweep; the validation error comes from the held-out
//! fold's own factor: ||H_k b - y_k||^2 = `||R_k[:n,:n] b - c_k[:n]||^2` + sum_{i>=n} R_k[i, y]^2,
//! the second term read off the factor without subtracting large squares. The final
//! model reuses the full-data factor (the last prefix), so it costs one more SVD.
//!
//! A probe ([`super::probe`], [`select_with`]) is read from the same factors: its
//! activations times the fold's V and filtered U^T c give every cell's predictions at the
//! probe's inputs, one (probe rows x n) product per fold and count.
//!
//! Scaling is fitted once on all rows and shared by the folds (a fold-wise scaling would
//! change H per fold and forfeit the shared factorisations); the leak is two moments per
//! column.

use super::data::Dataset;
use super::error::ElmError;
use super::factor::{QrAccumulator, combine_r};
use super::hidden::HiddenLayer;
use super::model::{Elm, Prepared};
use super::probe::{Criterion, Probe};
use super::random::shuffle;
use crate::control::Control;
use faer::{Mat, Par};

mod folds;
mod params;
mod ranked;
mod refit;

use folds::{FoldFactors, fold_errors, probed};
pub use params::{DEFAULT_NEURONS, SelectionParams, default_regularization_grid};
pub use ranked::ranked_cell;
use refit::refit;
pub use refit::{Choices, FoldRows, fold_members, member_targets, refit_member};

/// The grid of one target: validation MSE of the standardised target (a fraction of its
/// variance), mean and standard deviation over folds, `[neuron][lambda]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetGrid {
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
    /// Mean probe score over the probed folds, `[neuron][lambda]` (none without a probe).
    pub probe_score: Option<Vec<Vec<f64>>>,
}

/// Everything a selection measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectionReport {
    /// Neuron counts tried.
    pub neuron_grid: Vec<usize>,
    /// Lambdas tried.
    pub regularization_grid: Vec<f64>,
    /// Folds.
    pub folds: usize,
    /// Equivalence tolerance used by the rule.
    pub tolerance: f64,
    /// What decided ([`Criterion::Mse`] when no probe scored the cells).
    pub criterion: Criterion,
    /// Per target.
    pub targets: Vec<TargetGrid>,
}

/// Assigns groups to `folds` folds: a seeded shuffle of the distinct groups, then each
/// to the fold with the fewest rows so far (ties: lowest index). Returns each row's fold;
/// rows of `train_only` groups get `folds` (no fold: they always train).
pub fn assign_folds(
    groups: &[usize],
    folds: usize,
    seed: u64,
    train_only: &[usize],
) -> Result<Vec<usize>, ElmError> {
    let mut ids: Vec<usize> = groups.to_vec();
    ids.sort_unstable();
    ids.dedup();
    let held = ids.iter().filter(|g| !train_only.contains(g)).count();
    if held < folds {
        return Err(ElmError::TooFewGroups {
            folds,
            groups: held,
        });
    }
    let mut sizes = vec![0usize; ids.len()];
    for g in groups {
        sizes[ids.binary_search(g).expect("id present")] += 1;
    }
    let mut order: Vec<usize> = (0..ids.len()).collect();
    shuffle(&mut order, seed);
    order.retain(|&gi| !train_only.contains(&ids[gi]));
    let mut fold_of_group = vec![folds; ids.len()];
    let mut load = vec![0usize; folds];
    for gi in order {
        let f = (0..folds)
            .min_by_key(|&f| (load[f], f))
            .expect("folds >= 2");
        fold_of_group[gi] = f;
        load[f] += sizes[gi];
    }
    Ok(groups
        .iter()
        .map(|g| fold_of_group[ids.binary_search(g).expect("id present")])
        .collect())
}

/// Selects neurons and lambda per target by grouped K-fold cross-validation and returns
/// the model refitted on all rows with each target's choice, and the report.
pub fn select(
    data: &Dataset<'_>,
    params: &SelectionParams,
    control: Control<'_>,
    par: Par,
) -> Result<(Elm, SelectionReport), ElmError> {
    select_with(data, params, None, control, par)
}

/// [`select`] with a second judge of the cells, `probe` (see [`super::probe`]), weighed
/// as `params.criterion` says.
pub fn select_with(
    data: &Dataset<'_>,
    params: &SelectionParams,
    probe: Option<&dyn Probe>,
    control: Control<'_>,
    par: Par,
) -> Result<(Elm, SelectionReport), ElmError> {
    let p = params.validated()?;
    if data.groups().is_empty() {
        return Err(ElmError::Empty {
            what: "group ids (selection holds out whole groups)",
        });
    }
    let fold_of_row = assign_folds(data.groups(), p.folds, p.seed, &p.train_only)?;
    let prep = Prepared::new(data, p.features);
    let (k_folds, t) = (p.folds, prep.targets());
    let n_max = *p.neuron_grid.last().expect("non-empty");
    let layer = HiddenLayer::random(prep.x.ncols(), n_max, p.seed, p.features);
    let rows_of: Vec<Vec<usize>> = (0..k_folds)
        .map(|k| (0..data.rows()).filter(|&r| fold_of_row[r] == k).collect())
        .collect();
    let total_rows = data.rows();

    let always: Vec<usize> = (0..data.rows())
        .filter(|&r| fold_of_row[r] == k_folds)
        .collect();

    // Progress budget: fold factors 45%, combinations 10%, sweeps 40%, final 5%.
    // The train-only rows start the prefix, so every training factor and the full one
    // contain them.
    let mut prefix: Option<Mat<f64>> = match always.is_empty() {
        true => None,
        false => Some(prep.summary::<QrAccumulator>(&layer, n_max, &always, control, par)?),
    };
    let mut fold_r: Vec<Option<Mat<f64>>> = Vec::with_capacity(k_folds);
    for (k, rows) in rows_of.iter().enumerate() {
        fold_r.push(Some(
            prep.summary::<QrAccumulator>(&layer, n_max, rows, control, par)?,
        ));
        control.report(0.45 * (k + 1) as f64 / k_folds as f64);
    }
    // suffix[k] = R of folds k..K; kept only while needed.
    let mut suffix: Vec<Option<Mat<f64>>> = vec![None; k_folds];
    suffix[k_folds - 1] = fold_r[k_folds - 1].clone();
    for k in (1..k_folds - 1).rev() {
        control.checkpoint().map_err(|_| ElmError::Cancelled)?;
        let s = combine_r(
            fold_r[k].as_ref().expect("present").as_ref(),
            suffix[k + 1].as_ref().expect("present").as_ref(),
            par,
        );
        suffix[k] = Some(s);
    }
    control.report(0.5);

    let (nn, nl) = (p.neuron_grid.len(), p.regularization_grid.len());
    // mse[target][neuron][lambda][fold]
    let mut mse = vec![vec![vec![vec![0.0; k_folds]; nl]; nn]; t];
    // scores[target][neuron][lambda]: the probe's scores over the probed folds.
    let mut scores = vec![vec![vec![Vec::new(); nl]; nn]; t];
    for k in 0..k_folds {
        let held = held_groups(data.groups(), &rows_of[k]);
        let probe_layer = probe
            .map(|pr| probed(&prep, &layer, n_max, pr.inputs(&held), par))
            .filter(|h| h.nrows() > 0);
        let rk = fold_r[k].take().expect("present");
        let train = match (&prefix, suffix.get_mut(k + 1).and_then(Option::take)) {
            (Some(pre), Some(suf)) => combine_r(pre.as_ref(), suf.as_ref(), par),
            (Some(pre), None) => pre.clone(),
            (None, Some(suf)) => suf,
            (None, None) => unreachable!("K >= 2"),
        };
        let train_rows = total_rows - rows_of[k].len();
        for (ni, &n) in p.neuron_grid.iter().enumerate() {
            control.checkpoint().map_err(|_| ElmError::Cancelled)?;
            let (cells, probe_pred) = fold_errors(
                FoldFactors {
                    train: train.as_ref(),
                    held: rk.as_ref(),
                    probe: probe_layer.as_ref().map(|h| h.as_ref()),
                },
                n,
                n_max,
                t,
                train_rows,
                &p.regularization_grid,
                par,
            )?;
            for (j, per_lambda) in cells.into_iter().enumerate() {
                for (li, e) in per_lambda.into_iter().enumerate() {
                    mse[j][ni][li][k] = e / rows_of[k].len() as f64;
                }
            }
            if let (Some(pr), Some(pred)) = (probe, probe_pred) {
                for (j, per_target) in scores.iter_mut().enumerate() {
                    for (li, cell) in per_target[ni].iter_mut().enumerate() {
                        let col = pred.col(j * nl + li);
                        let raw: Vec<f64> = col
                            .iter()
                            .map(|&z| prep.target_scaling.invert(j, z))
                            .collect();
                        cell.extend(pr.score(&held, j, &raw));
                    }
                }
            }
            let done = (k * nn + ni + 1) as f64 / (k_folds * nn) as f64;
            control.report(0.5 + 0.45 * done);
        }
        prefix = Some(match prefix.take() {
            Some(pre) => combine_r(pre.as_ref(), rk.as_ref(), par),
            None => rk,
        });
    }
    let full = prefix.expect("K >= 2");

    let targets: Vec<TargetGrid> = mse
        .iter()
        .zip(&scores)
        .map(|(cells, s)| choose(cells, s, &p))
        .collect();
    let elm = refit(
        &prep,
        &layer,
        full.as_ref(),
        n_max,
        total_rows,
        &targets,
        par,
    )?;
    control.report(1.0);
    Ok((
        elm,
        SelectionReport {
            neuron_grid: p.neuron_grid.clone(),
            regularization_grid: p.regularization_grid.clone(),
            folds: k_folds,
            tolerance: p.tolerance,
            criterion: match targets.iter().all(|g| g.probe_score.is_some()) {
                true => p.criterion,
                false => Criterion::Mse,
            },
            targets,
        },
    ))
}

/// The distinct groups of `rows`, sorted.
pub fn held_groups(groups: &[usize], rows: &[usize]) -> Vec<usize> {
    let mut held: Vec<usize> = rows.iter().map(|&r| groups[r]).collect();
    held.sort_unstable();
    held.dedup();
    held
}

/// Applies the rule to one target's `[neuron][lambda][fold]` errors and probe scores
/// (`[neuron][lambda][probed fold]`, empty without a probe).
fn choose(cells: &[Vec<Vec<f64>>], scores: &[Vec<Vec<f64>>], p: &SelectionParams) -> TargetGrid {
    let stats = |v: &Vec<f64>| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64;
        (m, var.sqrt())
    };
    let mean_mse: Vec<Vec<f64>> = cells
        .iter()
        .map(|r| r.iter().map(|v| stats(v).0).collect())
        .collect();
    let std_mse: Vec<Vec<f64>> = cells
        .iter()
        .map(|r| r.iter().map(|v| stats(v).1).collect())
        .collect();
    // A probe judges only when it scored every cell (some fold had something to judge).
    let probed = scores.iter().flatten().all(|v| !v.is_empty());
    let probe_score: Option<Vec<Vec<f64>>> = (probed && !scores.is_empty()).then(|| {
        scores
            .iter()
            .map(|r| r.iter().map(|v| stats(v).0).collect())
            .collect()
    });
    let criterion = p.criterion.combine(&mean_mse, probe_score.as_deref());
    let best = criterion
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let limit = best * (1.0 + p.tolerance);
    // Smallest neuron count with an equivalent cell; within it, the lowest criterion.
    let (ni, li) = criterion
        .iter()
        .enumerate()
        .find_map(|(ni, row)| {
            row.iter()
                .enumerate()
                .filter(|(_, m)| **m <= limit)
                .min_by(|a, b| a.1.total_cmp(b.1))
                .map(|(li, _)| (ni, li))
        })
        .unwrap_or((0, 0));
    TargetGrid {
        validation_mse: mean_mse[ni][li],
        neurons: p.neuron_grid[ni],
        regularization: p.regularization_grid[li],
        mean_mse,
        std_mse,
        probe_score,
    }
}

#[cfg(test)]
#[path = "select_tests.rs"]
mod tests;
