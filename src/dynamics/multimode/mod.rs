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

mod divergence;
mod pk;

pub use divergence::{
    Divergence, MAX_SLOPE, StaticSlopes, divergence_warning, plate_excess, section_divergence,
};

use super::frequency::Iteration;
use super::modal::{ModalStructure, SpanIntegrals};
use super::scanlan::ScanlanCurves;
use crate::aero::AeroError;
use crate::control::Control;
use pk::Tracked;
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
    /// Its static coefficients' slopes, when measured (divergence reads them).
    pub static_slopes: Option<StaticSlopes>,
}

/// The aeroelastic system: structure and strips.
#[derive(Debug, Clone)]
pub struct Aeroelastic {
    structure: ModalStructure,
    strips: Vec<Strip>,
    /// The generalised masses (the MAC's weights).
    masses: Vec<f64>,
}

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
}

/// Frequency (Hz) and damping ratio of every mode against wind speed; `None` where a
/// mode is lost (overdamped, or diverging statically).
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

/// Validates a diagram's wind speeds: strictly increasing, in [0, 1000] m/s, at most 2,000.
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
                            "mode {i} is lost (no oscillating solution: overdamped, or diverging statically) above {u:.2} m/s"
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
