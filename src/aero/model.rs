//! The section model: where each motion was trained, and the networks of its form:
//! superposed (an ensemble per motion, outputs (C_L, C_M): the four components C_Lh, C_Mh,
//! C_La, C_Ma added) or coupled (one ensemble on both motions); prediction for arbitrary
//! motion histories (training is in [`super::training`]).

use super::calculus::{derivative, dominant_frequency};
use super::calibration::Calibration;
use super::error::{AeroError, MAX_WIND_SPEED, finite_all, positive_at_most};
use super::records::{MAX_DT, MIN_DT, MIN_SAMPLES, Motion, Section};
use super::training::engine;
use crate::elm::hidden::Features;
use crate::elm::{Elm, Scratch, SelectionReport};
use faer::{Mat, Par};

/// Where a motion was trained (the records that move in it): what it may be asked
/// without extrapolating.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionDomain {
    /// Reduced velocities U / (f B) of the records, [lo, hi].
    pub reduced_velocity: [f64; 2],
    /// Amplitudes (m or rad), [lo, hi].
    pub amplitude: [f64; 2],
    /// Non-dimensional amplitudes (h/B or a), [lo, hi].
    pub amplitude_nondimensional: [f64; 2],
    /// Mean wind speed of the records (m/s).
    pub mean_wind_speed: f64,
}

/// An ensemble of ELMs with one input set (one motion's three features, or both motions'
/// six) and targets C_L, C_M, and its training facts.
#[derive(Debug, Clone, PartialEq)]
pub struct Networks {
    /// The networks (at least one): member 0 from the training seed, the others from
    /// [`super::training::member_seed`]. Predictions are their mean.
    pub members: Vec<Elm>,
    /// The cross-validation grid and choice (absent when both hyper-parameters were fixed).
    pub selection: Option<SelectionReport>,
    /// Training rows.
    pub rows: usize,
    /// Per input, the smallest and largest training value.
    pub feature_min: Vec<f64>,
    /// See `feature_min`.
    pub feature_max: Vec<f64>,
}

/// How the networks make the section's forces.
#[derive(Debug, Clone, PartialEq)]
pub enum Form {
    /// One ensemble per motion (inputs its three features), forces added: the paper's
    /// four components C_Lh, C_Mh, C_La, C_Ma. Linear in the sense of superposition.
    Superposed {
        /// Heave's networks.
        heave: Networks,
        /// Pitch's networks.
        pitch: Networks,
    },
    /// One ensemble on both motions' six features: interaction between the motions (a
    /// non-linear section's) is learnt, not assumed away.
    Coupled(Networks),
}

impl Form {
    /// `superposed` or `coupled`.
    pub fn name(&self) -> &'static str {
        match self {
            Form::Superposed { .. } => "superposed",
            Form::Coupled(_) => "coupled",
        }
    }

    /// The ensembles, mutably (superposed: heave's, then pitch's).
    pub fn networks_mut(&mut self) -> Vec<&mut Networks> {
        match self {
            Form::Superposed { heave, pitch } => vec![heave, pitch],
            Form::Coupled(n) => vec![n],
        }
    }

    /// The ensembles with their names (`heave`, `pitch`; or `coupled`).
    pub fn networks(&self) -> Vec<(&'static str, &Networks)> {
        match self {
            Form::Superposed { heave, pitch } => vec![("heave", heave), ("pitch", pitch)],
            Form::Coupled(n) => vec![("coupled", n)],
        }
    }

    /// What the networks' hidden neurons compute; `None` when they differ (no training
    /// makes such a model).
    pub fn features(&self) -> Option<Features> {
        let mut kinds = self
            .networks()
            .into_iter()
            .flat_map(|(_, n)| n.members.iter().map(|e| e.hidden.features()));
        let first = kinds.next()?;
        kinds.all(|f| f == first).then_some(first)
    }
}

/// The derivative bands' calibration of both motions.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibrations {
    /// H1, H4, A1, A4.
    pub heave: Calibration,
    /// H2, H3, A2, A3.
    pub pitch: Calibration,
}

/// A trained section.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionModel {
    /// The section.
    pub section: Section,
    /// Where heave was trained.
    pub heave: MotionDomain,
    /// Where pitch was trained.
    pub pitch: MotionDomain,
    /// The networks.
    pub form: Form,
    /// The derivative bands' calibration (absent with fixed hyper-parameters and in files
    /// written before bands existed).
    pub calibration: Option<Calibrations>,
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

