//! A trained ELM, the single-fit entry point and prediction.

use super::activation;
use super::data::Dataset;
use super::error::ElmError;
#[cfg(test)]
use super::factor::GRAM_SAFETY;
use super::factor::{GramAccumulator, QrAccumulator, Svd, block_rows, gram_is_safe, gram_solve};
use super::hidden::{Features, HiddenLayer};
use super::scaling::Standardizer;
use crate::control::Control;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// Largest neuron count accepted anywhere.
pub const MAX_NEURONS: usize = 5000;

/// Hyper-parameters of one fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitParams {
    /// Hidden neurons N_n, 1..=5000.
    pub neurons: usize,
    /// Tikhonov lambda >= 0 (0: truncated pseudo-inverse).
    pub regularization: f64,
    /// Seed of the hidden layer.
    pub seed: u64,
    /// What the hidden neurons compute.
    pub features: Features,
}

impl FitParams {
    /// Checks the ranges.
    pub fn check(&self) -> Result<(), ElmError> {
        check_neurons("neurons", self.neurons)?;
        check_lambda("regularization", self.regularization)
    }
}

pub(crate) fn check_neurons(what: &'static str, n: usize) -> Result<(), ElmError> {
    if n == 0 || n > MAX_NEURONS {
        return Err(ElmError::OutOfRange {
            what,
            value: n.to_string(),
            range: "an integer in 1..=5000",
        });
    }
    Ok(())
}

pub(crate) fn check_lambda(what: &'static str, l: f64) -> Result<(), ElmError> {
    if !(l.is_finite() && l >= 0.0) {
        return Err(ElmError::OutOfRange {
            what,
            value: l.to_string(),
            range: "a finite number >= 0",
        });
    }
    Ok(())
}

/// How the output weights were (or are to be) solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolvePath {
    /// QR of H, then SVD of R: stable for every lambda.
    Qr,
    /// Cholesky of H^T H + lambda^2 I: half the cost, only where [`gram_is_safe`].
    Gram,
}

/// Which path [`fit_with`] takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathChoice {
    /// Gram where safe, else QR (what [`fit`] does).
    Auto,
    /// Always this path, even where the Gram path is inaccurate (for tests and benchmarks).
    Force(SolvePath),
}

/// What was chosen for one target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetFit {
    /// Neurons this target's weights use (the leading ones of the layer).
    pub neurons: usize,
    /// Tikhonov lambda.
    pub regularization: f64,
    /// Path of the solve.
    pub path: SolvePath,
    /// Numerical rank of H's leading block (QR path only).
    pub rank: Option<usize>,
}

/// A trained extreme learning machine with any number of targets sharing one layer.
#[derive(Debug, Clone, PartialEq)]
pub struct Elm {
    /// Input standardisation.
    pub input_scaling: Standardizer,
    /// Target standardisation.
    pub target_scaling: Standardizer,
    /// The hidden layer (as many neurons as the largest target uses).
    pub hidden: HiddenLayer,
    /// Output weights, target-major: target j's weights are `beta[j*n..(j+1)*n]`,
    /// n = hidden neurons, zero past that target's own neuron count.
    pub beta: Vec<f64>,
    /// Per-target choices.
    pub fits: Vec<TargetFit>,
}

/// Reusable per-thread buffers for [`Elm::predict_one`].
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    x: Vec<f64>,
    h: Vec<f64>,
}

