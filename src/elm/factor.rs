//! Factorisations of the augmented hidden matrix [H | Y] and the Tikhonov solves.
//!
//! Nothing here holds H whole: both accumulators take it in row blocks and keep only a
//! `width x width` summary (width = neurons + targets), so memory does not grow with the
//! number of rows.
//!
//! * [`QrAccumulator`]: TSQR, R <- qr([R; block]). The R factor of [H | Y] holds, in its
//!   leading n x n block, the R factor of H's first n columns; rows 0..n of a target
//!   column are c = Q^T y for those columns, and the squared entries below row n sum to
//!   the residual of projecting y on them. One factorisation therefore serves every
//!   nested neuron count, and the residual needs no subtraction of large squares.
//! * [`GramAccumulator`]: the lower triangle of [H | Y]^T [H | Y]; half the flops of QR,
//!   but it squares the condition number (see [`gram_is_safe`]).

use super::error::ElmError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::triangular::{BlockStructure, matmul as tri_matmul};
use faer::linalg::qr::no_pivoting::factor as qr;
use faer::linalg::{cholesky::llt, svd};
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// Row-block budget in matrix elements (8 bytes each): 32 Mi elements = 256 MiB.
/// Large blocks keep TSQR's overhead (width / block_rows) small; the budget is what
/// keeps a 120,000 x 1,890 fit under 1 GiB of peak memory.
pub const BLOCK_ELEMENTS: usize = 32 << 20;

/// Rows per block for a given width under [`BLOCK_ELEMENTS`], at least 256.
pub fn block_rows(width: usize) -> usize {
    (BLOCK_ELEMENTS / width.max(1))
        .saturating_sub(width)
        .max(256)
}

/// Gram-path safety factor kappa: the normal equations are used only where
/// `lambda^2 >= kappa * eps * rows * neurons`. Since every entry of H lies in (0, 1)
/// (homogeneous features: in (0, r_i), and the mean of r_i^2 over the scaled rows is 1),
/// `rows * neurons >= ||H||_F^2 >= s_max^2` (on a subset of rows, about), so this is a conservative form of
/// `lambda^2 >> eps * s_max^2`. The relative change of fitted values between the two
/// paths is bounded by about `eps * s_max^2 / lambda^2 <= 1 / kappa`; measured on harmonic
/// data it is about `3e-3 / kappa` of a target's standard deviation, i.e. ~1e-4 at the
/// switch (test `gram_and_qr_agree_where_gram_is_chosen`), and falls as 1/lambda^2 above.
/// 50 puts the paper-scale lambda = 1e-3 at 48,000 x 1,000 (kappa ~ 94) on the fast path.
pub const GRAM_SAFETY: f64 = 50.0;

/// True when the normal equations are accurate for this problem size and lambda.
pub fn gram_is_safe(rows: usize, neurons: usize, lambda: f64) -> bool {
    lambda * lambda >= GRAM_SAFETY * f64::EPSILON * rows as f64 * neurons as f64
}

/// A `width x width` summary of [H | Y] taken in row blocks: the caller fills
/// [`Accumulator::block_mut`] and hands it over with [`Accumulator::absorb`].
pub trait Accumulator: Sized {
    /// An accumulator for `width` columns taking blocks of up to `block_rows` rows.
    fn new(width: usize, block_rows: usize, par: Par) -> Self;

    /// Largest block the buffer takes.
    fn block_capacity(&self) -> usize;

    /// The `rows x width` block to fill before [`Accumulator::absorb`].
    fn block_mut(&mut self, rows: usize) -> MatMut<'_, f64>;

    /// Folds the first `rows` rows of the block into the summary.
    fn absorb(&mut self, rows: usize);

    /// The summary.
    fn finish(self) -> Mat<f64>;
}

/// Streaming TSQR of [H | Y].
pub struct QrAccumulator {
    width: usize,
    /// (width + block_rows) x width; rows 0..width hold R, the rest the incoming block.
    buf: Mat<f64>,
    par: Par,
}

