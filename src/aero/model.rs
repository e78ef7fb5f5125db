//! The section model: two ELMs (heave, pitch), each with outputs (C_L, C_M), i.e. the
//! four components C_Lh, C_Mh, C_La, C_Ma, and prediction for arbitrary motion histories
//! (training is in [`super::training`]).

use super::calculus::{derivative, dominant_frequency};
use super::calibration::Calibration;
use super::error::{AeroError, MAX_WIND_SPEED, finite_all, positive_at_most};
use super::records::{MAX_DT, MIN_DT, MIN_SAMPLES, Motion, Section};
use super::training::engine;
use crate::elm::{Elm, Scratch, SelectionReport};
use faer::{Mat, Par};

/// Where a motion model was trained: what it may be asked without extrapolating.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionDomain {
    /// Reduced velocities U / (f B) of the records, [lo, hi].
    pub reduced_velocity: [f64; 2],
    /// Amplitudes (m or rad), [lo, hi].
    pub amplitude: [f64; 2],
    /// Non-dimensional amplitudes (h/B or a), [lo, hi].
    pub amplitude_nondimensional: [f64; 2],
    /// Per feature, the smallest and largest training value.
    pub feature_min: [f64; 3],
    /// See `feature_min`.
    pub feature_max: [f64; 3],
    /// Mean wind speed of the records (m/s).
    pub mean_wind_speed: f64,
}

/// One motion type's ELM (targets C_L, C_M) and its training facts.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionModel {
    /// The networks (at least one; inputs the three features, targets C_L, C_M): member 0
    /// from the training seed, the others from [`member_seed`]. Predictions are their mean.
    pub members: Vec<Elm>,
    /// Training domain.
    pub domain: MotionDomain,
    /// The cross-validation grid and choice (absent when both hyper-parameters were fixed).
    pub selection: Option<SelectionReport>,
    /// The derivative bands' calibration (absent with fixed hyper-parameters and in files
    /// written before bands existed).
    pub calibration: Option<Calibration>,
    /// Training rows.
    pub rows: usize,
}

/// A trained section: the four component models.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionModel {
    /// The section.
    pub section: Section,
    /// C_Lh, C_Mh.
    pub heave: MotionModel,
    /// C_La, C_Ma.
    pub pitch: MotionModel,
    /// Seed used.
    pub seed: u64,
    /// Wall time of training (s).
    pub training_seconds: f64,
}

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
    /// Where the motion leaves the training domain.
    pub warnings: Vec<String>,
}

/// Chord width, wind speed and sampling interval of a history.
#[derive(Clone, Copy)]
struct Sampled {
    b: f64,
    u: f64,
    dt: f64,
}

impl MotionModel {
    /// (C_L, C_M) for one non-dimensional state; allocation-free with a reused scratch.
    #[inline]
    pub fn coefficients(&self, features: &[f64; 3], scratch: &mut Scratch) -> (f64, f64) {
        let (mut cl, mut cm) = (0.0, 0.0);
        let mut out = [0.0; 2];
        for m in &self.members {
            m.predict_one(features, scratch, &mut out);
            cl += out[0];
            cm += out[1];
        }
        let k = self.members.len() as f64;
        (cl / k, cm / k)
    }

    /// Predicts (C_L, C_M) for a history and collects domain warnings.
    fn history(
        &self,
        motion: Motion,
        at: Sampled,
        x: &[f64],
        par: Par,
        warnings: &mut Vec<String>,
    ) -> Result<(Vec<f64>, Vec<f64>), AeroError> {
        let Sampled { b, u, dt } = at;
        let xd = derivative(x, dt, 1);
        let xdd = derivative(x, dt, 2);
        let feats = Mat::from_fn(x.len(), 3, |i, d| {
            motion.features(b, u, x[i], xd[i], xdd[i])[d]
        });
        let (mut cl, mut cm) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        for m in &self.members {
            let out = m
                .predict(feats.as_ref(), par)
                .map_err(engine(format!("predict/{}", motion.name())))?;
            for i in 0..x.len() {
                cl[i] += out[(i, 0)];
                cm[i] += out[(i, 1)];
            }
        }
        let k = self.members.len() as f64;
        cl.iter_mut().chain(cm.iter_mut()).for_each(|v| *v /= k);
        self.check_domain(motion, at, x, feats.as_ref(), warnings);
        Ok((cl, cm))
    }

