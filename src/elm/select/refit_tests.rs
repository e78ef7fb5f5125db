//! Tests of the networks with a selection's choices (`refit.rs`).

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
fn worst_against_qr(data: &Dataset<'_>, elm: &Elm, rows: &[usize], targets: &[TargetGrid]) -> f64 {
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

/// The tests' choices: plain features, seed 5.
fn plain(targets: &[TargetGrid]) -> Choices<'_> {
    Choices {
        targets,
        seed: 5,
        features: Features::Plain,
    }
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
        let split = FoldRows {
            rows: &rows,
            fold_of_row: &fold_of_row,
            folds: 4,
        };
        fold_members(
            &data,
            split,
            plain(&targets),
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
        let elm = refit_member(d, plain(t), Control::none(), Par::Seq);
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
        let elm = refit_member(&data, plain(&targets), Control::none(), Par::Seq).unwrap();
        assert!(elm.fits.iter().all(|f| f.path == want));
        let worst = worst_against_qr(&data, &elm, &rows, &targets);
        assert!(worst <= bound, "lambda {l:e}: {worst:e}");
    }
}
