//! Networks with a selection's choices (each target's neurons and lambda): the final
//! model from the selection's full-data factor, an ensemble member (its own cells and
//! seed) on every row, and the band calibration's fold networks.
//!
//! A member and the fold networks take the Gram path where every target's lambda is
//! [`gram_is_safe`] for its count and the rows: it costs half the QR's flops and, for the
//! folds, one accumulation serves them all. Fold k's Gram is all the rows' minus the
//! held-out fold's (entries of H lie in (0, 1), so the difference keeps at least the
//! training share's magnitude and loses no more than a direct sum's rounding); with K
//! folds that is two accumulations of the rows instead of K QRs of (K - 1) / K of them
//! (at 8,000 rows and 1,000 neurons, 10 folds: 14-18 s -> 1.0-1.1 s, BENCHMARKS.md).
//! Elsewhere the QR path, stable for every lambda.

use super::TargetGrid;
use crate::control::Control;
use crate::elm::data::Dataset;
use crate::elm::error::ElmError;
use crate::elm::factor::{GramAccumulator, QrAccumulator, Svd, gram_is_safe, gram_solve};
use crate::elm::hidden::{Features, HiddenLayer};
use crate::elm::model::{Elm, Prepared, SolvePath, TargetFit};
use faer::{MatRef, Par};

/// A selection's choices on one hidden layer: what a network refitted with them needs.
#[derive(Debug, Clone, Copy)]
pub struct Choices<'a> {
    /// Each target's neurons and lambda.
    pub targets: &'a [TargetGrid],
    /// Seed of the hidden layer.
    pub seed: u64,
    /// The hidden layer's features.
    pub features: Features,
}

impl Choices<'_> {
    fn layer(&self, inputs: usize) -> HiddenLayer {
        HiddenLayer::random(inputs, widest(self.targets), self.seed, self.features)
    }
}

/// The folds a calibration's networks leave out: `rows` (the rows used, a thinned set or
/// all), the fold of every row of the data set (`fold_of_row[r]`; rows of no fold,
/// `>= folds`, train every fold) and their count.
#[derive(Debug, Clone, Copy)]
pub struct FoldRows<'a> {
    /// The rows used.
    pub rows: &'a [usize],
    /// The fold of every row of the data set.
    pub fold_of_row: &'a [usize],
    /// Number of folds.
    pub folds: usize,
}

/// Another network with a selection's `choices`, fitted on every row: an ensemble
/// member.
pub fn refit_member(
    data: &Dataset<'_>,
    choices: Choices<'_>,
    control: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    let prep = Prepared::new(data, choices.features);
    let layer = choices.layer(prep.x.ncols());
    let rows: Vec<usize> = (0..data.rows()).collect();
    fit_rows(&prep, &layer, &rows, choices.targets, control, par)
}

/// A selection's choices for a network fitted on `rows` rows when the selection fitted
/// its own on `selection_rows`: each lambda times sqrt(rows / selection_rows). H^T H grows
/// with the rows and lambda^2 I does not, so this keeps the filter's weight per row, the
/// regularisation the selection scored; unscaled, a member on every row of a selection
/// thinned by a stride s is regularised sqrt(s) less than any network the selection saw.
pub fn member_targets(
    targets: &[TargetGrid],
    selection_rows: usize,
    rows: usize,
) -> Vec<TargetGrid> {
    let scale = (rows as f64 / selection_rows.max(1) as f64).sqrt();
    (targets.iter())
        .map(|g| TargetGrid {
            regularization: g.regularization * scale,
            ..g.clone()
        })
        .collect()
}

/// One network per fold with a selection's `choices`, all on the one hidden layer: fold
/// k's is fitted on the used rows outside fold k and handed to `each(k, ..)`, in fold
/// order, so that only one is held at a time. The scaling is that of all rows.
pub fn fold_members(
    data: &Dataset<'_>,
    split: FoldRows<'_>,
    choices: Choices<'_>,
    control: Control<'_>,
    par: Par,
    mut each: impl FnMut(usize, Elm) -> Result<(), ElmError>,
) -> Result<(), ElmError> {
    let FoldRows {
        rows,
        fold_of_row,
        folds,
    } = split;
    let targets = choices.targets;
    let prep = Prepared::new(data, choices.features);
    let n_max = widest(targets);
    let layer = choices.layer(prep.x.ncols());
    let held: Vec<Vec<usize>> = (0..folds)
        .map(|k| {
            rows.iter()
                .copied()
                .filter(|&r| fold_of_row[r] == k)
                .collect()
        })
        .collect();
    // Safety at all rows: the difference carries the rounding of the whole sum.
    let all = match all_gram_safe(targets, rows.len()) {
        true => Some(prep.summary::<GramAccumulator>(&layer, n_max, rows, control, par)?),
        false => None,
    };
    for (k, held_k) in held.iter().enumerate() {
        let from_gram = match &all {
            Some(all) => {
                let mut g = prep.summary::<GramAccumulator>(&layer, n_max, held_k, control, par)?;
                for j in 0..g.ncols() {
                    for i in j..g.nrows() {
                        g[(i, j)] = all[(i, j)] - g[(i, j)];
                    }
                }
                gram_refit(&prep, &layer, g.as_ref(), n_max, targets, par)
            }
            None => None,
        };
        let elm = match from_gram {
            Some(elm) => elm,
            None => {
                let train_rows: Vec<usize> = (rows.iter().copied())
                    .filter(|&r| fold_of_row[r] != k)
                    .collect();
                qr_fit_rows(&prep, &layer, &train_rows, targets, control, par)?
            }
        };
        each(k, elm)?;
    }
    Ok(())
}

