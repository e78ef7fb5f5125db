//! The 2-DOF structure of a deck section: heave and pitch with viscous damping.

use crate::aero::AeroError;
use crate::aero::error::positive;
use std::f64::consts::PI;

/// Sectional properties, per unit span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Structure {
    /// Mass m (kg/m).
    pub mass: f64,
    /// Mass moment of inertia I (kg m^2/m).
    pub inertia: f64,
    /// Heave natural frequency f_h (Hz).
    pub heave_frequency: f64,
    /// Pitch natural frequency f_a (Hz).
    pub pitch_frequency: f64,
    /// Damping ratio of both modes (viscous), in [0, 1).
    pub damping_ratio: f64,
    /// Heave damping ratio, overriding `damping_ratio`.
    pub heave_damping_ratio: Option<f64>,
    /// Pitch damping ratio, overriding `damping_ratio`.
    pub pitch_damping_ratio: Option<f64>,
}

/// The checked structure in angular form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modal {
    /// m.
    pub mass: f64,
    /// I.
    pub inertia: f64,
    /// omega_h (rad/s).
    pub omega_h: f64,
    /// omega_a (rad/s).
    pub omega_a: f64,
    /// zeta_h.
    pub zeta_h: f64,
    /// zeta_a.
    pub zeta_a: f64,
}

/// Checks a viscous damping ratio: finite, in [0, 1).
pub(crate) fn ratio(path: &str, z: f64) -> Result<f64, AeroError> {
    if z.is_finite() && (0.0..1.0).contains(&z) {
        Ok(z)
    } else {
        Err(AeroError::invalid(
            path,
            format!("must be a damping ratio in [0, 1), got {z}"),
        ))
    }
}

impl Structure {
    /// The reference deck of the flat-plate benchmark (B = 31 m): m = 22,740 kg/m,
    /// I = 2.47e6 kg m^2/m, f_h = 0.100 Hz, f_a = 0.278 Hz, with viscous damping `zeta`
    /// on both modes (Theodorsen flutter at 77.31 m/s for zeta 0, 79.08 m/s for 1 %).
    pub fn reference_deck(zeta: f64) -> Self {
        Self {
            mass: 22_740.0,
            inertia: 2.47e6,
            heave_frequency: 0.100,
            pitch_frequency: 0.278,
            damping_ratio: zeta,
            heave_damping_ratio: None,
            pitch_damping_ratio: None,
        }
    }

    /// Validates (`path` prefixes field names) into the modal form.
    pub fn modal(&self, path: &str) -> Result<Modal, AeroError> {
        let f = |name: &str| format!("{path}/{name}");
        let zeta = ratio(&f("damping_ratio"), self.damping_ratio)?;
        Ok(Modal {
            mass: positive(&f("mass"), self.mass)?,
            inertia: positive(&f("inertia"), self.inertia)?,
            omega_h: 2.0 * PI * positive(&f("heave_frequency"), self.heave_frequency)?,
            omega_a: 2.0 * PI * positive(&f("pitch_frequency"), self.pitch_frequency)?,
            zeta_h: self
                .heave_damping_ratio
                .map_or(Ok(zeta), |z| ratio(&f("heave_damping_ratio"), z))?,
            zeta_a: self
                .pitch_damping_ratio
                .map_or(Ok(zeta), |z| ratio(&f("pitch_damping_ratio"), z))?,
        })
    }
}
