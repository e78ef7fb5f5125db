//! Frequency-domain flutter from derivative tables (Scanlan's linear model).
//!
//! With harmonic motion e^{i omega t}, x = omega / omega_a, eta = h / B, r = omega_h / omega_a,
//! p = rho B^2 / (2 m), q = rho B^4 / (2 I), the 2-DOF equations become
//!
//! (r^2 + 2i zeta_h r x - x^2) eta = p x^2 [(H4 + iH1) eta + (H3 + iH2) a]
//! (1 + 2i zeta_a x - x^2) a       = q x^2 [(A4 + iA1) eta + (A3 + iA2) a]
//!
//! with the derivatives at K = 2 pi / v_r. For each v_r on a fine scan the determinant is a
//! complex quartic in x; its roots with Re x > 0 are the two aeroelastic modes at the wind
//! speed U = v_r f B (f = Re(omega) / 2 pi), decaying while Im x > 0. A mode's Im x crossing
//! zero is flutter; the crossing is refined by bisection on v_r along the root branch,
//! and the lowest such wind speed is the critical one.

use super::scanlan::ScanlanCurves;
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::derivatives::DerivativeTable;
use crate::aero::records::Section;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// One evaluated wind speed of a flutter search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration {
    /// U (m/s).
    pub wind_speed: f64,
    /// Growth rate sigma (1/s) of the least stable mode: amplitude ~ e^{sigma t}.
    pub growth_rate: f64,
    /// Its frequency (Hz), when measured.
    pub frequency: Option<f64>,
    /// sigma < 0.
    pub stable: bool,
}

/// Result of a flutter search (either method).
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterResult {
    /// U_cr (m/s), None when no flutter in the range.
    pub critical_wind_speed: Option<f64>,
    /// Flutter frequency (Hz).
    pub flutter_frequency: Option<f64>,
    /// v_r = U_cr / (f_cr B).
    pub reduced_velocity: Option<f64>,
    /// The evaluated points.
    pub iterations: Vec<Iteration>,
    /// Explanations (no flutter in range, extrapolation, ...).
    pub warnings: Vec<String>,
}

impl FlutterResult {
    /// The flutter point (U_cr m/s, f_cr Hz), when there is one.
    pub fn point(&self) -> Option<(f64, f64)> {
        self.critical_wind_speed.zip(self.flutter_frequency)
    }
}

/// Validated, interpolated derivative tables: the eighteen-derivative curves, of which
/// the 2-DOF determinant reads H1..H4 and A1..A4.
pub struct DerivativeCurves(ScanlanCurves);

/// Fewest rows of a usable table.
pub const MIN_TABLE_ROWS: usize = super::scanlan::MIN_ROWS;

impl DerivativeCurves {
    /// Checks a table (`path` prefixes field names): equal lengths >= 4, finite values,
    /// strictly increasing positive reduced velocities.
    pub fn new(table: &DerivativeTable, path: &str) -> Result<Self, AeroError> {
        Ok(Self(ScanlanCurves::new(&table.into(), path)?))
    }

    /// The tabulated range of v_r.
    pub fn range(&self) -> [f64; 2] {
        self.0.range()
    }

    /// (H4 + iH1, H3 + iH2, A4 + iA1, A3 + iA2) at v_r.
    fn at(&self, v_r: f64) -> [C; 4] {
        // NAMES order: H1..H6 at 0..6, A1..A6 at 6..12.
        let d = self.0.at(v_r);
        [
            C::new(d[3], d[0]),
            C::new(d[2], d[1]),
            C::new(d[9], d[6]),
            C::new(d[8], d[7]),
        ]
    }
}

fn poly_mul(a: &[C; 3], b: &[C; 3]) -> [C; 5] {
    let mut out = [C::new(0.0, 0.0); 5];
    for i in 0..3 {
        for j in 0..3 {
            out[i + j] += a[i] * b[j];
        }
    }
    out
}

/// Roots of a polynomial (coefficients low to high, degree 4) by Durand-Kerner iteration
/// with a Newton polish. Degree four only: no crate is worth it.
fn quartic_roots(c: &[C; 5]) -> [C; 4] {
    let lead = c[4];
    let a: Vec<C> = c.iter().map(|v| v / lead).collect();
    let p = |z: C| (((a[4] * z + a[3]) * z + a[2]) * z + a[1]) * z + a[0];
    let dp = |z: C| ((4.0 * a[4] * z + 3.0 * a[3]) * z + 2.0 * a[2]) * z + a[1];
    let mut z: [C; 4] = std::array::from_fn(|k| C::new(0.4, 0.9).powu(k as u32 + 1));
    for _ in 0..1000 {
        let mut change: f64 = 0.0;
        for i in 0..4 {
            let mut den = C::new(1.0, 0.0);
            for j in 0..4 {
                if i != j {
                    den *= z[i] - z[j];
                }
            }
            let step = p(z[i]) / den;
            z[i] -= step;
            change = change.max(step.norm() / z[i].norm().max(1e-300));
        }
        if change < 1e-15 {
            break;
        }
    }
    for zi in z.iter_mut() {
        for _ in 0..3 {
            let d = dp(*zi);
            if d.norm() > 0.0 {
                *zi -= p(*zi) / d;
            }
        }
    }
    z
}

