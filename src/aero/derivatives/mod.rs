//! Scanlan derivatives from a section model: predict forces for harmonic motion at each
//! reduced velocity and fit Scanlan's linear model by least squares (in `fit.rs`).

mod fit;
mod given;

pub use given::{Limits, check_limits};

pub(crate) use fit::{harmonic_fit, scanlan_fit};

use super::calibration::{Calibration, MIN_CALIBRATION_GROUPS};
use super::error::{AeroError, REDUCED_VELOCITY_RANGE, within};
use super::model::{Calibrations, SectionModel};
use super::records::Motion;
use super::theodorsen::Derivatives;
use crate::control::Control;
use crate::elm::Scratch;
use std::f64::consts::PI;

/// Pitch amplitudes accepted by [`extract`] (rad): below, the motion is lost in the
/// model's rounding; above (about 30 degrees), it is no longer small motion.
pub const PITCH_AMPLITUDE_RANGE: [f64; 2] = [1e-6, 0.5];

/// Derivatives versus reduced velocity.
#[derive(Debug, Clone, PartialEq, Default)]
#[allow(non_snake_case, missing_docs)]
pub struct DerivativeTable {
    pub reduced_velocity: Vec<f64>,
    pub H1: Vec<f64>,
    pub H2: Vec<f64>,
    pub H3: Vec<f64>,
    pub H4: Vec<f64>,
    pub A1: Vec<f64>,
    pub A2: Vec<f64>,
    pub A3: Vec<f64>,
    pub A4: Vec<f64>,
}

impl DerivativeTable {
    /// Appends one row.
    pub fn push(&mut self, v_r: f64, d: &Derivatives) {
        self.reduced_velocity.push(v_r);
        self.H1.push(d.H1);
        self.H2.push(d.H2);
        self.H3.push(d.H3);
        self.H4.push(d.H4);
        self.A1.push(d.A1);
        self.A2.push(d.A2);
        self.A3.push(d.A3);
        self.A4.push(d.A4);
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> Derivatives {
        Derivatives {
            H1: self.H1[i],
            H2: self.H2[i],
            H3: self.H3[i],
            H4: self.H4[i],
            A1: self.A1[i],
            A2: self.A2[i],
            A3: self.A3[i],
            A4: self.A4[i],
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.reduced_velocity.len()
    }

    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.reduced_velocity.is_empty()
    }

    /// The columns in the order H1..H4, A1..A4, with names.
    pub fn columns(&self) -> [(&'static str, &Vec<f64>); 8] {
        [
            ("H1", &self.H1),
            ("H2", &self.H2),
            ("H3", &self.H3),
            ("H4", &self.H4),
            ("A1", &self.A1),
            ("A2", &self.A2),
            ("A3", &self.A3),
            ("A4", &self.A4),
        ]
    }
}

impl DerivativeTable {
    /// Theodorsen's flat-plate derivatives at each reduced velocity.
    pub fn flat_plate(reduced_velocities: &[f64]) -> Result<Self, AeroError> {
        check_reduced_velocities(reduced_velocities)?;
        let mut table = Self::default();
        for &v in reduced_velocities {
            table.push(v, &super::theodorsen::flat_plate_derivatives(v));
        }
        Ok(table)
    }

    /// Relative errors of the four transfer functions (see
    /// [`Derivatives::transfer_functions`]) against the flat plate (Theodorsen), row by row:
    /// how far a model of a flat plate is from the oracle.
    pub fn flat_plate_errors(&self) -> Vec<[f64; 4]> {
        (0..self.len())
            .map(|i| {
                let v = self.reduced_velocity[i];
                let kk = 2.0 * PI / v;
                let got = self.row(i).transfer_functions(kk);
                let want = super::theodorsen::flat_plate_derivatives(v).transfer_functions(kk);
                std::array::from_fn(|k| (got[k] - want[k]).norm() / want[k].norm())
            })
            .collect()
    }
}

/// R^2 of each least-squares fit, per reduced velocity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitQuality {
    /// C_Lh fit (H1, H4).
    pub lift_heave: Vec<f64>,
    /// C_Mh fit (A1, A4).
    pub moment_heave: Vec<f64>,
    /// C_La fit (H2, H3).
    pub lift_pitch: Vec<f64>,
    /// C_Ma fit (A2, A3).
    pub moment_pitch: Vec<f64>,
}

impl FitQuality {
    /// Appends motion `m`'s two R^2 (lift, moment).
    fn push(&mut self, m: Motion, [lift, moment]: [f64; 2]) {
        let (l, mo) = match m {
            Motion::Heave => (&mut self.lift_heave, &mut self.moment_heave),
            Motion::Pitch => (&mut self.lift_pitch, &mut self.moment_pitch),
        };
        l.push(lift);
        mo.push(moment);
    }

