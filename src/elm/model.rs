//! A trained ELM, the single-fit entry point and prediction.

use super::activation;
use super::data::Dataset;
use super::error::ElmError;
#[cfg(test)]
use super::factor::GRAM_SAFETY;
use super::factor::{
    Accumulator, GramAccumulator, QrAccumulator, Svd, block_rows, gram_is_safe, gram_solve,
};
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
        predict_one(self, x, scratch, out);
    }
}

/// [`Elm::predict_one`], compiled twice: for the build's target (x86-64-v3, AVX2) and
/// with AVX-512, taken at run time when the CPU has it (the `multiversion` crate:
/// detection once, then an indirect call; it takes AVX-512 only with Ice Lake's set of
/// it or later, where 512-bit code does not lower the clock). It is the single-sample
/// path every time history runs through, and 512-bit vectors take its hidden layer
/// from 2.0 to 1.4 ns per neuron (BENCHMARKS.md, "AVX-512 for the single-sample
/// path"). Both versions inline [`predict_one_body`], whose operations per element and
/// order of sums do not depend on the vector width (the sigmoid lane by lane, the dot
/// products in their fixed eight partial sums), so they give the same bits
/// (`model_tests.rs` checks it).
#[multiversion::multiversion(targets("x86_64+avx512f"))]
fn predict_one(elm: &Elm, x: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
    predict_one_body(elm, x, scratch, out);
}

/// The body of [`predict_one`], inlined into each of its versions.
#[inline(always)]
fn predict_one_body(elm: &Elm, x: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
    let n = elm.hidden.neurons();
    scratch.x.resize(x.len(), 0.0);
    scratch.h.resize(n, 0.0);
    for (d, (&v, xs)) in x.iter().zip(scratch.x.iter_mut()).enumerate() {
        *xs = elm.input_scaling.forward(d, v);
    }
    elm.hidden.activate_one(&scratch.x, &mut scratch.h);
    for (j, o) in out.iter_mut().enumerate() {
        let w = &elm.beta[j * n..(j + 1) * n];
        let z = activation::dot(&scratch.h, w);
        *o = elm.target_scaling.invert(j, z);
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

    /// [H_n | Y] over the listed rows streamed through an accumulator in row blocks: the
    /// R factor with [`QrAccumulator`] (TSQR), the Gram matrix's lower triangle with
    /// [`GramAccumulator`]. `ctl` is polled before each row block.
    pub fn summary<A: Accumulator>(
        &self,
        layer: &HiddenLayer,
        n: usize,
        rows: &[usize],
        ctl: Control<'_>,
        par: Par,
    ) -> Result<Mat<f64>, ElmError> {
        let w = n + self.targets();
        let mut acc = A::new(w, block_rows(w).min(rows.len().max(1)), par);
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
            let g = prep.summary::<GramAccumulator>(&layer, n, rows, ctl, par)?;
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
            let r = prep.summary::<QrAccumulator>(&layer, n, rows, ctl, par)?;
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
#[path = "model_tests.rs"]
pub(crate) mod tests;