impl Elm {
    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.hidden.inputs()
    }

    /// Number of targets.
    pub fn targets(&self) -> usize {
        self.fits.len()
    }

    fn beta_mat(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.beta, self.hidden.neurons(), self.targets())
    }

    /// Predictions for `x` (rows x inputs), rows x targets, in physical units.
    pub fn predict(&self, x: MatRef<'_, f64>, par: Par) -> Result<Mat<f64>, ElmError> {
        if x.ncols() != self.inputs() {
            return Err(ElmError::Shape {
                what: "input columns",
                expected: self.inputs(),
                got: x.ncols(),
            });
        }
        let (rows, n, t) = (x.nrows(), self.hidden.neurons(), self.targets());
        let mut out = Mat::<f64>::zeros(rows, t);
        let block = block_rows(n).min(rows.max(1));
        let mut xs = Mat::<f64>::zeros(block, self.inputs());
        let mut h = Mat::<f64>::zeros(block, n);
        let mut start = 0;
        while start < rows {
            let m = block.min(rows - start);
            self.input_scaling
                .apply(x.subrows(start, m), xs.as_mut().subrows_mut(0, m));
            self.hidden
                .activate_into(xs.as_ref().subrows(0, m), h.as_mut().subrows_mut(0, m), par);
            faer::linalg::matmul::matmul(
                out.as_mut().subrows_mut(start, m),
                Accum::Replace,
                h.as_ref().subrows(0, m),
                self.beta_mat(),
                1.0,
                par,
            );
            start += m;
        }
        for j in 0..t {
            for i in 0..rows {
                out[(i, j)] = self.target_scaling.invert(j, out[(i, j)]);
            }
        }
        Ok(out)
    }

    /// Prediction for one sample, allocation-free after the first call with `scratch`.
    /// `x.len()` must equal [`Elm::inputs`] and `out.len()` [`Elm::targets`].
    #[inline]
    pub fn predict_one(&self, x: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
        let n = self.hidden.neurons();
        scratch.x.resize(x.len(), 0.0);
        scratch.h.resize(n, 0.0);
        for (d, (&v, xs)) in x.iter().zip(scratch.x.iter_mut()).enumerate() {
            *xs = self.input_scaling.forward(d, v);
        }
        self.hidden.activate_one(&scratch.x, &mut scratch.h);
        for (j, o) in out.iter_mut().enumerate() {
            let w = &self.beta[j * n..(j + 1) * n];
            let z = activation::dot(&scratch.h, w);
            *o = self.target_scaling.invert(j, z);
        }
    }
}

/// Inputs and targets standardised once, shared by every factorisation of one data set.
pub(crate) struct Prepared {
    pub x: Mat<f64>,
    pub y: Mat<f64>,
    pub input_scaling: Standardizer,
    pub target_scaling: Standardizer,
}

impl Prepared {
    pub fn new(data: &Dataset<'_>, features: Features) -> Self {
        let input_scaling = match features {
            Features::Plain => Standardizer::fit(data.inputs()),
            Features::Homogeneous => Standardizer::fit_rms(data.inputs()),
        };
        let target_scaling = Standardizer::fit(data.targets());
        let mut x = Mat::zeros(data.rows(), data.inputs().ncols());
        let mut y = Mat::zeros(data.rows(), data.targets().ncols());
        input_scaling.apply(data.inputs(), x.as_mut());
        target_scaling.apply(data.targets(), y.as_mut());
        Self {
            x,
            y,
            input_scaling,
            target_scaling,
        }
    }

    pub fn targets(&self) -> usize {
        self.y.ncols()
    }

    /// Writes [H | Y] for the listed rows into `block` (rows.len() x (n + targets)).
    fn fill(
        &self,
        layer: &HiddenLayer,
        n: usize,
        rows: &[usize],
        mut block: MatMut<'_, f64>,
        par: Par,
    ) {
        let d = self.x.ncols();
        let xb = Mat::from_fn(rows.len(), d, |i, k| self.x[(rows[i], k)]);
        layer.activate_into(xb.as_ref(), block.rb_mut().subcols_mut(0, n), par);
        for j in 0..self.targets() {
            for (i, &r) in rows.iter().enumerate() {
                block[(i, n + j)] = self.y[(r, j)];
            }
        }
    }

    /// The R factor of [H_n | Y] over the listed rows (TSQR, blocked).
    /// `ctl` is polled before each row block.
    pub fn qr_factor(
        &self,
        layer: &HiddenLayer,
        n: usize,
        rows: &[usize],
        ctl: Control<'_>,
        par: Par,
    ) -> Result<Mat<f64>, ElmError> {
        let w = n + self.targets();
        let mut acc = QrAccumulator::new(w, block_rows(w).min(rows.len().max(1)), par);
        for chunk in rows.chunks(acc.block_capacity()) {
            ctl.checkpoint().map_err(|_| ElmError::Cancelled)?;
            self.fill(layer, n, chunk, acc.block_mut(chunk.len()), par);
            acc.absorb(chunk.len());
        }
        Ok(acc.finish())
    }