impl Networks {
    /// (C_L, C_M) for one input vector; allocation-free with a reused scratch.
    #[inline]
    pub fn coefficients(&self, x: &[f64], scratch: &mut Scratch) -> (f64, f64) {
        let (mut cl, mut cm) = (0.0, 0.0);
        let mut out = [0.0; 2];
        for m in &self.members {
            m.predict_one(x, scratch, &mut out);
            cl += out[0];
            cm += out[1];
        }
        let k = self.members.len() as f64;
        (cl / k, cm / k)
    }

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
    /// Warnings for a history `x` of `motion` beyond the trained amplitudes and reduced
    /// velocities.
    fn check(&self, motion: Motion, at: Sampled, x: &[f64], warnings: &mut Vec<String>) {
        let Sampled { b, u, dt } = at;
        let name = motion.name();
        let amp = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // 5% slack: amplitudes between trained ones are interpolation, not extrapolation.
        if amp > self.amplitude[1] * 1.05 {
            warnings.push(format!(
                "{name} amplitude {amp:.4e} exceeds the trained range [{:.4e}, {:.4e}]: extrapolation",
                self.amplitude[0], self.amplitude[1]
            ));
        }
        if let Some(f) = dominant_frequency(x, dt) {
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
    /// Where motion `m` was trained.
    pub fn domain(&self, m: Motion) -> &MotionDomain {
        match m {
            Motion::Heave => &self.heave,
            Motion::Pitch => &self.pitch,
        }
    }

    /// Members per ensemble.
    pub fn ensemble(&self) -> usize {
        self.form.networks()[0].1.members.len()
    }

    /// (C_L, C_M) for the non-dimensional states of heave `h` and pitch `a` (see
    /// [`Motion::features`]); allocation-free with a reused scratch.
    #[inline]
    pub fn coefficients(&self, h: &[f64; 3], a: &[f64; 3], scratch: &mut Scratch) -> (f64, f64) {
        match &self.form {
            Form::Superposed { heave, pitch } => {
                let (l1, m1) = heave.coefficients(h, scratch);
                let (l2, m2) = pitch.coefficients(a, scratch);
                (l1 + l2, m1 + m2)
            }
            Form::Coupled(n) => n.coefficients(&[h[0], h[1], h[2], a[0], a[1], a[2]], scratch),
        }
    }

    /// (C_L, C_M) for the state `x` of motion `m` alone (the other at rest).
    #[inline]
    pub fn single(&self, m: Motion, x: &[f64; 3], scratch: &mut Scratch) -> (f64, f64) {
        match m {
            Motion::Heave => self.coefficients(x, &[0.0; 3], scratch),
            Motion::Pitch => self.coefficients(&[0.0; 3], x, scratch),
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
        let mut warnings: Vec<String> = self.features_warning().into_iter().collect();
        // Per motion, its features (zero when absent).
        let mut feats = [Mat::zeros(n, 3), Mat::zeros(n, 3)];
        for (k, m) in Motion::ALL.into_iter().enumerate() {
            let x = match m {
                Motion::Heave => &input.heave,
                Motion::Pitch => &input.pitch,
            };
            if let Some(x) = x {
                finite_all(m.name(), x)?;
                let (xd, xdd) = (derivative(x, dt, 1), derivative(x, dt, 2));
                feats[k] = Mat::from_fn(n, 3, |i, d| m.features(at.b, u, x[i], xd[i], xdd[i])[d]);
                self.domain(m).check(m, at, x, &mut warnings);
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
                let both =
                    Mat::from_fn(n, 6, |i, d| if d < 3 { fh[(i, d)] } else { fa[(i, d - 3)] });
                let alone = |k: usize| {
                    Mat::from_fn(n, 6, |i, d| if d / 3 == k { both[(i, d)] } else { 0.0 })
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

impl SectionModel {
    /// The caveat of homogeneous networks, for every answer built from time histories:
    /// they are fitted on the records' states (harmonic motion) and extrapolate badly
    /// off them (measured in BENCHMARKS.md, "Homogeneous features").
    pub fn features_warning(&self) -> Option<String> {
        (self.form.features() == Some(Features::Homogeneous)).then(|| {
            "homogeneous hidden features: forces are fitted for harmonic motion like the records'; \
             under motion of several frequencies or with transients they can be far off \
             (train with plain features for arbitrary motion)"
                .to_string()
        })
    }
}

fn outside_warning(name: &str, outside: usize, n: usize, warnings: &mut Vec<String>) {
    if outside > 0 {
        warnings.push(format!(
            "{outside} of {n} {name} samples lie outside the trained motion states (displacement, velocity, acceleration)"
        ));
    }
}
