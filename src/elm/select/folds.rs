//! One fold's reads of the nested factors (see [`super`]): the validation errors of every
//! (target, lambda) at one neuron count from the SVD of the fold's training R, and the
//! fold network's predictions at a probe's rows from the same SVD.

use crate::elm::error::ElmError;
use crate::elm::factor::Svd;
use crate::elm::hidden::HiddenLayer;
use crate::elm::model::Prepared;
use faer::{Accum, Mat, MatRef, Par};

/// The hidden layer's `n_max` activations at a probe's raw inputs.
pub(super) fn probed(
    prep: &Prepared,
    layer: &HiddenLayer,
    n_max: usize,
    inputs: Mat<f64>,
    par: Par,
) -> Mat<f64> {
    let mut x = Mat::zeros(inputs.nrows(), inputs.ncols());
    prep.input_scaling.apply(inputs.as_ref(), x.as_mut());
    let mut h = Mat::zeros(inputs.nrows(), n_max);
    layer.activate_into(x.as_ref(), h.as_mut(), par);
    h
}

/// One fold's factors: the training R, the held-out fold's R, and the probe's
/// activations (if any).
pub(super) struct FoldFactors<'a> {
    pub train: MatRef<'a, f64>,
    pub held: MatRef<'a, f64>,
    pub probe: Option<MatRef<'a, f64>>,
}

/// One fold's squared validation errors `[target][lambda]` and probe predictions.
pub(super) type FoldErrors = (Vec<Vec<f64>>, Option<Mat<f64>>);

/// Squared validation error of every (target, lambda) at count n for one fold:
/// `[target][lambda]`; and the fold network's standardised predictions at the probe's
/// rows, column `target * lambdas + lambda`.
pub(super) fn fold_errors(
    factors: FoldFactors<'_>,
    n: usize,
    n_max: usize,
    t: usize,
    train_rows: usize,
    lambdas: &[f64],
    par: Par,
) -> Result<FoldErrors, ElmError> {
    let FoldFactors { train, held, probe } = factors;
    let w = n_max + t;
    let svd = Svd::of(train.submatrix(0, 0, n, n), train_rows, par)?;
    // g = U^T c_train (n x t); a = R_k[:n,:n] V (n x n).
    let mut g = Mat::<f64>::zeros(n, t);
    faer::linalg::matmul::matmul(
        g.as_mut(),
        Accum::Replace,
        svd.u.transpose(),
        train.submatrix(0, n_max, n, t),
        1.0,
        par,
    );
    let mut a = Mat::<f64>::zeros(n, n);
    faer::linalg::matmul::matmul(
        a.as_mut(),
        Accum::Replace,
        held.submatrix(0, 0, n, n),
        svd.v.as_ref(),
        1.0,
        par,
    );
    let nl = lambdas.len();
    // d[:, j * nl + l] = filter(lambda_l) .* g[:, j]
    let mut f = vec![0.0; n];
    let mut d = Mat::<f64>::zeros(n, t * nl);
    for (l, &lambda) in lambdas.iter().enumerate() {
        svd.filter(lambda, &mut f);
        for j in 0..t {
            for i in 0..n {
                d[(i, j * nl + l)] = f[i] * g[(i, j)];
            }
        }
    }
    let mut pred = Mat::<f64>::zeros(n, t * nl);
    faer::linalg::matmul::matmul(
        pred.as_mut(),
        Accum::Replace,
        a.as_ref(),
        d.as_ref(),
        1.0,
        par,
    );
    let mut out = vec![vec![0.0; nl]; t];
    for (j, row) in out.iter_mut().enumerate() {
        let col = n_max + j;
        let tail: f64 = (n..w).map(|i| held[(i, col)] * held[(i, col)]).sum();
        for (l, e) in row.iter_mut().enumerate() {
            let head: f64 = (0..n)
                .map(|i| (pred[(i, j * nl + l)] - held[(i, col)]).powi(2))
                .sum();
            *e = head + tail;
        }
    }
    // Probe predictions: H_p[:, :n] V diag(filter) g, the fold network's outputs there.
    let probe_pred = probe.map(|hp| {
        let mut hv = Mat::<f64>::zeros(hp.nrows(), n);
        let hp_n = hp.submatrix(0, 0, hp.nrows(), n);
        faer::linalg::matmul::matmul(hv.as_mut(), Accum::Replace, hp_n, svd.v.as_ref(), 1.0, par);
        let mut out = Mat::<f64>::zeros(hp.nrows(), t * nl);
        faer::linalg::matmul::matmul(
            out.as_mut(),
            Accum::Replace,
            hv.as_ref(),
            d.as_ref(),
            1.0,
            par,
        );
        out
    });
    Ok((out, probe_pred))
}
