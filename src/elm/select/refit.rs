//! Networks with a selection's choices (each target's neurons and lambda): the final
//! model from the selection's full-data factor, another seed's ensemble member on every
//! row, and the band calibration's fold networks.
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
use crate::elm::factor::{Svd, gram_is_safe, gram_solve};
use crate::elm::hidden::{Features, HiddenLayer};
use crate::elm::model::{Elm, Prepared, SolvePath, TargetFit};
use faer::{MatRef, Par};

/// Another network with the choices of a selection on a hidden layer of `features` drawn
/// from `seed`, fitted on every row: an ensemble member.
pub fn refit_member(
    data: &Dataset<'_>,
    targets: &[TargetGrid],
    seed: u64,
    features: Features,
    control: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    let prep = Prepared::new(data, features);
    let layer = HiddenLayer::random(prep.x.ncols(), widest(targets), seed, features);
    let rows: Vec<usize> = (0..data.rows()).collect();
    fit_rows(&prep, &layer, &rows, targets, control, par)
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

/// One network per fold with the choices of a selection, all on the hidden layer drawn
/// from `seed`: fold k's is fitted on the listed `rows` outside fold k (`fold_of_row[r]
/// != k`; rows of no fold, `>= folds`, train every fold) and handed to `each(k, ..)`,
/// in fold order, so that only one is held at a time. The scaling is that of all rows.
#[allow(clippy::too_many_arguments)]
pub fn fold_members(
    data: &Dataset<'_>,
    rows: &[usize],
    fold_of_row: &[usize],
    folds: usize,
    targets: &[TargetGrid],
    seed: u64,
    features: Features,
    control: Control<'_>,
    par: Par,
    mut each: impl FnMut(usize, Elm) -> Result<(), ElmError>,
) -> Result<(), ElmError> {
    let prep = Prepared::new(data, features);
    let n_max = widest(targets);
    let layer = HiddenLayer::random(prep.x.ncols(), n_max, seed, features);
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
        true => Some(prep.gram(&layer, n_max, rows, control, par)?),
        false => None,
    };
    for (k, held_k) in held.iter().enumerate() {
        let from_gram = match &all {
            Some(all) => {
                let mut g = prep.gram(&layer, n_max, held_k, control, par)?;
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
        let g = prep.gram(layer, n_max, rows, control, par)?;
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
    let r = prep.qr_factor(layer, n_max, rows, control, par)?;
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
mod tests {
    use super::*;
    use crate::elm::factor::GRAM_SAFETY;
    use crate::elm::model::tests::{harmonic_inputs, nonlinear_targets};
    use crate::elm::model::{FitParams, PathChoice, fit_prepared};
    use crate::elm::select::assign_folds;
    use faer::Mat;

    fn grid(neurons: usize, regularization: f64) -> TargetGrid {
        TargetGrid {
            mean_mse: Vec::new(),
            std_mse: Vec::new(),
            neurons,
            regularization,
            validation_mse: 0.0,
            probe_score: None,
        }
    }

    /// lambda at the Gram switch for `rows` x `n`, the worst place for the Gram path.
    fn switch(rows: usize, n: usize) -> f64 {
        (GRAM_SAFETY * f64::EPSILON * rows as f64 * n as f64).sqrt() * (1.0 + 1e-12)
    }

    /// Largest difference of target j's predictions between `elm` and a direct QR fit
    /// of target j alone on `rows`, over all rows, in units of the target's sd.
    fn worst_against_qr(
        data: &Dataset<'_>,
        elm: &Elm,
        rows: &[usize],
        targets: &[TargetGrid],
    ) -> f64 {
        let prep = Prepared::new(data, Features::Plain);
        let got = elm.predict(data.inputs(), Par::Seq).unwrap();
        let mut worst: f64 = 0.0;
        for (j, g) in targets.iter().enumerate() {
            let p = FitParams {
                neurons: g.neurons,
                regularization: g.regularization,
                seed: 5,
                features: Features::Plain,
            };
            let qr = PathChoice::Force(SolvePath::Qr);
            let direct = fit_prepared(&prep, rows, &p, qr, Control::none(), Par::Seq).unwrap();
            let want = direct.predict(data.inputs(), Par::Seq).unwrap();
            let sd = prep.target_scaling.scale[j];
            for i in 0..data.rows() {
                worst = worst.max((got[(i, j)] - want[(i, j)]).abs() / sd);
            }
        }
        worst
    }

    fn data_set(rows: usize) -> (Mat<f64>, Mat<f64>, Vec<usize>) {
        let x = harmonic_inputs(rows);
        let y = nonlinear_targets(x.as_ref());
        let groups = (0..rows).map(|i| i / 50).collect();
        (x, y, groups)
    }

    #[test]
    fn fold_networks_from_the_gram_difference_are_each_folds_own_fit() {
        // Every fourth row, 4 folds: the thinned rows outside each fold. The tolerance is
        // the single fit's at the switch (model tests: 1e-3 of a target's sd, measured
        // 0.5-1.2e-4): the difference of two Grams adds rounding of the same order.
        let (x, y, groups) = data_set(3000);
        let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
        let rows: Vec<usize> = (0..3000).step_by(4).collect();
        let fold_of_row = assign_folds(&groups, 4, 9, &[0]).unwrap();
        for (safe, lambda) in [(true, switch(rows.len(), 60)), (false, 1e-6)] {
            let targets = [grid(60, lambda), grid(25, lambda * 3.0)];
            let mut seen = Vec::new();
            fold_members(
                &data,
                &rows,
                &fold_of_row,
                4,
                &targets,
                5,
                Features::Plain,
                Control::none(),
                Par::Seq,
                |k, elm| {
                    let train: Vec<usize> = (rows.iter().copied())
                        .filter(|&r| fold_of_row[r] != k)
                        .collect();
                    assert!(
                        train.iter().any(|&r| groups[r] == 0),
                        "train-only group kept"
                    );
                    let want = if safe { SolvePath::Gram } else { SolvePath::Qr };
                    assert!(elm.fits.iter().all(|f| f.path == want), "{:?}", elm.fits);
                    let worst = worst_against_qr(&data, &elm, &train, &targets);
                    let bound = if safe { 1e-3 } else { 1e-9 };
                    assert!(worst <= bound, "fold {k} lambda {lambda:e}: {worst:e}");
                    seen.push(k);
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(seen, [0, 1, 2, 3]);
        }
    }

    #[test]
    fn a_member_on_repeated_rows_is_the_network_of_the_rows_it_repeats() {
        // Every row four times: H^T H and H^T y are four times the original's, so the
        // member at the scaled lambda solves the original's own system. Both paths (1e-5:
        // QR on both sets, 0.1: Gram), bound 1e-9 of a target's sd: the two solves differ
        // only by rounding, and an unscaled lambda misses by far more (asserted).
        let (x, y, groups) = data_set(500);
        let rep = |m: &Mat<f64>| Mat::from_fn(2000, m.ncols(), |i, j| m[(i % 500, j)]);
        let (x4, y4) = (rep(&x), rep(&y));
        let groups4: Vec<usize> = (0..2000).map(|i| groups[i % 500]).collect();
        let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
        let data4 = Dataset::new(x4.as_ref(), y4.as_ref(), &groups4).unwrap();
        let fit = |d: &Dataset<'_>, t: &[TargetGrid]| {
            let elm = refit_member(d, t, 5, Features::Plain, Control::none(), Par::Seq);
            elm.unwrap().predict(x.as_ref(), Par::Seq).unwrap()
        };
        let sd = Prepared::new(&data, Features::Plain).target_scaling.scale;
        let worst = |a: &Mat<f64>, b: &Mat<f64>| {
            let cell = |(i, j): (usize, usize)| (a[(i, j)] - b[(i, j)]).abs() / sd[j];
            (0..500)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(cell)
                .fold(0.0, f64::max)
        };
        for lambda in [1e-5, 0.1] {
            let targets = [grid(60, lambda), grid(30, lambda * 3.0)];
            let scaled = member_targets(&targets, 500, 2000);
            assert_eq!(scaled[1].regularization, lambda * 6.0);
            let want = fit(&data, &targets);
            let got = worst(&fit(&data4, &scaled), &want);
            assert!(got <= 1e-9, "lambda {lambda:e}: {got:e}");
            let unscaled = worst(&fit(&data4, &targets), &want);
            assert!(
                unscaled > 1e3 * got.max(1e-12),
                "lambda {lambda:e}: {unscaled:e}"
            );
        }
    }

    #[test]
    fn a_member_takes_the_gram_path_only_where_it_is_safe() {
        let (x, y, groups) = data_set(2000);
        let data = Dataset::new(x.as_ref(), y.as_ref(), &groups).unwrap();
        let rows: Vec<usize> = (0..2000).collect();
        let lambda = switch(2000, 80);
        for (l, want, bound) in [
            (lambda, SolvePath::Gram, 1e-3),
            (lambda * 0.99, SolvePath::Qr, 1e-9),
        ] {
            let targets = [grid(80, l), grid(80, l)];
            let elm = refit_member(
                &data,
                &targets,
                5,
                Features::Plain,
                Control::none(),
                Par::Seq,
            )
            .unwrap();
            assert!(elm.fits.iter().all(|f| f.path == want));
            let worst = worst_against_qr(&data, &elm, &rows, &targets);
            assert!(worst <= bound, "lambda {l:e}: {worst:e}");
        }
    }
}
