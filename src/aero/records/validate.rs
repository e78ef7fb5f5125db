//! Validation of a request's record into a [`Record`]: every field checked by name, the
//! missing velocities, accelerations and frequency estimated (and checked too).

use super::{MAX_DT, MIN_DT, MIN_SAMPLES, MotionHistory, Record, RecordInput, RecordKind, Section};
use crate::aero::calculus::{derivative, dominant_frequency};
use crate::aero::error::{AeroError, MAX_WIND_SPEED, finite_all, positive, positive_at_most};

/// The fields of one motion's history in a record: names (for errors) and values.
struct HistoryFields<'a> {
    names: [&'static str; 3],
    displacement: &'a [f64],
    velocity: Option<&'a Vec<f64>>,
    acceleration: Option<&'a Vec<f64>>,
}

/// `v` at `path` has the record's `n` samples (those of its field `reference`), all finite.
fn same_length(path: &str, v: &[f64], n: usize, reference: &str) -> Result<(), AeroError> {
    if v.len() != n {
        return Err(AeroError::invalid(
            path,
            format!("has {} samples but {reference} has {n}", v.len()),
        ));
    }
    finite_all(path, v)
}

impl RecordInput {
    /// Validates record `index` of a section into a [`Record`].
    pub fn validate(&self, index: usize, section: &Section) -> Result<Record, AeroError> {
        let p = |f: &str| format!("records/{index}/{f}");
        let kind = match self.motion.as_str() {
            "heave" => RecordKind::Heave,
            "pitch" => RecordKind::Pitch,
            "coupled" => RecordKind::Coupled,
            other => {
                return Err(AeroError::invalid(
                    p("motion"),
                    format!(
                        "unknown motion {other:?}: expected \"heave\", \"pitch\" or \"coupled\""
                    ),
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
        self.no_fields_of_the_other_kind(kind, &p)?;
        let empty = Vec::new();
        let (heave, pitch) = match kind {
            RecordKind::Coupled => {
                let h = self.heave.as_ref().unwrap_or(&empty);
                let n = h.len();
                let heave = self.history(index, dt, n, &self.coupled_fields(true, h))?;
                let a = self.pitch.as_ref().ok_or_else(|| {
                    AeroError::invalid(
                        p("pitch"),
                        "missing: a coupled record gives heave and pitch",
                    )
                })?;
                let pitch = self.history(index, dt, n, &self.coupled_fields(false, a))?;
                (heave, pitch)
            }
            single => {
                let n = self.displacement.len();
                let fields = HistoryFields {
                    names: ["displacement", "velocity", "acceleration"],
                    displacement: &self.displacement,
                    velocity: self.velocity.as_ref(),
                    acceleration: self.acceleration.as_ref(),
                };
                let moved = self.history(index, dt, n, &fields)?;
                let rest = MotionHistory::zeros(n);
                match single {
                    RecordKind::Heave => (moved, rest),
                    _ => (rest, moved),
                }
            }
        };
        let n = heave.displacement.len();
        let reference = if kind == RecordKind::Coupled {
            "heave"
        } else {
            "displacement"
        };
        let (cl, cm) = self.coefficients(index, section, u, n, reference)?;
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
            None => {
                let (main, other) = match kind {
                    RecordKind::Heave => (&heave, None),
                    RecordKind::Pitch => (&pitch, None),
                    RecordKind::Coupled => (&pitch, Some(&heave)),
                };
                dominant_frequency(&main.displacement, dt)
                    .or_else(|| other.and_then(|h| dominant_frequency(&h.displacement, dt)))
                    .ok_or_else(|| {
                        let (field, what) = match kind {
                            RecordKind::Coupled => ("pitch", "and heave are both constant"),
                            _ => ("displacement", "is constant"),
                        };
                        AeroError::invalid(
                            p(field),
                            format!("{what}: no oscillation to learn from"),
                        )
                    })?
            }
        };
        Ok(Record {
            kind,
            wind_speed: u,
            dt,
            heave,
            pitch,
            cl,
            cm,
            frequency,
        })
    }

    /// A coupled record has no `displacement` (`velocity`, `acceleration`); a
    /// single-motion record none of the coupled fields.
    fn no_fields_of_the_other_kind(
        &self,
        kind: RecordKind,
        p: &dyn Fn(&str) -> String,
    ) -> Result<(), AeroError> {
        let coupled = [
            ("heave", self.heave.is_some()),
            ("heave_velocity", self.heave_velocity.is_some()),
            ("heave_acceleration", self.heave_acceleration.is_some()),
            ("pitch", self.pitch.is_some()),
            ("pitch_velocity", self.pitch_velocity.is_some()),
            ("pitch_acceleration", self.pitch_acceleration.is_some()),
        ];
        let single = [
            ("displacement", !self.displacement.is_empty()),
            ("velocity", self.velocity.is_some()),
            ("acceleration", self.acceleration.is_some()),
        ];
        let (wrong, why) = match kind {
            RecordKind::Coupled => (
                &single[..],
                "a coupled record gives heave and pitch (and their heave_/pitch_ velocities and accelerations) instead",
            ),
            _ => (
                &coupled[..],
                "belongs to coupled records: a single-motion record gives displacement (velocity, acceleration)",
            ),
        };
        match wrong.iter().find(|(_, given)| *given) {
            Some((name, _)) => Err(AeroError::invalid(p(name), why)),
            None => Ok(()),
        }
    }

    fn coupled_fields<'a>(&'a self, heave: bool, x: &'a [f64]) -> HistoryFields<'a> {
        if heave {
            HistoryFields {
                names: ["heave", "heave_velocity", "heave_acceleration"],
                displacement: x,
                velocity: self.heave_velocity.as_ref(),
                acceleration: self.heave_acceleration.as_ref(),
            }
        } else {
            HistoryFields {
                names: ["pitch", "pitch_velocity", "pitch_acceleration"],
                displacement: x,
                velocity: self.pitch_velocity.as_ref(),
                acceleration: self.pitch_acceleration.as_ref(),
            }
        }
    }

    /// One motion's history of `n` samples (the record's length, set by its first
    /// history), its derivatives estimated when absent.
    fn history(
        &self,
        index: usize,
        dt: f64,
        n: usize,
        f: &HistoryFields<'_>,
    ) -> Result<MotionHistory, AeroError> {
        let p = |name: &str| format!("records/{index}/{name}");
        let [x_name, v_name, a_name] = f.names;
        let x = f.displacement;
        if x.len() < MIN_SAMPLES {
            return Err(AeroError::invalid(
                p(x_name),
                format!("has {} samples; at least {MIN_SAMPLES} are needed", x.len()),
            ));
        }
        let first = if x_name == "pitch" { "heave" } else { x_name };
        let same_len = |name: &str, v: &[f64]| same_length(&p(name), v, n, first);
        same_len(x_name, x)?;
        // Estimated derivatives are checked too: extreme (if individually valid) values
        // can still overflow or underflow them.
        let derived = |name: &str, given: Option<&Vec<f64>>, order: usize| match given {
            Some(v) => same_len(name, v).map(|_| v.clone()),
            None => {
                let v = derivative(x, dt, order);
                finite_all(&p(name), &v).map_err(|_| {
                    AeroError::invalid(
                        p(name),
                        format!(
                            "estimated {name} is not finite: dt is too small for this displacement"
                        ),
                    )
                })?;
                Ok(v)
            }
        };
        Ok(MotionHistory {
            velocity: derived(v_name, f.velocity, 1)?,
            acceleration: derived(a_name, f.acceleration, 2)?,
            displacement: x.to_vec(),
        })
    }

    /// C_L and C_M of `n` samples, from exactly one force pair.
    fn coefficients(
        &self,
        index: usize,
        section: &Section,
        u: f64,
        n: usize,
        reference: &str,
    ) -> Result<(Vec<f64>, Vec<f64>), AeroError> {
        let p = |f: &str| format!("records/{index}/{f}");
        let same_len = |name: &str, v: &[f64]| same_length(&p(name), v, n, reference);
        match (&self.lift, &self.moment, &self.cl, &self.cm) {
            (Some(l), Some(m), None, None) => {
                same_len("lift", l)?;
                same_len("moment", m)?;
                let (ls, ms) = (section.lift_scale(u), section.moment_scale(u));
                Ok((
                    l.iter().map(|v| v / ls).collect(),
                    m.iter().map(|v| v / ms).collect(),
                ))
            }
            (None, None, Some(l), Some(m)) => {
                same_len("cl", l)?;
                same_len("cm", m)?;
                Ok((l.clone(), m.clone()))
            }
            (None, None, None, None) => Err(AeroError::invalid(
                p("lift"),
                "no forces: give either lift and moment, or cl and cm",
            )),
            _ if (self.lift.is_some() || self.moment.is_some())
                && (self.cl.is_some() || self.cm.is_some()) =>
            {
                Err(AeroError::invalid(
                    p("cl"),
                    "both force pairs given: give either lift and moment, or cl and cm, not both",
                ))
            }
            (l, _, c, _) => {
                let missing = match (l.is_some(), c.is_some()) {
                    (true, _) => "moment",
                    (_, true) => "cm",
                    _ if self.moment.is_some() => "lift",
                    _ => "cl",
                };
                Err(AeroError::invalid(
                    p(missing),
                    "missing: forces come in pairs (lift with moment, cl with cm)",
                ))
            }
        }
    }
}