/// The largest count the targets chose.
fn widest(targets: &[TargetGrid]) -> usize {
    targets.iter().map(|g| g.neurons).max().unwrap_or(1)
}

fn all_gram_safe(targets: &[TargetGrid], rows: usize) -> bool {
    (targets.iter()).all(|g| gram_is_safe(rows, g.neurons, g.regularization))
}

/// The network on the listed rows of `prep`: Gram where every target is safe, else QR.
fn fit_rows(
    prep: &Prepared,
    layer: &HiddenLayer,
    rows: &[usize],
    targets: &[TargetGrid],
    control: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    let n_max = widest(targets);
    if all_gram_safe(targets, rows.len()) {
        let g = prep.summary::<GramAccumulator>(layer, n_max, rows, control, par)?;
        if let Some(elm) = gram_refit(prep, layer, g.as_ref(), n_max, targets, par) {
            return Ok(elm);
        }
    }
    qr_fit_rows(prep, layer, rows, targets, control, par)
}

/// The network on the listed rows of `prep` by the QR path.
fn qr_fit_rows(
    prep: &Prepared,
    layer: &HiddenLayer,
    rows: &[usize],
    targets: &[TargetGrid],
    control: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    let n_max = widest(targets);
    let r = prep.summary::<QrAccumulator>(layer, n_max, rows, control, par)?;
    refit(prep, layer, r.as_ref(), n_max, rows.len(), targets, par)
}

/// The network from the Gram matrix of [H_{n_max} | Y] (lower triangle): one Cholesky
/// solve per target. None when rounding made a system indefinite (only at the edge of
/// the safe region; the caller then takes the QR path).
fn gram_refit(
    prep: &Prepared,
    layer: &HiddenLayer,
    g: MatRef<'_, f64>,
    n_max: usize,
    targets: &[TargetGrid],
    par: Par,
) -> Option<Elm> {
    let solve = |j: usize, n: usize, lambda: f64| {
        // Lower triangle: row n_max + j, columns ..n hold y_j^T H.
        let b = g.submatrix(n_max + j, 0, 1, n).transpose().to_owned();
        let beta = gram_solve(g.submatrix(0, 0, n, n), b.as_ref(), lambda, par)?;
        Ok((
            (0..n).map(|i| beta[(i, 0)]).collect(),
            SolvePath::Gram,
            None,
        ))
    };
    assemble(prep, layer, targets, solve).ok()
}

/// The final model from an R factor of [H_{n_max} | Y] over `rows` rows: one SVD per
/// distinct chosen count.
pub(super) fn refit(
    prep: &Prepared,
    layer: &HiddenLayer,
    r: MatRef<'_, f64>,
    n_max: usize,
    rows: usize,
    targets: &[TargetGrid],
    par: Par,
) -> Result<Elm, ElmError> {
    let mut cache: Option<(usize, Svd)> = None;
    let solve = |j: usize, n: usize, lambda: f64| {
        if cache.as_ref().is_none_or(|(cn, _)| *cn != n) {
            cache = Some((n, Svd::of(r.submatrix(0, 0, n, n), rows, par)?));
        }
        let svd = &cache.as_ref().expect("just set").1;
        let c: Vec<f64> = (0..n).map(|i| r[(i, n_max + j)]).collect();
        Ok((svd.solve(&c, lambda), SolvePath::Qr, Some(svd.rank())))
    };
    assemble(prep, layer, targets, solve)
}

/// One target's weights, solve path and rank.
type Solved = (Vec<f64>, SolvePath, Option<usize>);

/// An [`Elm`] from each target's weights, solved by `solve(target, neurons, lambda)` in
/// increasing order of the targets' counts (so an SVD serves every target of one count).
fn assemble(
    prep: &Prepared,
    layer: &HiddenLayer,
    targets: &[TargetGrid],
    mut solve: impl FnMut(usize, usize, f64) -> Result<Solved, ElmError>,
) -> Result<Elm, ElmError> {
    let t = targets.len();
    let n_used = widest(targets);
    let mut beta = vec![0.0; n_used * t];
    let mut order: Vec<usize> = (0..t).collect();
    order.sort_by_key(|&j| targets[j].neurons);
    let mut slots = vec![None; t];
    for j in order {
        let (n, lambda) = (targets[j].neurons, targets[j].regularization);
        let (b, path, rank) = solve(j, n, lambda)?;
        beta[j * n_used..j * n_used + n].copy_from_slice(&b);
        slots[j] = Some(TargetFit {
            neurons: n,
            regularization: lambda,
            path,
            rank,
        });
    }
    Ok(Elm {
        input_scaling: prep.input_scaling.clone(),
        target_scaling: prep.target_scaling.clone(),
        hidden: layer.truncated(n_used),
        beta,
        fits: slots
            .into_iter()
            .map(|s| s.expect("every target fitted"))
            .collect(),
    })
}

#[cfg(test)]
#[path = "refit_tests.rs"]
mod tests;
