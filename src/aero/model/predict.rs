//! Forces for arbitrary motion histories: each motion's inputs along its history (lag
//! states from its dominant frequency), the networks of the form, domain warnings, and
//! the forces' 90 % bands from the calibration.

use super::{Form, MotionDomain, Networks, SectionModel};
use crate::aero::calculus::{derivative, dominant_frequency};
use crate::aero::calibration::{UNIFORM_EDGE_GROWTH, uniform_edge_factor};
use crate::aero::error::{AeroError, MAX_WIND_SPEED, finite_all, positive_at_most};
use crate::aero::memory::history_inputs;
use crate::aero::metrics::rms;
use crate::aero::records::{MAX_DT, MIN_DT, MIN_SAMPLES, Motion};
use crate::aero::training::engine;
use faer::{Mat, Par};
use std::f64::consts::PI;

/// A motion history to predict forces for.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictionInput {
    /// U (m/s).
    pub wind_speed: f64,
    /// dt (s).
    pub dt: f64,
    /// h(t) (m); absent = zero.
    pub heave: Option<Vec<f64>>,
    /// a(t) (rad); absent = zero.
    pub pitch: Option<Vec<f64>>,
}

/// The four components and their sums.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Components {
    /// C_L from heave.
    pub cl_h: Vec<f64>,
    /// C_M from heave.
    pub cm_h: Vec<f64>,
    /// C_L from pitch.
    pub cl_a: Vec<f64>,
    /// C_M from pitch.
    pub cm_a: Vec<f64>,
}

/// Forces predicted for a motion history.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// C_L = C_Lh + C_La.
    pub cl: Vec<f64>,
    /// C_M = C_Mh + C_Ma.
    pub cm: Vec<f64>,
    /// L (N/m).
    pub lift: Vec<f64>,
    /// M (N m/m).
    pub moment: Vec<f64>,
    /// The components.
    pub components: Components,
    /// The forces' 90 % half-widths, when the model has force bands.
    pub bands: Option<ForceBands>,
    /// Where the motion leaves the training domain.
    pub warnings: Vec<String>,
}

/// The 90 % half-widths of a prediction's forces, the same at every sample of the
/// history: each moving motion's calibrated half-widths ([`Calibration::force`]) times
/// the RMS over the history of the coefficient's component from that motion, widened
/// towards the ends of its trained reduced velocities at the history's dominant one
/// ([`uniform_edge_factor`]; a history without one takes the ends' factor), the two
/// motions' combined root-sum-square (their networks' errors are not the same error).
/// They say nothing beyond the trained motion states: the warnings say when a history
/// leaves them.
///
/// [`Calibration::force`]: crate::aero::calibration::Calibration::force
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBands {
    /// C_L's half-width.
    pub cl: f64,
    /// C_M's half-width.
    pub cm: f64,
    /// L's (N/m).
    pub lift: f64,
    /// M's (N m/m).
    pub moment: f64,
}

/// Chord width and wind speed of a history.
#[derive(Clone, Copy)]
struct Sampled {
    b: f64,
    u: f64,
}

impl Networks {
    /// (C_L, C_M) for rows of inputs.
    fn predict(
        &self,
        x: faer::MatRef<'_, f64>,
        par: Par,
        name: &str,
    ) -> Result<(Vec<f64>, Vec<f64>), AeroError> {
        let n = x.nrows();
        let (mut cl, mut cm) = (vec![0.0; n], vec![0.0; n]);
        for m in &self.members {
            let out = m
                .predict(x, par)
                .map_err(engine(format!("predict/{name}")))?;
            for i in 0..n {
                cl[i] += out[(i, 0)];
                cm[i] += out[(i, 1)];
            }
        }
        let k = self.members.len() as f64;
        cl.iter_mut().chain(cm.iter_mut()).for_each(|v| *v /= k);
        Ok((cl, cm))
    }

    /// Rows of `x` outside the training inputs' box (5 % slack on each side).
    fn outside(&self, x: faer::MatRef<'_, f64>) -> usize {
        (0..x.nrows())
            .filter(|&i| {
                (0..x.ncols()).any(|k| {
                    let (lo, hi) = (self.feature_min[k], self.feature_max[k]);
                    let span = (hi - lo).max(f64::MIN_POSITIVE);
                    x[(i, k)] < lo - 0.05 * span || x[(i, k)] > hi + 0.05 * span
                })
            })
            .count()
    }
}

