//! Deck sections and forced-oscillation records: the request form, validation into the
//! valid form, estimation of missing derivatives, and the paper's sampling options.

use super::calculus::{derivative, dominant_frequency};
use super::error::{
    AeroError, MAX_AIR_DENSITY, MAX_WIDTH, MAX_WIND_SPEED, finite_all, positive, positive_at_most,
};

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
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordInput {
    /// `heave` or `pitch`.
    pub motion: String,
    /// Wind speed U (m/s).
    pub wind_speed: f64,
    /// Sampling interval (s).
    pub dt: f64,
    /// Displacement (m for heave, rad for pitch).
    pub displacement: Vec<f64>,
    /// Velocity; estimated when absent.
    pub velocity: Option<Vec<f64>>,
    /// Acceleration; estimated when absent.
    pub acceleration: Option<Vec<f64>>,
    /// Lift (N/m), with `moment`; or give `cl`, `cm`.
    pub lift: Option<Vec<f64>>,
    /// Moment (N m/m).
    pub moment: Option<Vec<f64>>,
    /// Lift coefficient L / (0.5 rho U^2 B).
    pub cl: Option<Vec<f64>>,
    /// Moment coefficient M / (0.5 rho U^2 B^2).
    pub cm: Option<Vec<f64>>,
    /// Oscillation frequency (Hz); estimated from the displacement spectrum when absent.
    pub frequency: Option<f64>,
}

/// Largest sampling interval accepted (s).
pub const MAX_DT: f64 = 1.0e3;
/// Smallest sampling interval accepted (s).
pub const MIN_DT: f64 = 1.0e-9;

/// Fewest samples a record may have: the derivative stencils need 7, and a frequency
/// estimate from fewer than ~2 cycles of 8 points is meaningless.
pub const MIN_SAMPLES: usize = 16;

/// A validated record: complete motion state and force coefficients.
///
/// Invariant: all vectors have the same length >= [`MIN_SAMPLES`], every value is
/// finite, U, dt, frequency > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Motion type.
    pub motion: Motion,
    /// U (m/s).
    pub wind_speed: f64,
    /// dt (s).
    pub dt: f64,
    /// x.
    pub displacement: Vec<f64>,
    /// x'.
    pub velocity: Vec<f64>,
    /// x''.
    pub acceleration: Vec<f64>,
    /// C_L.
    pub cl: Vec<f64>,
    /// C_M.
    pub cm: Vec<f64>,
    /// Oscillation frequency (Hz).
    pub frequency: f64,
}