    /// The Gram matrix of [H_n | Y] over the listed rows (lower triangle).
    /// `ctl` is polled before each row block.
    pub fn gram(
        &self,
        layer: &HiddenLayer,
        n: usize,
        rows: &[usize],
        ctl: Control<'_>,
        par: Par,
    ) -> Result<Mat<f64>, ElmError> {
        let w = n + self.targets();
        let mut acc = GramAccumulator::new(w, block_rows(w).min(rows.len().max(1)), par);
        for chunk in rows.chunks(acc.block_capacity()) {
            ctl.checkpoint().map_err(|_| ElmError::Cancelled)?;
            self.fill(layer, n, chunk, acc.block_mut(chunk.len()), par);
            acc.absorb(chunk.len());
        }
        Ok(acc.finish())
    }
}

/// Fits an ELM with the given hyper-parameters, choosing the solve path automatically.
pub fn fit(data: &Dataset<'_>, params: &FitParams, par: Par) -> Result<Elm, ElmError> {
    fit_with(data, params, PathChoice::Auto, Control::none(), par)
}

/// [`fit`] with an explicit path choice and a cancellation flag, polled between row
/// blocks (the final SVD or Cholesky solve is one uninterruptible call).
pub fn fit_with(
    data: &Dataset<'_>,
    params: &FitParams,
    choice: PathChoice,
    ctl: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    params.check()?;
    let prep = Prepared::new(data, params.features);
    let rows: Vec<usize> = (0..data.rows()).collect();
    fit_prepared(&prep, &rows, params, choice, ctl, par)
}