impl MotionDomain {
    /// Warnings for a history `x` of `motion`, of dominant frequency `dominant`, beyond
    /// the trained amplitudes and reduced velocities.
    fn check(
        &self,
        motion: Motion,
        at: Sampled,
        (x, dominant): (&[f64], Option<f64>),
        warnings: &mut Vec<String>,
    ) {
        let Sampled { b, u } = at;
        let name = motion.name();
        let amp = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // 5% slack: amplitudes between trained ones are interpolation, not extrapolation.
        if amp > self.amplitude[1] * 1.05 {
            warnings.push(format!(
                "{name} amplitude {amp:.4e} exceeds the trained range [{:.4e}, {:.4e}]: extrapolation",
                self.amplitude[0], self.amplitude[1]
            ));
        }
        if let Some(f) = dominant {
            let v = u / (f * b);
            if v < self.reduced_velocity[0] * 0.95 || v > self.reduced_velocity[1] * 1.05 {
                warnings.push(format!(
                    "{name} dominant reduced velocity {v:.3} is outside the trained range [{:.3}, {:.3}]",
                    self.reduced_velocity[0], self.reduced_velocity[1]
                ));
            }
        }
    }
}

impl SectionModel {
    /// Forces for arbitrary histories h(t), a(t) at wind speed U.
    pub fn predict(&self, input: &PredictionInput, par: Par) -> Result<Prediction, AeroError> {
        let u = positive_at_most("wind_speed", input.wind_speed, MAX_WIND_SPEED)?;
        let dt = positive_at_most("dt", input.dt, MAX_DT)?;
        if dt < MIN_DT {
            return Err(AeroError::invalid(
                "dt",
                format!("{dt} s is below the smallest accepted interval {MIN_DT} s"),
            ));
        }
        let n = match (&input.heave, &input.pitch) {
            (None, None) => return Err(AeroError::invalid("heave", "give heave, pitch or both")),
            (Some(h), Some(a)) if h.len() != a.len() => {
                return Err(AeroError::invalid(
                    "pitch",
                    format!("has {} samples but heave has {}", a.len(), h.len()),
                ));
            }
            (Some(h), _) => h.len(),
            (None, Some(a)) => a.len(),
        };
        if n < MIN_SAMPLES {
            let field = if input.heave.is_some() {
                "heave"
            } else {
                "pitch"
            };
            return Err(AeroError::invalid(
                field,
                format!("has {n} samples; at least {MIN_SAMPLES} are needed"),
            ));
        }
        let at = Sampled {
            b: self.section.width,
            u,
        };
        let mut warnings: Vec<String> = self.features_warning().into_iter().collect();
        // Per motion, its inputs (zero when absent); lag states start in the steady state
        // of the motion's dominant frequency (none: held at its first sample), which also
        // places the history in the trained reduced velocities and its force band.
        let w = self.memory.width();
        let mut feats = [Mat::zeros(n, w), Mat::zeros(n, w)];
        let mut dominant = [None; 2];
        for (k, m) in Motion::ALL.into_iter().enumerate() {
            let x = match m {
                Motion::Heave => &input.heave,
                Motion::Pitch => &input.pitch,
            };
            if let Some(x) = x {
                finite_all(m.name(), x)?;
                let (xd, xdd) = (derivative(x, dt, 1), derivative(x, dt, 2));
                dominant[k] = dominant_frequency(x, dt);
                let kk = dominant[k].map_or(0.0, |f| 2.0 * PI * f * at.b / u);
                let rows = history_inputs(&self.memory, m, at.b, u, dt, kk, (x, &xd, &xdd));
                feats[k] = Mat::from_fn(n, w, |i, d| rows[i * w + d]);
                self.domain(m).check(m, at, (x, dominant[k]), &mut warnings);
            }
        }
        let [fh, fa] = &feats;
        // The four components (each motion alone for a coupled model) and the totals.
        let (parts, cl, cm) = match &self.form {
            Form::Superposed { heave, pitch } => {
                // An absent motion contributes nothing (not its network's offset at rest).
                let mut part = |name: &str, net: &Networks, x: &Mat<f64>, given: bool| {
                    if !given {
                        return Ok((vec![0.0; n], vec![0.0; n]));
                    }
                    outside_warning(name, net.outside(x.as_ref()), n, &mut warnings);
                    net.predict(x.as_ref(), par, name)
                };
                let (cl_h, cm_h) = part("heave", heave, fh, input.heave.is_some())?;
                let (cl_a, cm_a) = part("pitch", pitch, fa, input.pitch.is_some())?;
                let cl = cl_h.iter().zip(&cl_a).map(|(a, b)| a + b).collect();
                let cm = cm_h.iter().zip(&cm_a).map(|(a, b)| a + b).collect();
                ([cl_h, cm_h, cl_a, cm_a], cl, cm)
            }
            Form::Coupled(net) => {
                let both = Mat::from_fn(
                    n,
                    2 * w,
                    |i, d| if d < w { fh[(i, d)] } else { fa[(i, d - w)] },
                );
                let alone = |k: usize| {
                    Mat::from_fn(n, 2 * w, |i, d| if d / w == k { both[(i, d)] } else { 0.0 })
                };
                let (cl, cm) = net.predict(both.as_ref(), par, "coupled")?;
                let (cl_h, cm_h) = net.predict(alone(0).as_ref(), par, "coupled")?;
                let (cl_a, cm_a) = net.predict(alone(1).as_ref(), par, "coupled")?;
                outside_warning("coupled", net.outside(both.as_ref()), n, &mut warnings);
                ([cl_h, cm_h, cl_a, cm_a], cl, cm)
            }
        };
        let [cl_h, cm_h, cl_a, cm_a] = parts;
        let comps = Components {
            cl_h,
            cm_h,
            cl_a,
            cm_a,
        };
        let (ls, ms) = (self.section.lift_scale(u), self.section.moment_scale(u));
        let bands = self
            .force_half_widths(
                at,
                [&input.heave, &input.pitch].map(Option::is_some),
                dominant,
                &comps,
            )
            .map(|[cl, cm]| ForceBands {
                cl,
                cm,
                lift: cl * ls,
                moment: cm * ms,
            });
        Ok(Prediction {
            lift: cl.iter().map(|c| c * ls).collect(),
            moment: cm.iter().map(|c| c * ms).collect(),
            cl,
            cm,
            components: comps,
            bands,
            warnings,
        })
    }