    fn check_domain(
        &self,
        motion: Motion,
        at: Sampled,
        x: &[f64],
        feats: faer::MatRef<'_, f64>,
        warnings: &mut Vec<String>,
    ) {
        let Sampled { b, u, dt } = at;
        let d = &self.domain;
        let name = motion.name();
        let amp = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // 5% slack: amplitudes between trained ones are interpolation, not extrapolation.
        if amp > d.amplitude[1] * 1.05 {
            warnings.push(format!(
                "{name} amplitude {amp:.4e} exceeds the trained range [{:.4e}, {:.4e}]: extrapolation",
                d.amplitude[0], d.amplitude[1]
            ));
        }
        if let Some(f) = dominant_frequency(x, dt) {
            let v = u / (f * b);
            if v < d.reduced_velocity[0] * 0.95 || v > d.reduced_velocity[1] * 1.05 {
                warnings.push(format!(
                    "{name} dominant reduced velocity {v:.3} is outside the trained range [{:.3}, {:.3}]",
                    d.reduced_velocity[0], d.reduced_velocity[1]
                ));
            }
        }
        let outside = (0..feats.nrows())
            .filter(|&i| {
                (0..3).any(|k| {
                    let span = (d.feature_max[k] - d.feature_min[k]).max(f64::MIN_POSITIVE);
                    feats[(i, k)] < d.feature_min[k] - 0.05 * span
                        || feats[(i, k)] > d.feature_max[k] + 0.05 * span
                })
            })
            .count();
        if outside > 0 {
            warnings.push(format!(
                "{outside} of {} {name} samples lie outside the trained motion states (displacement, velocity, acceleration)",
                feats.nrows()
            ));
        }
    }
}

impl SectionModel {
    /// The motion model of `motion`.
    pub fn motion(&self, motion: Motion) -> &MotionModel {
        match motion {
            Motion::Heave => &self.heave,
            Motion::Pitch => &self.pitch,
        }
    }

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
            dt,
        };
        let mut warnings = Vec::new();
        let mut comps = Components::default();
        if let Some(h) = &input.heave {
            finite_all("heave", h)?;
            (comps.cl_h, comps.cm_h) =
                self.heave
                    .history(Motion::Heave, at, h, par, &mut warnings)?;
        } else {
            (comps.cl_h, comps.cm_h) = (vec![0.0; n], vec![0.0; n]);
        }
        if let Some(a) = &input.pitch {
            finite_all("pitch", a)?;
            (comps.cl_a, comps.cm_a) =
                self.pitch
                    .history(Motion::Pitch, at, a, par, &mut warnings)?;
        } else {
            (comps.cl_a, comps.cm_a) = (vec![0.0; n], vec![0.0; n]);
        }
        let cl: Vec<f64> = comps
            .cl_h
            .iter()
            .zip(&comps.cl_a)
            .map(|(a, b)| a + b)
            .collect();
        let cm: Vec<f64> = comps
            .cm_h
            .iter()
            .zip(&comps.cm_a)
            .map(|(a, b)| a + b)
            .collect();
        let (ls, ms) = (self.section.lift_scale(u), self.section.moment_scale(u));
        Ok(Prediction {
            lift: cl.iter().map(|c| c * ls).collect(),
            moment: cm.iter().map(|c| c * ms).collect(),
            cl,
            cm,
            components: comps,
            warnings,
        })
    }
}