impl RecordInput {
    /// Validates record `index` of a section into a [`Record`].
    pub fn validate(&self, index: usize, section: &Section) -> Result<Record, AeroError> {
        let p = |f: &str| format!("records/{index}/{f}");
        let motion = match self.motion.as_str() {
            "heave" => Motion::Heave,
            "pitch" => Motion::Pitch,
            other => {
                return Err(AeroError::invalid(
                    p("motion"),
                    format!("unknown motion {other:?}: expected \"heave\" or \"pitch\""),
                ));
            }
        };
        let u = positive_at_most(&p("wind_speed"), self.wind_speed, MAX_WIND_SPEED)?;
        let dt = positive_at_most(&p("dt"), self.dt, MAX_DT)?;
        if dt < MIN_DT {
            return Err(AeroError::invalid(
                p("dt"),
                format!("{dt} s is below the smallest accepted interval {MIN_DT} s"),
            ));
        }
        let n = self.displacement.len();
        if n < MIN_SAMPLES {
            return Err(AeroError::invalid(
                p("displacement"),
                format!("has {n} samples; at least {MIN_SAMPLES} are needed"),
            ));
        }
        finite_all(&p("displacement"), &self.displacement)?;
        let same_len = |name: &str, v: &Vec<f64>| -> Result<(), AeroError> {
            if v.len() != n {
                return Err(AeroError::invalid(
                    p(name),
                    format!("has {} samples but displacement has {n}", v.len()),
                ));
            }
            finite_all(&p(name), v)
        };
        let (cl, cm) = match (&self.lift, &self.moment, &self.cl, &self.cm) {
            (Some(l), Some(m), None, None) => {
                same_len("lift", l)?;
                same_len("moment", m)?;
                let (ls, ms) = (section.lift_scale(u), section.moment_scale(u));
                (
                    l.iter().map(|v| v / ls).collect(),
                    m.iter().map(|v| v / ms).collect(),
                )
            }
            (None, None, Some(l), Some(m)) => {
                same_len("cl", l)?;
                same_len("cm", m)?;
                (l.clone(), m.clone())
            }
            (None, None, None, None) => {
                return Err(AeroError::invalid(
                    p("lift"),
                    "no forces: give either lift and moment, or cl and cm",
                ));
            }
            _ if (self.lift.is_some() || self.moment.is_some())
                && (self.cl.is_some() || self.cm.is_some()) =>
            {
                return Err(AeroError::invalid(
                    p("cl"),
                    "both force pairs given: give either lift and moment, or cl and cm, not both",
                ));
            }
            (l, _, c, _) => {
                let missing = match (l.is_some(), c.is_some()) {
                    (true, _) => "moment",
                    (_, true) => "cm",
                    _ if self.moment.is_some() => "lift",
                    _ => "cl",
                };
                return Err(AeroError::invalid(
                    p(missing),
                    "missing: forces come in pairs (lift with moment, cl with cm)",
                ));
            }
        };
        // Estimated derivatives and frequency are checked too: extreme (if individually
        // valid) values can still overflow or underflow them.
        let derived = |name: &str, v: Vec<f64>| -> Result<Vec<f64>, AeroError> {
            finite_all(&p(name), &v).map_err(|_| {
                AeroError::invalid(
                    p(name),
                    format!(
                        "estimated {name} is not finite: dt is too small for this displacement"
                    ),
                )
            })?;
            Ok(v)
        };
        let velocity = match &self.velocity {
            Some(v) => {
                same_len("velocity", v)?;
                v.clone()
            }
            None => derived("velocity", derivative(&self.displacement, dt, 1))?,
        };
        let acceleration = match &self.acceleration {
            Some(v) => {
                same_len("acceleration", v)?;
                v.clone()
            }
            None => derived("acceleration", derivative(&self.displacement, dt, 2))?,
        };
        let frequency = match self.frequency {
            Some(f) => {
                positive(&p("frequency"), f)?;
                if f >= 0.5 / dt {
                    return Err(AeroError::invalid(
                        p("frequency"),
                        format!(
                            "{f} Hz is at or above the Nyquist frequency {} Hz of dt",
                            0.5 / dt
                        ),
                    ));
                }
                f
            }
            None => dominant_frequency(&self.displacement, dt).ok_or_else(|| {
                AeroError::invalid(
                    p("displacement"),
                    "is constant: no oscillation to learn from",
                )
            })?,
        };
        Ok(Record {
            motion,
            wind_speed: u,
            dt,
            displacement: self.displacement.clone(),
            velocity,
            acceleration,
            cl,
            cm,
            frequency,
        })
    }
}

/// The paper's sampling options, applied to each record before training.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sampling {
    /// Points per cycle N_tp to keep (decimation by a whole stride); all when absent.
    pub points_per_cycle: Option<usize>,
    /// Cycles N_c to keep after the skipped ones; all when absent.
    pub cycles: Option<usize>,
    /// Cycles to skip at the start (CFD start-up transients).
    pub skip_cycles: Option<usize>,
}

impl Sampling {
    /// Checks the values (`path` is the options' location in the request).
    pub fn validate(&self, path: &str) -> Result<(), AeroError> {
        if let Some(n) = self.points_per_cycle
            && !(4..=100_000).contains(&n)
        {
            return Err(AeroError::invalid(
                format!("{path}/points_per_cycle"),
                "must be an integer in 4..=100000",
            ));
        }
        if self.cycles == Some(0) {
            return Err(AeroError::invalid(
                format!("{path}/cycles"),
                "must be an integer >= 1",
            ));
        }
        Ok(())
    }

    /// Indices of the samples of `record` (number `index`) to keep.
    pub fn indices(&self, record: &Record, index: usize) -> Result<Vec<usize>, AeroError> {
        let n = record.displacement.len();
        let per_cycle = 1.0 / (record.frequency * record.dt);
        let stride = match self.points_per_cycle {
            Some(p) => ((per_cycle / p as f64).round() as usize).max(1),
            None => 1,
        };
        // The 1e-9 keeps a whole number of samples per cycle from rounding up by one.
        let start =
            (self.skip_cycles.unwrap_or(0) as f64 * per_cycle * (1.0 - 1e-9)).ceil() as usize;
        let end = match self.cycles {
            Some(c) => (start + (c as f64 * per_cycle).round() as usize).min(n),
            None => n,
        };
        let keep: Vec<usize> = (start..end).step_by(stride).collect();
        if keep.len() < 4 {
            return Err(AeroError::invalid(
                format!("records/{index}"),
                format!(
                    "only {} samples remain after skipping {} cycles and keeping {} points per cycle",
                    keep.len(),
                    self.skip_cycles.unwrap_or(0),
                    self.points_per_cycle
                        .map_or("all".to_string(), |p| p.to_string())
                ),
            ));
        }
        Ok(keep)
    }
}
