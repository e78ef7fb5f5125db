//! Static (torsional) divergence: the wind speed at which the aerodynamic stiffness
//! cancels the structure's, a zero-frequency instability that no flutter search sees
//! (a mode's frequency falls to zero while its damping stays positive: the p-k
//! tracking loses it, the 2-DOF scan runs out of reduced velocities).
//!
//! At zero frequency the self-excited forces keep only their stiffness terms: with
//! omega = K U / B the force matrix's factor rho B^2 omega^2 / 2 is rho U^2 K^2 / 2, so
//! the generalised aerodynamic stiffness is U^2 S, S = sum_s (rho_s / 2) K_s^2 Re A_s I_s,
//! and divergence is the smallest U with det(diag(omega_n^2 m_n) - U^2 S) = 0. Of A only
//! the torsion column acts: a static rotation changes the angle of attack (K^2 P3, K^2 H3,
//! K^2 A3 tend to the static coefficients' slopes as K -> 0), a static translation
//! changes neither the angle nor the wind, so the other columns (K^2 H4, K^2 A4, ...)
//! tend to zero; at a finite K they do not, and read there they would couple a soft
//! heave mode that has no static counterpart (3 % on the plate at f_h 0.1 Hz, v_r 60).
//! Each strip's slopes are read at its table's largest reduced velocity, the nearest to
//! the static limit a table has, unless the strip has the static coefficients' slopes
//! measured in a static test ([`StaticSlopes`]): those are the limit itself.

use super::Aeroelastic;
use crate::aero::AeroError;
use crate::aero::derivatives::DerivativeTable;
use crate::aero::records::Section;
use crate::aero::theodorsen::flat_plate_derivatives;
use crate::dynamics::bridge::{StripSpec, assemble};
use crate::dynamics::modal::{ModalInput, ModalStructure};
use crate::dynamics::scanlan::ScanlanTable;
use crate::dynamics::structure::Modal;
use faer::Mat;
use std::f64::consts::PI;

/// A static divergence of the structure in the wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// U_div (m/s).
    pub wind_speed: f64,
    /// The reduced velocity the moment's stiffness derivative was read at: the table's
    /// largest (with several strips, the smallest of their largest); `None` when every
    /// strip's static moment slope was given ([`StaticSlopes`]).
    pub reduced_velocity: Option<f64>,
}

/// The slopes (per rad, at the deck's mean angle) of a section's static coefficients
/// measured in a static test, in the API's conventions: C_D = D / (0.5 rho U^2 B), C_L =
/// L / (0.5 rho U^2 B) with lift positive downward, C_M = M / (0.5 rho U^2 B^2) nose-up
/// (the flat plate about mid-chord: lift -2 pi, moment pi / 2). They are the stiffness
/// derivatives' static limit (K^2 P3, K^2 H3, K^2 A3 as K -> 0), so with them divergence
/// is read where it happens instead of at a table's largest reduced velocity (on the
/// plate 15 % late at v_r 17). Validated on construction: every slope finite and at most
/// [`MAX_SLOPE`] in magnitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSlopes {
    moment: f64,
    lift: Option<f64>,
    drag: Option<f64>,
}

/// The largest static slope (per rad) taken: far above any deck's (the plate's lift
/// slope is 2 pi), low enough that the static stiffness stays a finite number (the
/// schema of `StaticSlopesDto` states the same bounds).
pub const MAX_SLOPE: f64 = 1e3;

impl StaticSlopes {
    /// dC_M/da, and dC_L/da and dC_D/da when measured (each `None` is read from the
    /// table as without slopes: they act only through modes that move vertically or
    /// laterally where they twist). `path` names the slopes in errors (e.g.
    /// `static_slopes`).
    pub fn new(
        moment: f64,
        lift: Option<f64>,
        drag: Option<f64>,
        path: &str,
    ) -> Result<Self, AeroError> {
        for (name, v) in [("moment", Some(moment)), ("lift", lift), ("drag", drag)] {
            if let Some(v) = v.filter(|v| v.is_nan() || v.abs() > MAX_SLOPE) {
                return Err(AeroError::invalid(
                    format!("{path}/{name}"),
                    format!(
                        "{v} is not a slope per rad of at most {MAX_SLOPE} in magnitude (a deck's are of order 1-10)"
                    ),
                ));
            }
        }
        Ok(Self { moment, lift, drag })
    }

    /// The given slope of force row `row` (0 drag, 1 lift, 2 moment), if any.
    fn of(&self, row: usize) -> Option<f64> {
        [self.drag, self.lift, Some(self.moment)][row]
    }
}

/// The torsion column of the force matrix (columns p, h, a).
const TORSION: usize = 2;

/// An eigenvalue of diag(k)^-1 S counts as real when its imaginary part is below this
/// share of its modulus (a complex pair is no divergence: the static problem has none).
const REAL: f64 = 1e-9;

