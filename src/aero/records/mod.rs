//! Deck sections and forced-oscillation records: the request form, the valid form (its
//! validation in `validate`), and the paper's sampling options (`sampling`).

use super::error::{AeroError, MAX_AIR_DENSITY, MAX_WIDTH, positive_at_most};

mod sampling;
mod validate;

pub use sampling::Sampling;

/// A deck cross-section.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Chord width B (m).
    pub width: f64,
    /// Air density rho (kg/m^3).
    pub air_density: f64,
    /// Free text.
    pub description: Option<String>,
}

impl Section {
    /// Checks B and rho (`path` prefixes the field names in errors; empty: none).
    pub fn validate(&self, path: &str) -> Result<(), AeroError> {
        let field = |name: &str| {
            if path.is_empty() {
                name.to_string()
            } else {
                format!("{path}/{name}")
            }
        };
        positive_at_most(&field("width"), self.width, MAX_WIDTH)?;
        positive_at_most(&field("air_density"), self.air_density, MAX_AIR_DENSITY)?;
        Ok(())
    }

    /// Dynamic pressure times width, 0.5 rho U^2 B: lift per unit C_L.
    pub fn lift_scale(&self, u: f64) -> f64 {
        0.5 * self.air_density * u * u * self.width
    }

    /// 0.5 rho U^2 B^2: moment per unit C_M.
    pub fn moment_scale(&self, u: f64) -> f64 {
        self.lift_scale(u) * self.width
    }
}

/// The imposed motion of a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Motion {
    /// Vertical displacement h (m), positive downward.
    Heave,
    /// Rotation a (rad), positive nose-up.
    Pitch,
}

impl Motion {
    /// Both motions, heave first.
    pub const ALL: [Motion; 2] = [Motion::Heave, Motion::Pitch];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Heave => "heave",
            Motion::Pitch => "pitch",
        }
    }

    /// Non-dimensional inputs (x, x', x'') -> features: heave (h/B, h'/U, h''B/U^2),
    /// pitch (a, a'B/U, a''B^2/U^2).
    pub fn features(self, b: f64, u: f64, x: f64, xd: f64, xdd: f64) -> [f64; 3] {
        match self {
            Motion::Heave => [x / b, xd / u, xdd * b / (u * u)],
            Motion::Pitch => [x, xd * b / u, xdd * b * b / (u * u)],
        }
    }
}

/// A record as it arrives: every optional field optional, nothing checked yet.
///
/// A single-motion record (`heave` or `pitch`) gives its history in `displacement` (and
/// optionally `velocity`, `acceleration`); a `coupled` record gives both motions at once
/// in `heave` and `pitch` (and optionally their velocities and accelerations).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordInput {
    /// `heave`, `pitch` or `coupled`.
    pub motion: String,
    /// Wind speed U (m/s).
    pub wind_speed: f64,
    /// Sampling interval (s).
    pub dt: f64,
    /// Displacement of a single-motion record (m for heave, rad for pitch).
    pub displacement: Vec<f64>,
    /// Velocity; estimated when absent.
    pub velocity: Option<Vec<f64>>,
    /// Acceleration; estimated when absent.
    pub acceleration: Option<Vec<f64>>,
    /// h(t) (m) of a coupled record.
    pub heave: Option<Vec<f64>>,
    /// h'(t) of a coupled record; estimated when absent.
    pub heave_velocity: Option<Vec<f64>>,
    /// h''(t) of a coupled record; estimated when absent.
    pub heave_acceleration: Option<Vec<f64>>,
    /// a(t) (rad) of a coupled record.
    pub pitch: Option<Vec<f64>>,
    /// a'(t) of a coupled record; estimated when absent.
    pub pitch_velocity: Option<Vec<f64>>,
    /// a''(t) of a coupled record; estimated when absent.
    pub pitch_acceleration: Option<Vec<f64>>,
    /// Lift (N/m), with `moment`; or give `cl`, `cm`.
    pub lift: Option<Vec<f64>>,
    /// Moment (N m/m).
    pub moment: Option<Vec<f64>>,
    /// Lift coefficient L / (0.5 rho U^2 B).
    pub cl: Option<Vec<f64>>,
    /// Moment coefficient M / (0.5 rho U^2 B^2).
    pub cm: Option<Vec<f64>>,
    /// Oscillation frequency (Hz); estimated from the displacement spectrum (of pitch for
    /// a coupled record, of heave when pitch is constant) when absent.
    pub frequency: Option<f64>,
}

/// Largest sampling interval accepted (s).
pub const MAX_DT: f64 = 1.0e3;
/// Smallest sampling interval accepted (s).
pub const MIN_DT: f64 = 1.0e-9;

/// Fewest samples a record may have: the derivative stencils need 7, and a frequency
/// estimate from fewer than ~2 cycles of 8 points is meaningless.
pub const MIN_SAMPLES: usize = 16;

/// Which motions a record imposes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RecordKind {
    /// Heave only (pitch zero).
    Heave,
    /// Pitch only (heave zero).
    Pitch,
    /// Both at once.
    Coupled,
}

impl RecordKind {
    /// The motion of a single-motion record.
    pub fn single(self) -> Option<Motion> {
        match self {
            RecordKind::Heave => Some(Motion::Heave),
            RecordKind::Pitch => Some(Motion::Pitch),
            RecordKind::Coupled => None,
        }
    }

    /// Whether the record moves in `m`.
    pub fn moves(self, m: Motion) -> bool {
        self.single().is_none_or(|s| s == m)
    }
}

/// One motion's history: displacement, velocity, acceleration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionHistory {
    /// x.
    pub displacement: Vec<f64>,
    /// x'.
    pub velocity: Vec<f64>,
    /// x''.
    pub acceleration: Vec<f64>,
}

impl MotionHistory {
    fn zeros(n: usize) -> Self {
        Self {
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
        }
    }
}

/// A validated record: complete motion state of both motions (zero for the one a
/// single-motion record does not move) and force coefficients.
///
/// Invariant: all vectors have the same length >= [`MIN_SAMPLES`], every value is
/// finite, U, dt, frequency > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Which motions it imposes.
    pub kind: RecordKind,
    /// U (m/s).
    pub wind_speed: f64,
    /// dt (s).
    pub dt: f64,
    /// h, h', h''.
    pub heave: MotionHistory,
    /// a, a', a''.
    pub pitch: MotionHistory,
    /// C_L.
    pub cl: Vec<f64>,
    /// C_M.
    pub cm: Vec<f64>,
    /// Oscillation frequency (Hz).
    pub frequency: f64,
}

impl Record {
    /// Samples.
    pub fn len(&self) -> usize {
        self.cl.len()
    }

    /// Never true (see the invariant); for the `len` convention.
    pub fn is_empty(&self) -> bool {
        self.cl.is_empty()
    }

    /// The history of motion `m`.
    pub fn state(&self, m: Motion) -> &MotionHistory {
        match m {
            Motion::Heave => &self.heave,
            Motion::Pitch => &self.pitch,
        }
    }
}