    /// Motion `m`'s two R^2 (lift, moment) at row `i`.
    fn motion(&self, m: Motion, i: usize) -> [f64; 2] {
        match m {
            Motion::Heave => [self.lift_heave[i], self.moment_heave[i]],
            Motion::Pitch => [self.lift_pitch[i], self.moment_pitch[i]],
        }
    }
}

/// The extraction's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Extraction {
    /// The derivatives.
    pub table: DerivativeTable,
    /// Fit quality.
    pub fit_r2: FitQuality,
    /// Amplitudes used (m, rad).
    pub heave_amplitude: f64,
    /// See `heave_amplitude`.
    pub pitch_amplitude: f64,
    /// The 90 % bands (see [`super::calibration`]); absent when a motion model has no
    /// calibration.
    pub bands: Option<Bands>,
    /// Reduced velocities outside the trained ranges.
    pub warnings: Vec<String>,
}

impl Extraction {
    /// The amplitude of motion `m` (m or rad).
    fn amplitude(&self, m: Motion) -> f64 {
        match m {
            Motion::Heave => self.heave_amplitude,
            Motion::Pitch => self.pitch_amplitude,
        }
    }
}

/// Lower and upper limits of each derivative, row by row with the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Bands {
    /// Lower limits.
    pub lower: DerivativeTable,
    /// Upper limits.
    pub upper: DerivativeTable,
    /// Each motion's trained reduced velocities `[heave, pitch]` of the model the bands
    /// were calibrated for; `None` for bands given with a table (their reach is the
    /// table's business). Intervals read near their ends are widened
    /// (`dynamics::interval::EDGE_INTERVAL_FACTOR`).
    pub trained: Option<[[f64; 2]; 2]>,
}

impl Bands {
    /// The bands of `model`'s `table`: each derivative plus and minus its half-width from
    /// the two motions' calibrations at amplitudes `h0` (m) and `a0` (rad), widened
    /// towards the ends of each motion's trained reduced velocities
    /// ([`Calibration::edge_factor`]).
    fn around(
        table: &DerivativeTable,
        model: &SectionModel,
        (heave, pitch): (&Calibration, &Calibration),
        h0: f64,
        a0: f64,
    ) -> Self {
        let (mut lower, mut upper) = (DerivativeTable::default(), DerivativeTable::default());
        for i in 0..table.len() {
            let v = table.reduced_velocity[i];
            let d = table.row(i);
            let mut w = Derivatives::default();
            for (m, c, amp) in [(Motion::Heave, heave, h0), (Motion::Pitch, pitch, a0)] {
                let edge = c.edge_factor(v, model.domain(m).reduced_velocity);
                w.set_motion(m, c.half_width(d.motion(m), v, amp).map(|x| edge * x));
            }
            lower.push(v, &d.offset(&w, -1.0));
            upper.push(v, &d.offset(&w, 1.0));
        }
        Self {
            lower,
            upper,
            trained: Some(model.reduced_velocity_ranges()),
        }
    }
}

impl Derivatives {
    /// The four derivatives of motion `m` in `harmonic_fit`'s order: (H1, H4, A1, A4)
    /// for heave, (H2, H3, A2, A3) for pitch.
    pub fn motion(&self, m: Motion) -> [f64; 4] {
        match m {
            Motion::Heave => [self.H1, self.H4, self.A1, self.A4],
            Motion::Pitch => [self.H2, self.H3, self.A2, self.A3],
        }
    }

    /// Sets the four derivatives of motion `m` from `d` in `harmonic_fit`'s order.
    pub fn set_motion(&mut self, m: Motion, d: [f64; 4]) {
        match m {
            Motion::Heave => [self.H1, self.H4, self.A1, self.A4] = d,
            Motion::Pitch => [self.H2, self.H3, self.A2, self.A3] = d,
        }
    }
}

/// A request's list of reduced velocities: not empty, each in [`REDUCED_VELOCITY_RANGE`].
fn check_reduced_velocities(reduced_velocities: &[f64]) -> Result<(), AeroError> {
    if reduced_velocities.is_empty() {
        return Err(AeroError::invalid(
            "reduced_velocities",
            "must not be empty",
        ));
    }
    for (i, &v) in reduced_velocities.iter().enumerate() {
        within(
            &format!("reduced_velocities/{i}"),
            v,
            REDUCED_VELOCITY_RANGE,
        )?;
    }
    Ok(())
}

/// Points of [`flutter_grid`].
const FLUTTER_GRID_STEPS: usize = 60;

