//! The p-k step: one mode followed from one wind speed to the next.

use super::Aeroelastic;
use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// A mode's state at one wind speed.
#[derive(Debug, Clone)]
pub(super) struct Tracked {
    /// Eigenvalue lambda = sigma + i omega.
    pub(super) lambda: C,
    /// Its modal eigenvector (the displacement half), unit length.
    shape: Vec<C>,
}

impl Tracked {
    pub(super) fn omega(&self) -> f64 {
        self.lambda.im
    }

    pub(super) fn damping_ratio(&self) -> f64 {
        -self.lambda.re / self.lambda.norm()
    }
}

/// Every mode at one wind speed; `None`: lost (no oscillating solution: overdamped, or
/// diverging statically).
pub(super) type State = Vec<Option<Tracked>>;

/// The modal assurance criterion of two modal vectors, weighted by the generalised
/// masses `w` (the kinetic-energy inner product): unweighted, a coordinate in rad next to
/// one in m would make the measure depend on the units of the shapes.
fn mac(a: &[C], b: &[C], w: &[f64]) -> f64 {
    let dot: C = a
        .iter()
        .zip(b)
        .zip(w)
        .map(|((x, y), w)| x.conj() * y * w)
        .sum();
    let na: f64 = a.iter().zip(w).map(|(x, w)| x.norm_sqr() * w).sum();
    let nb: f64 = b.iter().zip(w).map(|(x, w)| x.norm_sqr() * w).sum();
    dot.norm_sqr() / (na * nb).max(f64::MIN_POSITIVE)
}

/// Iterations of one p-k solution at most, and its relative frequency tolerance.
const PK_ITERATIONS: usize = 60;
const PK_TOLERANCE: f64 = 1e-10;
/// A match below this MAC means the step was too long to follow the mode.
const MAC_FOLLOW: f64 = 0.8;
/// Inverse-iteration steps of one fast p-k solution at most.
const INVERSE_ITERATIONS: usize = 12;
/// Smallest scan step (m/s) before a mode is declared lost.
pub(super) const MIN_STEP: f64 = 1.0 / 64.0;

impl Aeroelastic {
    /// The state matrix [[0, I], [-M^-1 K_eff, -M^-1 C_eff]] at wind speed `u` with the
    /// forces evaluated at frequency `omega`.
    fn state_matrix(&self, u: f64, omega: f64) -> Mat<f64> {
        let n = self.modes();
        let mut g = vec![C::new(0.0, 0.0); n * n];
        if u > 0.0 && omega > 0.0 {
            for s in &self.strips {
                let v_r = 2.0 * PI * u / (omega * s.width);
                let a = s.curves.force_matrix(v_r, s.width);
                let scale = 0.5 * s.air_density * s.width * s.width * omega * omega;
                for (ai, row) in a.iter().enumerate() {
                    for (bi, coef) in row.iter().enumerate() {
                        if *coef == C::new(0.0, 0.0) {
                            continue;
                        }
                        let c = coef * scale;
                        for (gk, ik) in g.iter_mut().zip(s.integrals.of(ai, bi)) {
                            *gk += c * ik;
                        }
                    }
                }
            }
        }
        let mut sys = Mat::<f64>::zeros(2 * n, 2 * n);
        for (i, m) in self.structure.modes.iter().enumerate() {
            sys[(i, n + i)] = 1.0;
            for j in 0..n {
                let gij = g[i * n + j];
                let mut k = -gij.re;
                let mut c = if omega > 0.0 { -gij.im / omega } else { 0.0 };
                if i == j {
                    k += m.omega * m.omega * m.mass;
                    c += 2.0 * m.zeta * m.omega * m.mass;
                }
                sys[(n + i, j)] = -k / m.mass;
                sys[(n + i, n + j)] = -c / m.mass;
            }
        }
        sys
    }

    /// Every eigenvalue with its displacement eigenvector (unit length) at `u`, `omega`.
    fn eigen(&self, u: f64, omega: f64) -> Option<Vec<(C, Vec<C>)>> {
        let n = self.modes();
        let sys = self.state_matrix(u, omega);
        let evd = sys.eigen().ok()?;
        let (s, vecs) = (evd.S(), evd.U());
        Some(
            (0..2 * n)
                .map(|k| {
                    let l = s[k];
                    let mut v: Vec<C> = (0..n).map(|i| vecs[(i, k)]).collect();
                    let norm = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
                    if norm > 0.0 {
                        v.iter_mut().for_each(|x| *x /= norm);
                    }
                    (C::new(l.re, l.im), v)
                })
                .collect(),
        )
    }

    /// The p-k solution at `u` of the mode that was `prev`; None when it cannot be
    /// followed (no oscillating eigenvalue matches it well). Shifted inverse iteration
    /// first (one small complex LU per step instead of a whole eigendecomposition); the
    /// full eigenproblem where that does not settle on the same mode.
    fn follow(&self, u: f64, prev: &Tracked) -> Option<Tracked> {
        self.follow_inverse(u, prev)
            .or_else(|| self.follow_full(u, prev))
    }