/// Fit on a subset of the prepared rows (the scaling stays that of the whole set).
pub(crate) fn fit_prepared(
    prep: &Prepared,
    rows: &[usize],
    params: &FitParams,
    choice: PathChoice,
    ctl: Control<'_>,
    par: Par,
) -> Result<Elm, ElmError> {
    let n = params.neurons;
    let t = prep.targets();
    let lambda = params.regularization;
    let layer = HiddenLayer::random(prep.x.ncols(), n, params.seed, params.features);
    let path = match choice {
        PathChoice::Force(p) => p,
        PathChoice::Auto if gram_is_safe(rows.len(), n, lambda) => SolvePath::Gram,
        PathChoice::Auto => SolvePath::Qr,
    };
    let (beta, rank) = match path {
        SolvePath::Gram => {
            let g = prep.gram(&layer, n, rows, ctl, par)?;
            // Lower triangle: rows n.. of columns ..n hold Y^T H.
            let b = g.as_ref().submatrix(n, 0, t, n).transpose().to_owned();
            match gram_solve(g.as_ref().submatrix(0, 0, n, n), b.as_ref(), lambda, par) {
                Ok(beta) => (beta, None),
                // Rounding made H^T H + lambda^2 I indefinite: only possible when forced
                // or at the edge of the safe region; the QR path is always valid.
                Err(_) if choice == PathChoice::Auto => {
                    let qr = PathChoice::Force(SolvePath::Qr);
                    return fit_prepared(prep, rows, params, qr, ctl, par);
                }
                Err(e) => return Err(e),
            }
        }
        SolvePath::Qr => {
            let r = prep.qr_factor(&layer, n, rows, ctl, par)?;
            let svd = Svd::of(r.as_ref().submatrix(0, 0, n, n), rows.len(), par)?;
            let mut beta = Mat::<f64>::zeros(n, t);
            for j in 0..t {
                let c: Vec<f64> = (0..n).map(|i| r[(i, n + j)]).collect();
                for (i, v) in svd.solve(&c, lambda).into_iter().enumerate() {
                    beta[(i, j)] = v;
                }
            }
            (beta, Some(svd.rank()))
        }
    };
    let fit = TargetFit {
        neurons: n,
        regularization: lambda,
        path,
        rank,
    };
    Ok(Elm {
        input_scaling: prep.input_scaling.clone(),
        target_scaling: prep.target_scaling.clone(),
        hidden: layer,
        beta: (0..t)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| beta[(i, j)])
            .collect(),
        fits: vec![fit; t],
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Rows of a harmonic forced-oscillation-like input (x, x', x'') over several
    /// frequencies, the kind of strongly correlated data the ELM is trained on.
    pub(crate) fn harmonic_inputs(rows: usize) -> Mat<f64> {
        Mat::from_fn(rows, 3, |i, d| {
            let group = (i / 50) as f64;
            let w = 0.5 + 0.15 * group;
            let t = (i % 50) as f64 * 0.2;
            let a = 1.0 + 0.1 * group;
            match d {
                0 => a * (w * t).sin(),
                1 => a * w * (w * t).cos(),
                _ => -a * w * w * (w * t).sin(),
            }
        })
    }

    fn nonlinear_targets(x: MatRef<'_, f64>) -> Mat<f64> {
        Mat::from_fn(x.nrows(), 2, |i, j| {
            let (a, b, c) = (x[(i, 0)], x[(i, 1)], x[(i, 2)]);
            if j == 0 {
                0.7 * a - 0.3 * b + 0.1 * (a * c).tanh()
            } else {
                (a + 0.5 * b).sin() + 0.05 * c
            }
        })
    }

    fn max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
        let mut m: f64 = 0.0;
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                m = m.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        m
    }

    #[test]
    fn recovers_a_target_in_the_span_of_h_exactly() {
        let x = harmonic_inputs(400);
        let data0 = Dataset::new(x.as_ref(), x.as_ref().subcols(0, 1), &[]).unwrap();
        let prep = Prepared::new(&data0, Features::Plain);
        let layer = HiddenLayer::random(3, 25, 11, Features::Plain);
        let mut h = Mat::zeros(400, 25);
        layer.activate_into(prep.x.as_ref(), h.as_mut(), Par::Seq);
        // beta0 orthogonal to H^T 1, so that y = H beta0 has zero mean and stays in
        // span(H) after standardisation.
        let mut beta0: Vec<f64> = (0..25)
            .map(|i| ((i * 37 % 11) as f64 - 5.0) / 5.0)
            .collect();
        let g: Vec<f64> = (0..25).map(|j| (0..400).map(|i| h[(i, j)]).sum()).collect();
        let proj = beta0.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>()
            / g.iter().map(|v| v * v).sum::<f64>();
        for (b, gv) in beta0.iter_mut().zip(&g) {
            *b -= proj * gv;
        }
        let y = Mat::from_fn(400, 1, |i, _| (0..25).map(|j| h[(i, j)] * beta0[j]).sum());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let p = FitParams {
            neurons: 25,
            regularization: 0.0,
            seed: 11,
            features: Features::Plain,
        };
        let elm = fit(&data, &p, Par::Seq).unwrap();
        assert_eq!(elm.fits[0].path, SolvePath::Qr);
        let pred = elm.predict(x.as_ref(), Par::Seq).unwrap();
        let scale = max_abs_diff(y.as_ref(), Mat::<f64>::zeros(400, 1).as_ref());
        // cond(H) here is ~1e6; a backward-stable least-squares solve recovers a
        // consistent system to about cond * eps relative, so 1e-8 has two digits of margin.
        let err = max_abs_diff(pred.as_ref(), y.as_ref());
        assert!(err <= 1e-8 * scale, "err {err:e} scale {scale:e}");
    }

    #[test]
    fn large_lambda_shrinks_weights_to_zero_monotonically() {
        let x = harmonic_inputs(300);
        let y = nonlinear_targets(x.as_ref());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let mut last = f64::INFINITY;
        for lambda in [1e-3, 1e-1, 1e1, 1e3, 1e5, 1e8] {
            let p = FitParams {
                neurons: 40,
                regularization: lambda,
                seed: 3,
                features: Features::Plain,
            };
            let elm = fit_with(
                &data,
                &p,
                PathChoice::Force(SolvePath::Qr),
                Control::none(),
                Par::Seq,
            )
            .unwrap();
            let norm = elm.beta.iter().map(|b| b * b).sum::<f64>().sqrt();
            assert!(
                norm < last,
                "lambda {lambda}: |beta| {norm} not below {last}"
            );
            last = norm;
        }
        // |beta| <= |H^T y~| / lambda^2 <= sqrt(rows * n) * |y~| / lambda^2 ~ 1e-13 at 1e8.
        assert!(last < 1e-12, "{last}");
        // ...and the prediction tends to the target mean.
        let p = FitParams {
            neurons: 40,
            regularization: 1e8,
            seed: 3,
            features: Features::Plain,
        };
        let elm = fit(&data, &p, Par::Seq).unwrap();
        let pred = elm.predict(x.as_ref(), Par::Seq).unwrap();
        for j in 0..2 {
            assert!((pred[(0, j)] - elm.target_scaling.mean[j]).abs() < 1e-10);
        }
    }

    #[test]
    fn lambda_zero_is_the_pseudo_inverse_solution() {
        // Under-determined: 30 rows, 60 neurons -> the minimum-norm solution H^+ y~,
        // computed here independently from faer's SVD of the explicit H.
        let x = harmonic_inputs(30);
        let y = nonlinear_targets(x.as_ref());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let p = FitParams {
            neurons: 60,
            regularization: 0.0,
            seed: 5,
            features: Features::Plain,
        };
        let elm = fit(&data, &p, Par::Seq).unwrap();
        let prep = Prepared::new(&data, Features::Plain);
        let mut h = Mat::zeros(30, 60);
        elm.hidden
            .activate_into(prep.x.as_ref(), h.as_mut(), Par::Seq);
        let svd = h.thin_svd().unwrap();
        let cond = svd.S()[0] / svd.S()[29];
        let pinv = svd.pseudoinverse();
        let expect = &pinv * &prep.y;
        let got = MatRef::from_column_major_slice(&elm.beta, 60, 2);
        let scale = max_abs_diff(expect.as_ref(), Mat::<f64>::zeros(60, 2).as_ref());
        let err = max_abs_diff(got, expect.as_ref());
        assert_eq!(elm.fits[0].rank, Some(30));
        // Both are backward-stable SVD solutions of the same full-row-rank system, so they
        // agree to about cond(H) * eps relative; 10x that is the tolerance.
        let tol = 10.0 * cond * f64::EPSILON;
        assert!(
            err <= tol * scale,
            "err {err:e} scale {scale:e} cond {cond:e}"
        );
        assert!(
            tol < 1e-4,
            "the comparison must stay meaningful: cond {cond:e}"
        );
    }

    #[test]
    fn shapes_and_non_finite_values_are_rejected() {
        let x = harmonic_inputs(10);
        let y = nonlinear_targets(x.as_ref());
        assert!(matches!(
            Dataset::new(x.as_ref(), y.as_ref().subrows(0, 9), &[]),
            Err(ElmError::Shape { .. })
        ));
        assert!(matches!(
            Dataset::new(x.as_ref(), y.as_ref(), &[0, 1]),
            Err(ElmError::Shape { .. })
        ));
        assert!(matches!(
            Dataset::new(x.as_ref().subrows(0, 0), y.as_ref().subrows(0, 0), &[]),
            Err(ElmError::Empty { .. })
        ));
        let mut bad = x.clone();
        bad[(4, 2)] = f64::NAN;
        assert_eq!(
            Dataset::new(bad.as_ref(), y.as_ref(), &[]).err(),
            Some(ElmError::NonFinite {
                what: "inputs",
                row: 4,
                col: 2
            })
        );
        bad[(4, 2)] = f64::INFINITY;
        assert!(Dataset::new(bad.as_ref(), y.as_ref(), &[]).is_err());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        for (n, l) in [
            (0, 0.1),
            (5001, 0.1),
            (10, -1.0),
            (10, f64::NAN),
            (10, f64::INFINITY),
        ] {
            let p = FitParams {
                neurons: n,
                regularization: l,
                seed: 0,
                features: Features::Plain,
            };
            assert!(matches!(
                fit(&data, &p, Par::Seq),
                Err(ElmError::OutOfRange { .. })
            ));
        }
        let elm = fit(
            &data,
            &FitParams {
                neurons: 5,
                regularization: 0.1,
                seed: 0,
                features: Features::Plain,
            },
            Par::Seq,
        )
        .unwrap();
        assert!(elm.predict(x.as_ref().subcols(0, 2), Par::Seq).is_err());
    }

    #[test]
    fn a_set_cancellation_flag_stops_a_fit_on_either_path() {
        let x = harmonic_inputs(300);
        let y = nonlinear_targets(x.as_ref());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let p = FitParams {
            neurons: 40,
            regularization: 0.1,
            seed: 1,
            features: Features::Plain,
        };
        let flag = std::sync::atomic::AtomicBool::new(true);
        for path in [SolvePath::Qr, SolvePath::Gram] {
            let ctl = Control::none().with_cancel(&flag);
            let r = fit_with(&data, &p, PathChoice::Force(path), ctl, Par::Seq);
            assert!(matches!(r, Err(ElmError::Cancelled)), "{path:?}");
        }
    }

    #[test]
    fn same_seed_same_model() {
        let x = harmonic_inputs(200);
        let y = nonlinear_targets(x.as_ref());
        let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
        let p = FitParams {
            neurons: 30,
            regularization: 1e-3,
            seed: 9,
            features: Features::Plain,
        };
        let a = fit(&data, &p, Par::Seq).unwrap();
        assert_eq!(a, fit(&data, &p, Par::Seq).unwrap());
        assert_ne!(
            a.hidden,
            fit(&data, &FitParams { seed: 10, ..p }, Par::Seq)
                .unwrap()
                .hidden
        );
        // The single-sample path equals the batch path.
        let batch = a.predict(x.as_ref(), Par::Seq).unwrap();
        let mut scratch = Scratch::default();
        let mut out = [0.0; 2];
        for i in [0, 99, 199] {
            a.predict_one(&[x[(i, 0)], x[(i, 1)], x[(i, 2)]], &mut scratch, &mut out);
            assert!(
                (out[0] - batch[(i, 0)]).abs() < 1e-12 && (out[1] - batch[(i, 1)]).abs() < 1e-12
            );
        }
    }

    #[test]
    fn gram_and_qr_agree_where_gram_is_chosen() {
        // At the switch itself (lambda^2 = GRAM_SAFETY * eps * rows * n), the worst place
        // for the Gram path, on ill-conditioned harmonic data. Measured differences there
        // are 0.5-1.2e-4 of the target's standard deviation (and fall as 1/lambda^2
        // above it); the tolerance, 1e-3 of the standard deviation, is what the switch
        // promises: far below any forced-vibration or CFD measurement's repeatability.
        for &(rows, n) in &[(2000usize, 100usize), (4000, 300)] {
            let x = harmonic_inputs(rows);
            let y = nonlinear_targets(x.as_ref());
            let data = Dataset::new(x.as_ref(), y.as_ref(), &[]).unwrap();
            let lambda =
                (GRAM_SAFETY * f64::EPSILON * rows as f64 * n as f64).sqrt() * (1.0 + 1e-12);
            let p = FitParams {
                neurons: n,
                regularization: lambda,
                seed: 1,
                features: Features::Plain,
            };
            let auto = fit(&data, &p, Par::rayon(2)).unwrap();
            assert_eq!(auto.fits[0].path, SolvePath::Gram);
            let below = FitParams {
                regularization: lambda * 0.99,
                ..p
            };
            assert_eq!(
                fit(&data, &below, Par::rayon(2)).unwrap().fits[0].path,
                SolvePath::Qr
            );
            let q = fit_with(
                &data,
                &p,
                PathChoice::Force(SolvePath::Qr),
                Control::none(),
                Par::rayon(2),
            )
            .unwrap();
            let pa = auto.predict(x.as_ref(), Par::Seq).unwrap();
            let pq = q.predict(x.as_ref(), Par::Seq).unwrap();
            for j in 0..2 {
                let d = max_abs_diff(pa.as_ref().subcols(j, 1), pq.as_ref().subcols(j, 1));
                let sd = auto.target_scaling.scale[j];
                assert!(
                    d <= 1e-3 * sd,
                    "rows {rows} n {n} target {j}: diff {d:e}, sd {sd}"
                );
            }
        }
    }
}
