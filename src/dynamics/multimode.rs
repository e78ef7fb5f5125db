//! Multimode flutter in the frequency domain: the still-air modes of a bridge coupled by
//! the self-excited forces of its deck sections, solved p-k style per mode and tracked
//! from still air upwards.
//!
//! Modal equations: M q'' + C q' + K q = G(omega) q, with M, C, K diagonal (generalised
//! masses, 2 zeta omega m, omega^2 m) and, per strip s of the girder with chord B and air
//! density rho, G = sum_s (rho B^2 omega^2 / 2) sum_ab A_ab(v_r) I_ab, A the Scanlan matrix
//! (see [`super::scanlan`]) at v_r = 2 pi U / (omega B) and I_ab the span integrals of the
//! shape products. Its real part is aerodynamic stiffness, its imaginary part over omega
//! aerodynamic damping. For each mode the frequency at which G is evaluated is iterated
//! until it equals the imaginary part of the mode's own eigenvalue (p-k); the eigenvalue
//! of a mode is the one whose eigenvector correlates best (MAC) with the mode's shape at
//! the previous wind speed, so modes keep their identity (and the request's order)
//! through frequency crossings. A mode's damping ratio crossing zero is flutter.

use super::frequency::Iteration;
use super::modal::{ModalStructure, SpanIntegrals};
use super::scanlan::ScanlanCurves;
use crate::aero::AeroError;
use crate::control::Control;
use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// One strip of the girder: a derivative table acting over a span.
#[derive(Debug, Clone)]
pub struct Strip {
    /// The derivatives.
    pub curves: ScanlanCurves,
    /// Chord B (m).
    pub width: f64,
    /// rho (kg/m^3).
    pub air_density: f64,
    /// Span integrals over the strip.
    pub integrals: SpanIntegrals,
}

/// The aeroelastic system: structure and strips.
#[derive(Debug, Clone)]
pub struct Aeroelastic {
    structure: ModalStructure,
    strips: Vec<Strip>,
    /// The generalised masses (the MAC's weights).
    masses: Vec<f64>,
}

/// A mode's state at one wind speed.
#[derive(Debug, Clone)]
struct Tracked {
    /// Eigenvalue lambda = sigma + i omega.
    lambda: C,
    /// Its modal eigenvector (the displacement half), unit length.
    shape: Vec<C>,
}

impl Tracked {
    fn omega(&self) -> f64 {
        self.lambda.im
    }

    fn damping_ratio(&self) -> f64 {
        -self.lambda.re / self.lambda.norm()
    }
}

/// Every mode at one wind speed; `None`: lost (overdamped, no oscillating solution).
type State = Vec<Option<Tracked>>;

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
const MIN_STEP: f64 = 1.0 / 64.0;

impl Aeroelastic {
    /// The system of `structure` with `strips` (their integrals of this structure).
    pub fn new(structure: ModalStructure, strips: Vec<Strip>) -> Self {
        let masses = structure.modes.iter().map(|m| m.mass).collect();
        Self {
            structure,
            strips,
            masses,
        }
    }