impl Accumulator for QrAccumulator {
    fn new(width: usize, block_rows: usize, par: Par) -> Self {
        Self {
            width,
            buf: Mat::zeros(width + block_rows, width),
            par,
        }
    }

    fn block_capacity(&self) -> usize {
        self.buf.nrows() - self.width
    }

    fn block_mut(&mut self, rows: usize) -> MatMut<'_, f64> {
        let w = self.width;
        self.buf.as_mut().subrows_mut(w, rows)
    }

    /// Folds the first `rows` rows of the block into R.
    fn absorb(&mut self, rows: usize) {
        let w = self.width;
        let m = w + rows;
        factor_in_place(self.buf.as_mut().subrows_mut(0, m), self.par);
        zero_strict_lower(self.buf.as_mut().subrows_mut(0, w));
    }

    /// The `width x width` upper-triangular R.
    fn finish(self) -> Mat<f64> {
        self.buf.as_ref().subrows(0, self.width).to_owned()
    }
}

/// In-place Householder QR (faer, blocked) of a tall matrix; R ends in the upper triangle.
fn factor_in_place(a: MatMut<'_, f64>, par: Par) {
    let (m, n) = (a.nrows(), a.ncols());
    let bs = qr::recommended_block_size::<f64>(m, n);
    let mut coeff = Mat::<f64>::zeros(bs, m.min(n));
    let mut mem = MemBuffer::new(qr::qr_in_place_scratch::<f64>(
        m,
        n,
        bs,
        par,
        Default::default(),
    ));
    qr::qr_in_place(
        a,
        coeff.as_mut(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    );
}

fn zero_strict_lower(mut a: MatMut<'_, f64>) {
    for j in 0..a.ncols() {
        for i in (j + 1)..a.nrows() {
            a[(i, j)] = 0.0;
        }
    }
}

/// R factor of [a; b] for two `w x w` upper-triangular factors: the R of the union of
/// the two row sets.
pub fn combine_r(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let w = a.ncols();
    let mut s = Mat::<f64>::zeros(2 * w, w);
    s.as_mut().subrows_mut(0, w).copy_from(a);
    s.as_mut().subrows_mut(w, w).copy_from(b);
    factor_in_place(s.as_mut(), par);
    let mut r = s.as_ref().subrows(0, w).to_owned();
    zero_strict_lower(r.as_mut());
    r
}

/// Streaming lower-triangular Gram matrix of [H | Y].
pub struct GramAccumulator {
    gram: Mat<f64>,
    block: Mat<f64>,
    par: Par,
}

impl Accumulator for GramAccumulator {
    fn new(width: usize, block_rows: usize, par: Par) -> Self {
        Self {
            gram: Mat::zeros(width, width),
            block: Mat::zeros(block_rows, width),
            par,
        }
    }

    fn block_capacity(&self) -> usize {
        self.block.nrows()
    }

    fn block_mut(&mut self, rows: usize) -> MatMut<'_, f64> {
        self.block.as_mut().subrows_mut(0, rows)
    }

    /// Adds the first `rows` rows of the block: G += B^T B (lower triangle only).
    fn absorb(&mut self, rows: usize) {
        let b = self.block.as_ref().subrows(0, rows);
        tri_matmul(
            self.gram.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Add,
            b.transpose(),
            BlockStructure::Rectangular,
            b,
            BlockStructure::Rectangular,
            1.0,
            self.par,
        );
    }

    /// The `width x width` Gram matrix (lower triangle valid).
    fn finish(self) -> Mat<f64> {
        self.gram
    }
}