/// The 2x2 flutter matrix at v_r as polynomials in x = omega / omega_a (coefficients low
/// to high), rows heave (h / B) and pitch: [a11, a12, a21, a22].
fn matrix(curves: &DerivativeCurves, section: &Section, s: &Modal, v_r: f64) -> [[C; 3]; 4] {
    let [h41, h32, a41, a32] = curves.at(v_r);
    let p = section.air_density * section.width.powi(2) / (2.0 * s.mass);
    let q = section.air_density * section.width.powi(4) / (2.0 * s.inertia);
    let r = s.omega_h / s.omega_a;
    let i = C::new(0.0, 1.0);
    let zero = C::new(0.0, 0.0);
    [
        [C::new(r * r, 0.0), i * 2.0 * s.zeta_h * r, -(1.0 + p * h41)],
        [zero, zero, -p * h32],
        [zero, zero, -q * a41],
        [C::new(1.0, 0.0), i * 2.0 * s.zeta_a, -(1.0 + q * a32)],
    ]
}

/// The physical roots (Re x > 0) at v_r, sorted by Re x.
fn modes(curves: &DerivativeCurves, section: &Section, s: &Modal, v_r: f64) -> Vec<C> {
    let [a11, a12, a21, a22] = matrix(curves, section, s, v_r);
    let d1 = poly_mul(&a11, &a22);
    let d2 = poly_mul(&a12, &a21);
    let det: [C; 5] = std::array::from_fn(|k| d1[k] - d2[k]);
    let mut roots: Vec<C> = quartic_roots(&det)
        .into_iter()
        .filter(|z| z.re > 0.0)
        .collect();
    roots.sort_by(|a, b| a.re.total_cmp(&b.re));
    roots
}

/// The shape of an aeroelastic mode: heave per unit pitch and the frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeShape {
    /// h / a (m/rad) as a complex amplitude of e^{i omega t}: its argument is the heave's
    /// phase lead over the pitch (h positive downward, pitch nose-up).
    pub heave_per_pitch: C,
    /// omega (rad/s).
    pub omega: f64,
}

/// The least damped mode at reduced velocity `v_r` (at the critical v_r: the flutter
/// mode), from the heave row of the flutter matrix; none without a physical root.
pub fn least_damped_mode(
    table: &DerivativeTable,
    section: &Section,
    s: &Modal,
    v_r: f64,
) -> Result<Option<ModeShape>, AeroError> {
    let curves = DerivativeCurves::new(table, "derivatives")?;
    let Some(x) = modes(&curves, section, s, v_r)
        .into_iter()
        .min_by(|a, b| a.im.abs().total_cmp(&b.im.abs()))
    else {
        return Ok(None);
    };
    let [a11, a12, ..] = matrix(&curves, section, s, v_r);
    let at = |c: &[C; 3]| c[0] + c[1] * x + c[2] * x * x;
    // Heave row: a11 eta + a12 a = 0, eta = h / B.
    let heave_per_pitch = -at(&a12) / at(&a11) * section.width;
    let shape = ModeShape {
        heave_per_pitch,
        omega: x.re * s.omega_a,
    };
    let finite = heave_per_pitch.re.is_finite() && heave_per_pitch.im.is_finite();
    Ok(finite.then_some(shape))
}

/// The heave-to-pitch amplitude ratio |h| / |a| (m/rad) of the least damped mode at
/// `v_r` ([`least_damped_mode`]).
pub fn mode_ratio(
    table: &DerivativeTable,
    section: &Section,
    s: &Modal,
    v_r: f64,
) -> Result<Option<f64>, AeroError> {
    Ok(least_damped_mode(table, section, s, v_r)?.map(|m| m.heave_per_pitch.norm()))
}

/// Checks a wind-speed bracket: two finite speeds > 0, increasing.
pub fn check_range(range: [f64; 2]) -> Result<[f64; 2], AeroError> {
    let [lo, hi] = range;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0) {
        return Err(AeroError::invalid(
            "wind_speed_range",
            "must be two finite wind speeds > 0",
        ));
    }
    if hi <= lo {
        return Err(AeroError::invalid(
            "wind_speed_range",
            format!("[{lo}, {hi}] is not increasing"),
        ));
    }
    Ok(range)
}