    /// The (C_L, C_M) half-widths of [`ForceBands`] for the motions `given` (heave,
    /// pitch) with their histories' `dominant` frequencies and their `parts`; None without
    /// force bands for a moving motion.
    fn force_half_widths(
        &self,
        at: Sampled,
        given: [bool; 2],
        dominant: [Option<f64>; 2],
        parts: &Components,
    ) -> Option<[f64; 2]> {
        let c = self.calibration.as_ref()?;
        let mut squares = [0.0; 2];
        for ((m, given), dominant) in Motion::ALL.into_iter().zip(given).zip(dominant) {
            if !given {
                continue;
            }
            let (force, part) = match m {
                Motion::Heave => (c.heave.force, [&parts.cl_h, &parts.cm_h]),
                Motion::Pitch => (c.pitch.force, [&parts.cl_a, &parts.cm_a]),
            };
            let edge = dominant.map_or(1.0 + UNIFORM_EDGE_GROWTH, |f| {
                uniform_edge_factor(at.u / (f * at.b), self.domain(m).reduced_velocity)
            });
            for ((s, f), part) in squares.iter_mut().zip(force?).zip(part) {
                *s += (edge * f * rms(part)).powi(2);
            }
        }
        Some(squares.map(f64::sqrt))
    }
}

fn outside_warning(name: &str, outside: usize, n: usize, warnings: &mut Vec<String>) {
    if outside > 0 {
        warnings.push(format!(
            "{outside} of {n} {name} samples lie outside the trained motion states (displacement, velocity, acceleration)"
        ));
    }
}