/// Singular value decomposition of a square factor R = U S V^T with the rank cutoff
/// used by every solve.
pub struct Svd {
    /// Singular values, non-increasing.
    pub s: Vec<f64>,
    /// Left singular vectors (n x n).
    pub u: Mat<f64>,
    /// Right singular vectors (n x n).
    pub v: Mat<f64>,
    /// Singular values at or below this are treated as zero: `max(rows, n) * eps * s_max`,
    /// the LAPACK/MATLAB rank tolerance for a `rows x n` matrix. Below it a singular value
    /// is rounding noise, and the filter s/(s^2 + lambda^2) would amplify that noise for
    /// tiny lambda; for lambda = 0 this makes the solve the usual truncated pseudo-inverse.
    pub cutoff: f64,
}

impl Svd {
    /// SVD of the square `r`, which summarises a matrix of `rows` rows.
    pub fn of(r: MatRef<'_, f64>, rows: usize, par: Par) -> Result<Self, ElmError> {
        let n = r.nrows();
        let mut s = faer::diag::Diag::<f64>::zeros(n);
        let mut u = Mat::<f64>::zeros(n, n);
        let mut v = Mat::<f64>::zeros(n, n);
        let full = svd::ComputeSvdVectors::Full;
        let mut mem = MemBuffer::new(svd::svd_scratch::<f64>(
            n,
            n,
            full,
            full,
            par,
            Default::default(),
        ));
        svd::svd(
            r,
            s.as_mut(),
            Some(u.as_mut()),
            Some(v.as_mut()),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|_| ElmError::Numerical("SVD did not converge"))?;
        let s: Vec<f64> = (0..n).map(|i| s[i]).collect();
        let s_max = s.first().copied().unwrap_or(0.0);
        let cutoff = rows.max(n) as f64 * f64::EPSILON * s_max;
        Ok(Self { s, u, v, cutoff })
    }

    /// Number of singular values above the cutoff.
    pub fn rank(&self) -> usize {
        self.s.iter().take_while(|&&s| s > self.cutoff).count()
    }

    /// Tikhonov filter factors s_i / (s_i^2 + lambda^2), zero below the cutoff.
    pub fn filter(&self, lambda: f64, out: &mut [f64]) {
        let l2 = lambda * lambda;
        for (f, &s) in out.iter_mut().zip(&self.s) {
            *f = if s > self.cutoff {
                s / (s * s + l2)
            } else {
                0.0
            };
        }
    }

    /// beta = V diag(filter) U^T c for one right-hand side.
    pub fn solve(&self, c: &[f64], lambda: f64) -> Vec<f64> {
        let n = self.s.len();
        let mut f = vec![0.0; n];
        self.filter(lambda, &mut f);
        let g: Vec<f64> = (0..n)
            .map(|i| f[i] * (0..n).map(|k| self.u[(k, i)] * c[k]).sum::<f64>())
            .collect();
        (0..n)
            .map(|r| (0..n).map(|i| self.v[(r, i)] * g[i]).sum())
            .collect()
    }
}

/// Solves (G + lambda^2 I) beta = b by Cholesky, G given by its lower triangle (n x n),
/// b (n x t). Only for [`gram_is_safe`] problems.
pub fn gram_solve(
    g: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    lambda: f64,
    par: Par,
) -> Result<Mat<f64>, ElmError> {
    let n = g.nrows();
    let mut a = g.to_owned();
    for i in 0..n {
        a[(i, i)] += lambda * lambda;
    }
    let mut mem = MemBuffer::new(llt::factor::cholesky_in_place_scratch::<f64>(
        n,
        par,
        Default::default(),
    ));
    llt::factor::cholesky_in_place(
        a.as_mut(),
        Default::default(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|_| ElmError::Numerical("Cholesky factorisation of H^T H + lambda^2 I failed"))?;
    let mut x = b.to_owned();
    let mut mem = MemBuffer::new(llt::solve::solve_in_place_scratch::<f64>(n, x.ncols(), par));
    llt::solve::solve_in_place(a.as_ref(), x.as_mut(), par, MemStack::new(&mut mem));
    Ok(x)
}