    /// p-k with shifted inverse iteration: x <- (S(omega) - lambda I)^-1 x, lambda <- the
    /// Rayleigh quotient, omega <- Im lambda, until omega settles and the residual is small.
    fn follow_inverse(&self, u: f64, prev: &Tracked) -> Option<Tracked> {
        let n = self.modes();
        let mut lambda = prev.lambda;
        let mut x: Vec<C> = prev
            .shape
            .iter()
            .copied()
            .chain(prev.shape.iter().map(|v| v * lambda))
            .collect();
        for _ in 0..INVERSE_ITERATIONS {
            let omega = lambda.im;
            if omega <= 0.0 {
                return None;
            }
            let s = self.state_matrix(u, omega);
            // A shift a hair off the estimate keeps the matrix regular at convergence.
            let shift = lambda + C::new(0.0, 1e-9 * omega);
            let a = Mat::<C>::from_fn(2 * n, 2 * n, |i, j| {
                let d = if i == j { shift } else { C::new(0.0, 0.0) };
                C::new(s[(i, j)], 0.0) - d
            });
            let rhs = Mat::<C>::from_fn(2 * n, 1, |i, _| x[i]);
            let y = a.partial_piv_lu().solve(&rhs);
            let norm = (0..2 * n).map(|i| y[(i, 0)].norm_sqr()).sum::<f64>().sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return None;
            }
            x = (0..2 * n).map(|i| y[(i, 0)] / norm).collect();
            // Rayleigh quotient x^H S x (x has unit length) and the residual |S x - l x|.
            let sx: Vec<C> = (0..2 * n)
                .map(|i| (0..2 * n).map(|j| x[j] * s[(i, j)]).sum())
                .collect();
            let next: C = x.iter().zip(&sx).map(|(a, b)| a.conj() * b).sum();
            let residual = sx
                .iter()
                .zip(&x)
                .map(|(a, b)| (a - next * b).norm_sqr())
                .sum::<f64>()
                .sqrt();
            let settled =
                (next.im - omega).abs() <= PK_TOLERANCE * omega && residual <= 1e-9 * next.norm();
            lambda = next;
            if settled {
                let mut shape: Vec<C> = x[..n].to_vec();
                let norm = shape.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
                shape.iter_mut().for_each(|v| *v /= norm);
                if lambda.im <= 0.0 || mac(&shape, &prev.shape, &self.masses) < MAC_FOLLOW {
                    return None;
                }
                return Some(Tracked { lambda, shape });
            }
        }
        None
    }

    /// p-k on the whole eigenproblem: the oscillating eigenvalue whose vector matches the
    /// mode best (MAC).
    fn follow_full(&self, u: f64, prev: &Tracked) -> Option<Tracked> {
        let mut omega = prev.omega();
        let mut best: Option<Tracked> = None;
        for _ in 0..PK_ITERATIONS {
            let pairs = self.eigen(u, omega)?;
            let (l, v, m) = pairs
                .into_iter()
                .filter(|(l, _)| l.im > 0.0)
                .map(|(l, v)| {
                    let m = mac(&v, &prev.shape, &self.masses);
                    (l, v, m)
                })
                .max_by(|a, b| a.2.total_cmp(&b.2))?;
            if m < MAC_FOLLOW {
                return None;
            }
            let done = (l.im - omega).abs() <= PK_TOLERANCE * omega.max(f64::MIN_POSITIVE);
            omega = l.im;
            best = Some(Tracked {
                lambda: l,
                shape: v,
            });
            if done {
                break;
            }
        }
        best
    }

    /// Still air: each mode at its natural frequency, shape the unit vector.
    pub(super) fn still_air(&self) -> State {
        let n = self.modes();
        self.structure
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let mut shape = vec![C::new(0.0, 0.0); n];
                shape[i] = C::new(1.0, 0.0);
                let wd = m.omega * (1.0 - m.zeta * m.zeta).sqrt();
                Some(Tracked {
                    lambda: C::new(-m.zeta * m.omega, wd),
                    shape,
                })
            })
            .collect()
    }

    /// Steps `state` from `u0` to `u1`, halving the step where a mode cannot be followed
    /// (down to [`MIN_STEP`], then it is lost).
    pub(super) fn advance(&self, state: &State, u0: f64, u1: f64) -> State {
        state
            .iter()
            .map(|t| {
                let mut t = t.clone()?;
                let mut u = u0;
                let mut step = u1 - u0;
                while u < u1 {
                    let target = (u + step).min(u1);
                    match self.follow(target, &t) {
                        Some(next) => {
                            t = next;
                            u = target;
                        }
                        None if step > MIN_STEP => step *= 0.5,
                        None => return None,
                    }
                }
                Some(t)
            })
            .collect()
    }
}