    /// Modes.
    pub fn modes(&self) -> usize {
        self.structure.modes.len()
    }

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
    fn still_air(&self) -> State {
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
    fn advance(&self, state: &State, u0: f64, u1: f64) -> State {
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

/// Frequency (Hz) and damping ratio of every mode against wind speed; `None` where a
/// mode is lost (overdamped).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeCurve {
    /// f (Hz) per wind speed.
    pub frequency: Vec<Option<f64>>,
    /// zeta per wind speed.
    pub damping_ratio: Vec<Option<f64>>,
}

/// The answer of a multimode flutter search.
#[derive(Debug, Clone, PartialEq)]
pub struct MultimodeResult {
    /// U_cr (m/s), None when no mode's damping crosses zero in the range.
    pub critical_wind_speed: Option<f64>,
    /// f_cr (Hz).
    pub flutter_frequency: Option<f64>,
    /// The mode that goes unstable (request order, from 0).
    pub critical_mode: Option<usize>,
    /// The scan: least-damped mode per wind speed.
    pub iterations: Vec<Iteration>,
    /// What to know about the answer.
    pub warnings: Vec<String>,
}

/// Largest scan step (m/s): tracking follows modes through frequency crossings on it.
pub const SCAN_STEP: f64 = 1.0;

/// Validates a diagram's wind speeds: strictly increasing, in (0, 1000] m/s, at most 2,000.
pub fn check_diagram(speeds: &[f64]) -> Result<(), AeroError> {
    if speeds.is_empty() || speeds.len() > 2000 {
        return Err(AeroError::invalid(
            "diagram/wind_speeds",
            "needs between 1 and 2000 wind speeds",
        ));
    }
    for (i, u) in speeds.iter().enumerate() {
        if !(u.is_finite() && *u >= 0.0 && *u <= crate::aero::error::MAX_WIND_SPEED) {
            return Err(AeroError::invalid(
                format!("diagram/wind_speeds/{i}"),
                "must be a wind speed in [0, 1000] m/s",
            ));
        }
        if i > 0 && *u <= speeds[i - 1] {
            return Err(AeroError::invalid(
                format!("diagram/wind_speeds/{i}"),
                "must be strictly increasing",
            ));
        }
    }
    Ok(())
}

impl Aeroelastic {
    /// Every mode's frequency and damping ratio at `speeds` (checked by [`check_diagram`]),
    /// tracked from still air in steps of at most [`SCAN_STEP`].
    pub fn diagram(&self, speeds: &[f64], ctl: Control<'_>) -> Result<Vec<ModeCurve>, AeroError> {
        check_diagram(speeds)?;
        let n = self.modes();
        let mut curves = vec![
            ModeCurve {
                frequency: Vec::with_capacity(speeds.len()),
                damping_ratio: Vec::with_capacity(speeds.len()),
            };
            n
        ];
        let mut state = self.still_air();
        let mut u = 0.0;
        for (k, &target) in speeds.iter().enumerate() {
            ctl.checkpoint().map_err(|_| AeroError::Cancelled)?;
            ctl.report(k as f64 / speeds.len() as f64);
            while u < target {
                let next = (u + SCAN_STEP).min(target);
                state = self.advance(&state, u, next);
                u = next;
            }
            for (c, t) in curves.iter_mut().zip(&state) {
                c.frequency.push(t.as_ref().map(|t| t.omega() / (2.0 * PI)));
                c.damping_ratio.push(t.as_ref().map(Tracked::damping_ratio));
            }
        }
        Ok(curves)
    }

    /// The first wind speed at which any mode's damping ratio reaches zero, within
    /// `range` (default: up to `u_max`), refined to `tolerance` m/s by bisection.
    pub fn flutter(
        &self,
        range: Option<[f64; 2]>,
        u_max: f64,
        tolerance: f64,
        ctl: Control<'_>,
    ) -> Result<MultimodeResult, AeroError> {
        let [lo, hi] = range.unwrap_or([0.0, u_max]);
        let mut state = self.still_air();
        let mut u = 0.0;
        let mut iterations = Vec::new();
        let mut warnings = Vec::new();
        let mut lost_reported = vec![false; self.modes()];
        while u < hi {
            ctl.checkpoint().map_err(|_| AeroError::Cancelled)?;
            ctl.report(u / hi);
            let next = (u + SCAN_STEP).min(hi);
            let new = self.advance(&state, u, next);
            let mut crossing: Option<(f64, f64, usize)> = None;
            for (i, (a, b)) in state.iter().zip(&new).enumerate() {
                match (a, b) {
                    (Some(a), Some(b)) if a.damping_ratio() >= 0.0 && b.damping_ratio() < 0.0 => {
                        let (uc, fc) = self.refine(a, u, next, tolerance);
                        if crossing.is_none_or(|c| uc < c.0) {
                            crossing = Some((uc, fc, i));
                        }
                    }
                    (Some(_), None) if !lost_reported[i] => {
                        lost_reported[i] = true;
                        warnings.push(format!(
                            "mode {i} is lost (overdamped, no oscillating solution) above {u:.2} m/s"
                        ));
                    }
                    _ => {}
                }
            }
            if let Some(least) = new
                .iter()
                .flatten()
                .max_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re))
            {
                iterations.push(Iteration {
                    wind_speed: next,
                    growth_rate: least.lambda.re,
                    frequency: Some(least.omega() / (2.0 * PI)),
                    stable: least.lambda.re < 0.0,
                });
            }
            if let Some((uc, fc, i)) = crossing {
                if uc < lo {
                    warnings.push(format!(
                        "mode {i} is already unstable below the range's lower end {lo} m/s"
                    ));
                }
                return Ok(MultimodeResult {
                    critical_wind_speed: Some(uc),
                    flutter_frequency: Some(fc),
                    critical_mode: Some(i),
                    iterations,
                    warnings,
                });
            }
            state = new;
            u = next;
        }
        warnings.push(format!("no mode's damping reaches zero below {hi} m/s"));
        Ok(MultimodeResult {
            critical_wind_speed: None,
            flutter_frequency: None,
            critical_mode: None,
            iterations,
            warnings,
        })
    }

    /// Bisection on U for the zero of a mode's damping ratio, stable at `ua` (state `a`).
    fn refine(&self, a: &Tracked, ua: f64, ub: f64, tolerance: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (ua, ub);
        let mut at_lo = a.clone();
        let mut f = a.omega();
        while hi - lo > tolerance {
            let mid = 0.5 * (lo + hi);
            let state = self.advance(&vec![Some(at_lo.clone())], lo, mid);
            let Some(Some(t)) = state.into_iter().next() else {
                break;
            };
            f = t.omega();
            if t.damping_ratio() >= 0.0 {
                lo = mid;
                at_lo = t;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi), f / (2.0 * PI))
    }
}