/// The warning of a search whose range starts above its critical speed.
pub fn unstable_at_lower_bound(lo: f64) -> String {
    format!(
        "unstable already at the lower bound {lo:.2} m/s: flutter at or below it (lower the range)"
    )
}

/// Points of the scan over v_r.
const SCAN: usize = 600;

/// Critical wind speed of the linear model given by `table` (frequency domain).
/// `range` bounds the wind speed; reduced velocities outside the table are refused.
pub fn frequency_domain(
    table: &DerivativeTable,
    section: &Section,
    structure: &Modal,
    range: Option<[f64; 2]>,
) -> Result<FlutterResult, AeroError> {
    let curves = DerivativeCurves::new(table, "derivatives")?;
    section.validate("section")?;
    if let Some(r) = range {
        check_range(r)?;
    }
    let [u_lo, u_hi] = range.unwrap_or([0.0, f64::INFINITY]);
    let [v0, v1] = curves.range();
    let omega_a = structure.omega_a;
    let speed = |v: f64, x: C| v * x.re * omega_a / (2.0 * PI) * section.width;
    let mut iterations = Vec::new();
    let mut best: Option<(f64, f64, f64)> = None;
    // A branch unstable where its wind speed passes the range's lower end: flutter at or
    // below it, which a crossing inside the range would not tell.
    let mut unstable_at_lo = false;
    let mut prev: Option<(f64, Vec<C>)> = None;
    for k in 0..=SCAN {
        let v = v0 + (v1 - v0) * k as f64 / SCAN as f64;
        let roots = modes(&curves, section, structure, v);
        if let Some(least) = roots.iter().min_by(|a, b| a.im.total_cmp(&b.im)) {
            let u = speed(v, *least);
            if k % 20 == 0 && u >= u_lo && u <= u_hi {
                iterations.push(Iteration {
                    wind_speed: u,
                    growth_rate: -least.im * omega_a,
                    frequency: Some(least.re * omega_a / (2.0 * PI)),
                    stable: least.im > 0.0,
                });
            }
        }
        if let Some((vp, rp)) = &prev {
            for zp in rp {
                // Follow the branch: the root at v nearest to zp.
                let Some(zc) = roots
                    .iter()
                    .min_by(|a, b| (**a - zp).norm().total_cmp(&(**b - zp).norm()))
                else {
                    continue;
                };
                let (up, uc) = (speed(*vp, *zp), speed(v, *zc));
                if u_lo > 0.0 && (up - u_lo) * (uc - u_lo) <= 0.0 && up != uc {
                    let t = (u_lo - up) / (uc - up);
                    unstable_at_lo |= zp.im + t * (zc.im - zp.im) < 0.0;
                }
                if zp.im > 0.0 && zc.im <= 0.0 {
                    let (v_cr, x_cr) = refine(&curves, section, structure, *vp, v, *zp);
                    let u = speed(v_cr, x_cr);
                    if u >= u_lo && u <= u_hi && best.is_none_or(|b| u < b.0) {
                        best = Some((u, x_cr.re * omega_a / (2.0 * PI), v_cr));
                    }
                }
            }
        }
        prev = Some((v, roots));
    }
    let mut warnings = Vec::new();
    if unstable_at_lo {
        warnings.push(unstable_at_lower_bound(u_lo));
        best = None;
    } else if best.is_none() {
        warnings.push(format!(
            "no flutter for reduced velocities {v0}..{v1} of the table{}",
            range.map_or(String::new(), |r| format!(
                " within wind speeds {}..{} m/s",
                r[0], r[1]
            ))
        ));
    }
    Ok(FlutterResult {
        critical_wind_speed: best.map(|b| b.0),
        flutter_frequency: best.map(|b| b.1),
        reduced_velocity: best.map(|b| b.2),
        iterations,
        warnings,
    })
}

/// Bisection on v_r for Im x = 0 along the branch that starts at `z0` (stable at `va`).
fn refine(
    curves: &DerivativeCurves,
    section: &Section,
    s: &Modal,
    va: f64,
    vb: f64,
    z0: C,
) -> (f64, C) {
    let (mut lo, mut hi) = (va, vb);
    let mut z = z0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let roots = modes(curves, section, s, mid);
        let Some(zm) = roots
            .iter()
            .min_by(|a, b| (**a - z).norm().total_cmp(&(**b - z).norm()))
        else {
            break;
        };
        if zm.im > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        z = *zm;
    }
    (0.5 * (lo + hi), z)
}