/// The reduced velocities a model's derivatives are extracted at for its flutter answers
/// (the route's, the bridge's, the describing function's): 61 evenly spaced over its
/// trained pitch range.
pub fn flutter_grid(model: &SectionModel) -> Vec<f64> {
    let [lo, hi] = model.pitch.reduced_velocity;
    let n = FLUTTER_GRID_STEPS;
    (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect()
}

/// Extracts H1..H4, A1..A4 at each reduced velocity. Amplitudes default to each motion's
/// reference amplitude ([`crate::aero::model::MotionDomain::reference_amplitude`]). `ctl`
/// is polled (and told the progress) between reduced velocities.
pub fn extract(
    model: &SectionModel,
    reduced_velocities: &[f64],
    heave_amplitude: Option<f64>,
    pitch_amplitude: Option<f64>,
    ctl: Control<'_>,
) -> Result<Extraction, AeroError> {
    let amplitudes = (heave_amplitude, pitch_amplitude);
    extract_reusing(model, reduced_velocities, amplitudes, None, ctl)
}

/// As [`extract`] at amplitudes `(heave, pitch)`, taking a motion's four derivatives
/// from `previous`, an extraction of the same model, where it was extracted at the same
/// reduced velocities and at the same amplitude of that motion: they depend on nothing
/// else (each motion's are fitted to its own forces). The describing function's passes
/// move the heave amplitude only.
pub fn extract_reusing(
    model: &SectionModel,
    reduced_velocities: &[f64],
    (heave_amplitude, pitch_amplitude): (Option<f64>, Option<f64>),
    previous: Option<&Extraction>,
    ctl: Control<'_>,
) -> Result<Extraction, AeroError> {
    check_reduced_velocities(reduced_velocities)?;
    let b = model.section.width;
    // Sanity bounds (the trained range only warns): below 1e-6 the motion is lost in the
    // model's rounding and the fit's normal equations underflow (found by schemathesis:
    // 5e-324 gave NaN); above, h/B > 1 or 30 degrees of pitch is no longer small motion.
    let h0 = match heave_amplitude {
        Some(a) => within("heave_amplitude", a, [1e-6 * b, b])?,
        None => model.heave.reference_amplitude,
    };
    let a0 = match pitch_amplitude {
        Some(a) => within("pitch_amplitude", a, PITCH_AMPLITUDE_RANGE)?,
        None => model.pitch.reference_amplitude,
    };
    let mut table = DerivativeTable::default();
    let mut q = FitQuality::default();
    let mut warnings = Vec::new();
    let mut scratch = Scratch::default();
    let previous = previous.filter(|e| e.table.reduced_velocity == reduced_velocities);
    for (i, &v_r) in reduced_velocities.iter().enumerate() {
        ctl.checkpoint().map_err(|_| AeroError::Cancelled)?;
        ctl.report(i as f64 / reduced_velocities.len() as f64);
        for m in Motion::ALL {
            let d = model.domain(m);
            if v_r < d.reduced_velocity[0] || v_r > d.reduced_velocity[1] {
                warnings.push(format!(
                    "v_r = {v_r} is outside the {} model's trained range [{:.3}, {:.3}]",
                    m.name(),
                    d.reduced_velocity[0],
                    d.reduced_velocity[1]
                ));
            }
        }
        let u = model.heave.mean_wind_speed;
        let mut out = Derivatives::default();
        for m in Motion::ALL {
            let amp = if m == Motion::Heave { h0 } else { a0 };
            let (d, r2) = match previous.filter(|e| e.amplitude(m) == amp) {
                Some(e) => (e.table.row(i).motion(m), e.fit_r2.motion(m, i)),
                None => {
                    let mut forces = |f: &[f64]| model.single(m, f, &mut scratch);
                    harmonic_fit(&mut forces, &model.memory, m, b, u, v_r, amp)
                }
            };
            out.set_motion(m, d);
            q.push(m, r2);
        }
        table.push(v_r, &out);
    }
    // Inside the bounds above this cannot happen for a sound model; never send a NaN on.
    for (name, column) in table.columns() {
        if let Some(i) = column.iter().position(|v| !v.is_finite()) {
            return Err(AeroError::invalid(
                format!("reduced_velocities/{i}"),
                format!("the model's {name} is not finite here"),
            ));
        }
    }
    let bands = match &model.calibration {
        Some(Calibrations { heave: h, pitch: p }) => {
            for (name, c) in [("heave", h), ("pitch", p)] {
                if !c.is_conformal() {
                    warnings.push(format!(
                        "the {name} bands come from {} held-out record groups (fewer than \
                         {MIN_CALIBRATION_GROUPS}): each is the largest held-out error, without the 90 % guarantee",
                        c.groups
                    ));
                }
            }
            Some(Bands::around(&table, model, (h, p), h0, a0))
        }
        None => None,
    };
    Ok(Extraction {
        table,
        bands,
        fit_r2: q,
        heave_amplitude: h0,
        pitch_amplitude: a0,
        warnings,
    })
}