impl Aeroelastic {
    /// The lowest static divergence speed, when the tables' stiffness terms make one.
    pub fn divergence(&self) -> Option<Divergence> {
        let n = self.modes();
        let mut s = Mat::<f64>::zeros(n, n);
        let mut read_at: Option<f64> = None;
        for strip in &self.strips {
            let v_r = strip.curves.range()[1];
            let given = strip.static_slopes;
            if given.is_none() {
                read_at = Some(read_at.map_or(v_r, |r| r.min(v_r)));
            }
            let k = 2.0 * PI / v_r;
            let a = strip.curves.force_matrix(v_r, strip.width);
            for (ai, row) in a.iter().enumerate() {
                // The row's force per unit pitch over rho U^2 / 2: K^2 Re A read at v_r,
                // or the given slope times the chord (B^2 for the moment, as in A).
                let chord = strip.width.powi(if ai == TORSION { 2 } else { 1 });
                let stiffness = match given.and_then(|g| g.of(ai)) {
                    Some(slope) => slope * chord,
                    None => k * k * row[TORSION].re,
                };
                if stiffness == 0.0 {
                    continue;
                }
                let scale = 0.5 * strip.air_density * stiffness;
                for (idx, ik) in strip.integrals.of(ai, TORSION).iter().enumerate() {
                    s[(idx / n, idx % n)] += scale * ik;
                }
            }
        }
        // diag(k)^-1 S: each row over its mode's stiffness omega^2 m.
        for (i, m) in self.structure.modes.iter().enumerate() {
            let k = m.omega * m.omega * m.mass;
            for j in 0..n {
                s[(i, j)] /= k;
            }
        }
        let lambda = s
            .eigenvalues()
            .ok()?
            .into_iter()
            .filter(|l| l.re > 0.0 && l.im.abs() <= REAL * l.norm())
            .map(|l| l.re)
            .fold(0.0, f64::max);
        (lambda > 0.0).then(|| Divergence {
            wind_speed: 1.0 / lambda.sqrt(),
            reduced_velocity: read_at,
        })
    }
}

/// The divergence of a 2-DOF section (`structure`) under `table`, or under its static
/// moment slope where given (`slopes`; the 2-DOF section has no lateral motion, and its
/// heave no twist: only the moment acts).
pub fn section_divergence(
    table: &DerivativeTable,
    section: &Section,
    structure: &Modal,
    slopes: Option<StaticSlopes>,
) -> Result<Option<Divergence>, AeroError> {
    let modal = ModalInput::from(&ModalStructure::from(structure));
    let strip = StripSpec {
        static_slopes: slopes,
        ..StripSpec::whole(ScanlanTable::from(table), section.clone())
    };
    Ok(assemble(&modal, &[strip])?.system.divergence())
}

/// How far a divergence read at `v_r` lies above the static limit on Theodorsen's plate
/// (as a share, 0 where the reading is not above it): the plate's moment slope K^2 A3
/// rises towards pi / 2 as K -> 0, so a reading at a finite v_r finds divergence late
/// (by 15 % at v_r 17, 5 % at 60, 0.3 % at 1000). A scale of the reading's reach, not a
/// correction: another section's slope can rise less, or more.
pub fn plate_excess(v_r: f64) -> f64 {
    let k = 2.0 * PI / v_r;
    let slope = k * k * flat_plate_derivatives(v_r).A3;
    if slope > 0.0 {
        ((PI / 2.0 / slope).sqrt() - 1.0).max(0.0)
    } else {
        0.0
    }
}

/// What a flutter answer says of a divergence that may come first: below the critical
/// speed `critical` (m/s), or within the reading's reach of it ([`plate_excess`]), or
/// with no flutter found; `None` when it lies beyond that reach above U_cr.
pub fn divergence_warning(d: &Divergence, critical: Option<f64>) -> Option<String> {
    let excess = d.reduced_velocity.map_or(0.0, plate_excess);
    let lower = d.wind_speed / (1.0 + excess);
    let at = match critical {
        Some(u) if u < lower => return None,
        Some(u) if u < d.wind_speed => {
            format!("above the critical speed {u:.2} m/s but within the reading's reach of it")
        }
        Some(u) => format!("below the critical speed {u:.2} m/s"),
        None => "where the search found no flutter speed".to_string(),
    };
    let first = format!(
        "static divergence at {:.2} m/s, {at}: the wind's stiffness cancels the structure's (no oscillation: a flutter search does not see it)",
        d.wind_speed
    );
    Some(match d.reduced_velocity {
        Some(v_r) => format!(
            "{first}. Read from the stiffness derivatives at v_r {v_r:.1}, the table's largest, as quasi-static; the static limit (v_r -> infinity) can lie lower: on Theodorsen's plate a reading there is {:.1} % above it. Confirm with the static moment coefficient's slope (static_slopes)",
            100.0 * excess
        ),
        None => format!("{first}, from the given static moment slopes"),
    })
}

#[cfg(test)]
#[path = "divergence_tests.rs"]
mod tests;
