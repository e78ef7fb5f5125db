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
//! the static limit a table has.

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
    /// The reduced velocity the stiffness derivatives were read at: the table's largest
    /// (with several strips, the smallest of their largest).
    pub reduced_velocity: f64,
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
        let mut read_at = f64::INFINITY;
        for strip in &self.strips {
            let v_r = strip.curves.range()[1];
            read_at = read_at.min(v_r);
            let k = 2.0 * PI / v_r;
            let scale = 0.5 * strip.air_density * k * k;
            let a = strip.curves.force_matrix(v_r, strip.width);
            for (ai, row) in a.iter().enumerate() {
                let slope = row[TORSION].re;
                if slope == 0.0 {
                    continue;
                }
                for (idx, ik) in strip.integrals.of(ai, TORSION).iter().enumerate() {
                    s[(idx / n, idx % n)] += scale * slope * ik;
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
        (lambda > 0.0 && read_at.is_finite()).then(|| Divergence {
            wind_speed: 1.0 / lambda.sqrt(),
            reduced_velocity: read_at,
        })
    }
}

/// The divergence of a 2-DOF section (`structure`) under `table`.
pub fn section_divergence(
    table: &DerivativeTable,
    section: &Section,
    structure: &Modal,
) -> Result<Option<Divergence>, AeroError> {
    let modal = ModalInput::from(&ModalStructure::from(structure));
    let strip = StripSpec::whole(ScanlanTable::from(table), section.clone());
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
    let excess = plate_excess(d.reduced_velocity);
    let lower = d.wind_speed / (1.0 + excess);
    let at = match critical {
        Some(u) if u < lower => return None,
        Some(u) if u < d.wind_speed => {
            format!("above the critical speed {u:.2} m/s but within the reading's reach of it")
        }
        Some(u) => format!("below the critical speed {u:.2} m/s"),
        None => "where the search found no flutter speed".to_string(),
    };
    Some(format!(
        "static divergence at {:.2} m/s, {at}: the wind's stiffness cancels the structure's (no oscillation: a flutter search does not see it). Read from the stiffness derivatives at v_r {:.1}, the table's largest, as quasi-static; the static limit (v_r -> infinity) can lie lower: on Theodorsen's plate a reading there is {:.1} % above it. Confirm with the static moment coefficient's slope",
        d.wind_speed,
        d.reduced_velocity,
        100.0 * excess
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn structure(f_h: f64, f_a: f64) -> Modal {
        Modal {
            mass: 22740.0,
            inertia: 2.47e6,
            omega_h: 2.0 * PI * f_h,
            omega_a: 2.0 * PI * f_a,
            zeta_h: 0.0,
            zeta_a: 0.0,
        }
    }

    fn plate() -> Section {
        Section {
            width: 31.0,
            air_density: 1.2,
            description: None,
        }
    }

    /// The plate's static limit: the moment about mid-chord of the quarter-chord lift,
    /// C_M = (pi / 2) a, against the torsional stiffness I omega_a^2.
    fn plate_limit(s: &Modal) -> f64 {
        (4.0 * s.inertia * s.omega_a.powi(2) / (PI * 1.2 * 31.0f64.powi(2))).sqrt()
    }

    fn plate_table(top: f64) -> DerivativeTable {
        let v: Vec<f64> = (0..40)
            .map(|i| 2.0 + (top - 2.0) * f64::from(i) / 39.0)
            .collect();
        DerivativeTable::flat_plate(&v).unwrap()
    }

    /// Theodorsen's plate on a low torsional frequency (f_a 0.1 Hz below f_h 0.278 Hz: no
    /// flutter in the scan): divergence at the plate's static limit, 32.81 m/s, as far
    /// above it as [`plate_excess`] says of the reading's v_r (the heave column acting
    /// not, the torsion's alone decides: to rounding).
    #[test]
    fn the_plate_diverges_where_its_static_moment_slope_says() {
        let s = structure(0.278, 0.1);
        let limit = plate_limit(&s);
        assert!((limit - 32.81).abs() < 0.01, "{limit}");
        for top in [17.0, 60.0, 1000.0] {
            let d = section_divergence(&plate_table(top), &plate(), &s)
                .unwrap()
                .unwrap();
            assert_eq!(d.reduced_velocity, top);
            let excess = d.wind_speed / limit - 1.0;
            let want = plate_excess(top);
            assert!(
                (excess - want).abs() < 1e-12,
                "v_r {top}: {excess} against {want}"
            );
        }
        assert!(plate_excess(1000.0) < 0.004 && plate_excess(17.0) > 0.14);
    }

    /// One stiffness term alone (A3, constant over v_r): U^2 = I omega_a^2 / (rho / 2
    /// K^2 B^2 A3) at the table's largest v_r, to rounding.
    #[test]
    fn one_moment_slope_gives_the_closed_form() {
        let v: Vec<f64> = vec![4.0, 6.0, 8.0, 10.0];
        let zero = vec![0.0; 4];
        let t = DerivativeTable {
            reduced_velocity: v,
            H1: zero.clone(),
            H2: zero.clone(),
            H3: zero.clone(),
            H4: zero.clone(),
            A1: zero.clone(),
            A2: zero.clone(),
            A3: vec![2.0; 4],
            A4: zero,
        };
        let s = structure(0.1, 0.278);
        let k = 2.0 * PI / 10.0;
        let want = (s.inertia * s.omega_a.powi(2) / (0.6 * k * k * 31.0f64.powi(2) * 2.0)).sqrt();
        let d = section_divergence(&t, &plate(), &s).unwrap().unwrap();
        assert!(
            (d.wind_speed / want - 1.0).abs() < 1e-12,
            "{} against {want}",
            d.wind_speed
        );
        // A negative slope stiffens the section: no divergence.
        let mut t = t;
        t.A3 = vec![-2.0; 4];
        assert_eq!(section_divergence(&t, &plate(), &s).unwrap(), None);
        // The heave column does not act: a static translation makes no static force.
        t.A3 = vec![0.0; 4];
        t.H4 = vec![50.0; 4];
        t.A4 = vec![50.0; 4];
        assert_eq!(section_divergence(&t, &plate(), &s).unwrap(), None);
    }

    /// A bridge's torsion mode of shape sin(pi x / L), its generalised mass I L / 2: the
    /// section's divergence (the span integral of the shape squared cancels), over one
    /// strip or two that halve the span; to the span integrals' quadrature.
    #[test]
    fn a_torsion_mode_diverges_as_its_section() {
        let s = structure(0.278, 0.1);
        let table = plate_table(60.0);
        let section = section_divergence(&table, &plate(), &s).unwrap().unwrap();
        let l = 1000.0;
        let nodes: Vec<f64> = (0..=200).map(|i| l * f64::from(i) / 200.0).collect();
        let shape: Vec<f64> = nodes.iter().map(|x| (PI * x / l).sin()).collect();
        let mode = |f: f64, m: f64, vertical: bool| crate::dynamics::modal::ModeInput {
            frequency: f,
            damping_ratio: 0.0,
            generalized_mass: m,
            lateral: None,
            vertical: vertical.then(|| shape.clone()),
            torsion: (!vertical).then(|| shape.clone()),
        };
        let modal = ModalInput {
            nodes,
            modes: vec![
                mode(0.278, s.mass * l / 2.0, true),
                mode(0.1, s.inertia * l / 2.0, false),
            ],
        };
        let table = ScanlanTable::from(&table);
        let whole = StripSpec::whole(table.clone(), plate());
        let halves: Vec<StripSpec> = [[0.0, l / 2.0], [l / 2.0, l]]
            .into_iter()
            .map(|span| StripSpec {
                span: Some(span),
                ..whole.clone()
            })
            .collect();
        for strips in [vec![whole.clone()], halves] {
            let d = assemble(&modal, &strips)
                .unwrap()
                .system
                .divergence()
                .unwrap();
            let rel = d.wind_speed / section.wind_speed - 1.0;
            assert!(
                rel.abs() < 1e-4,
                "{} against {}",
                d.wind_speed,
                section.wind_speed
            );
        }
    }

    #[test]
    fn the_warning_says_when_divergence_may_come_first() {
        let d = Divergence {
            wind_speed: 40.0,
            reduced_velocity: 17.0,
        };
        // The plate's reading at v_r 17 is ~15 % high: the reach is 40 / 1.15 ~ 34.8.
        assert!(divergence_warning(&d, None).unwrap().contains("no flutter"));
        assert!(
            divergence_warning(&d, Some(45.0))
                .unwrap()
                .contains("below the critical")
        );
        assert!(
            divergence_warning(&d, Some(37.0))
                .unwrap()
                .contains("reach")
        );
        assert_eq!(divergence_warning(&d, Some(30.0)), None);
    }
}
