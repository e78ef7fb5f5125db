//! The section model: two ELMs (heave, pitch), each with outputs (C_L, C_M), i.e. the
//! four components C_Lh, C_Mh, C_La, C_Ma; training from records and prediction for
//! arbitrary motion histories.

use super::calculus::{derivative, dominant_frequency};
use super::error::{AeroError, MAX_WIND_SPEED, finite_all, positive_at_most};
use super::records::{MAX_DT, MIN_DT, MIN_SAMPLES, Motion, Record, RecordInput, Sampling, Section};
use crate::control::Control;
use crate::elm::{
    self, Dataset, Elm, ElmError, FitParams, Scratch, SelectionParams, SelectionReport,
};
use faer::{Mat, Par};
use std::time::Instant;

/// A hyper-parameter that is either chosen by cross-validation or fixed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Choice<T> {
    /// Chosen by grouped K-fold cross-validation.
    #[default]
    Auto,
    /// Fixed by the user.
    Fixed(T),
}

/// How to train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingOptions {
    /// Neurons per motion type.
    pub neurons: Choice<usize>,
    /// Tikhonov lambda.
    pub regularization: Choice<f64>,
    /// Seed of the hidden layers and folds.
    pub seed: u64,
    /// Folds of the cross-validation.
    pub folds: usize,
    /// Neuron grid (default: [`SelectionParams::default_for`]).
    pub neuron_grid: Option<Vec<usize>>,
    /// Lambda grid (default 1e-10..1).
    pub regularization_grid: Option<Vec<f64>>,
    /// Sampling of the records.
    pub sampling: Sampling,
    /// Networks per motion that differ by seed (same hyper-parameters); the model
    /// predicts their mean. 1 until a sampling study picks a default.
    pub ensemble: usize,
}

/// Most members of an ensemble.
pub const MAX_ENSEMBLE: usize = 32;

/// The seed of ensemble member `k` (member 0 has the training seed): a golden-ratio
/// stride, so that nearby training seeds do not share members.
pub fn member_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

impl Default for TrainingOptions {
    fn default() -> Self {
        Self {
            neurons: Choice::Auto,
            regularization: Choice::Auto,
            seed: 0,
            folds: 5,
            neuron_grid: None,
            regularization_grid: None,
            sampling: Sampling::default(),
            ensemble: 1,
        }
    }
}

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

/// The training arrays of one motion type.
pub struct TrainingArrays {
    /// Features, rows x 3.
    pub inputs: Mat<f64>,
    /// Targets, rows x 2: C_L, C_M.
    pub targets: Mat<f64>,
    /// Cross-validation group of each row.
    pub groups: Vec<usize>,
    /// The domain the rows span.
    pub domain: MotionDomain,
}

/// Applies sampling to validated records and returns the training arrays of one motion.
pub fn training_arrays(
    section: &Section,
    records: &[Record],
    motion: Motion,
    sampling: &Sampling,
) -> Result<TrainingArrays, AeroError> {
    let b = section.width;
    let mut feats: Vec<[f64; 3]> = Vec::new();
    let mut targets: Vec<[f64; 2]> = Vec::new();
    let mut groups = Vec::new();
    let (mut vr, mut amp) = (
        [f64::INFINITY, f64::NEG_INFINITY],
        [f64::INFINITY, f64::NEG_INFINITY],
    );
    let (mut fmin, mut fmax) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let (mut u_sum, mut count) = (0.0, 0usize);
    // Cross-validation groups: records at the same reduced velocity (to 0.5%) form one
    // group. For a linear section they are scaled copies of each other, so holding out
    // one while training on its twin would measure amplitude interpolation only and
    // reward fitting noise between frequencies.
    let mut group_vr: Vec<f64> = Vec::new();
    for (index, r) in records
        .iter()
        .enumerate()
        .filter(|(_, r)| r.motion == motion)
    {
        let keep = sampling.indices(r, index)?;
        let v = r.wind_speed / (r.frequency * b);
        let group = match group_vr.iter().position(|g| (g - v).abs() <= 5e-3 * v) {
            Some(g) => g,
            None => {
                group_vr.push(v);
                group_vr.len() - 1
            }
        };
        let a = keep
            .iter()
            .map(|&i| r.displacement[i].abs())
            .fold(0.0, f64::max);
        vr = [vr[0].min(v), vr[1].max(v)];
        amp = [amp[0].min(a), amp[1].max(a)];
        u_sum += r.wind_speed;
        count += 1;
        for i in keep {
            let f = motion.features(
                b,
                r.wind_speed,
                r.displacement[i],
                r.velocity[i],
                r.acceleration[i],
            );
            for d in 0..3 {
                fmin[d] = fmin[d].min(f[d]);
                fmax[d] = fmax[d].max(f[d]);
            }
            feats.push(f);
            targets.push([r.cl[i], r.cm[i]]);
            groups.push(group);
        }
    }
    if count == 0 {
        return Err(AeroError::invalid(
            "records",
            format!(
                "no {} records: a section model needs both heave and pitch records",
                motion.name()
            ),
        ));
    }
    let nd = |a: f64| if motion == Motion::Heave { a / b } else { a };
    let x = Mat::from_fn(feats.len(), 3, |i, d| feats[i][d]);
    let y = Mat::from_fn(targets.len(), 2, |i, j| targets[i][j]);
    let domain = MotionDomain {
        reduced_velocity: vr,
        amplitude: amp,
        amplitude_nondimensional: [nd(amp[0]), nd(amp[1])],
        feature_min: fmin,
        feature_max: fmax,
        mean_wind_speed: u_sum / count as f64,
    };
    Ok(TrainingArrays {
        inputs: x,
        targets: y,
        groups,
        domain,
    })
}

fn engine(context: String) -> impl FnOnce(ElmError) -> AeroError {
    move |source| match source {
        ElmError::Cancelled => AeroError::Cancelled,
        source => AeroError::Engine { context, source },
    }
}

/// Trains a section model from request records.
pub fn train(
    section: &Section,
    inputs: &[RecordInput],
    options: &TrainingOptions,
    control: Control<'_>,
    par: Par,
) -> Result<SectionModel, AeroError> {
    let start = Instant::now();
    section.validate("section")?;
    options.sampling.validate("training")?;
    if !(1..=MAX_ENSEMBLE).contains(&options.ensemble) {
        return Err(AeroError::invalid(
            "training/ensemble",
            format!("must be an integer in 1..={MAX_ENSEMBLE}"),
        ));
    }
    if inputs.is_empty() {
        return Err(AeroError::invalid("records", "must not be empty"));
    }
    let records = inputs
        .iter()
        .enumerate()
        .map(|(i, r)| r.validate(i, section))
        .collect::<Result<Vec<_>, _>>()?;
    let arrays = Motion::ALL
        .into_iter()
        .map(|motion| training_arrays(section, &records, motion, &options.sampling))
        .collect::<Result<Vec<_>, _>>()?;
    let mut models = Vec::with_capacity(2);
    for (m, (motion, arr)) in Motion::ALL.into_iter().zip(arrays).enumerate() {
        let TrainingArrays {
            inputs: x,
            targets: y,
            groups,
            domain,
        } = arr;
        let context = format!("training/{}", motion.name());
        let data =
            Dataset::new(x.as_ref(), y.as_ref(), &groups).map_err(engine(context.clone()))?;
        let sub = control.mapped(0.5 * m as f64, 0.5);
        let ctl = control.with_progress(&sub);
        let (elm, selection) = match (options.neurons, options.regularization) {
            (Choice::Fixed(n), Choice::Fixed(l)) => {
                let p = FitParams {
                    neurons: n,
                    regularization: l,
                    seed: options.seed,
                };
                let fit = elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par);
                (fit.map_err(engine(context.clone()))?, None)
            }
            (n, l) => {
                let mut p = SelectionParams::default_for(x.nrows(), options.seed);
                p.folds = options.folds;
                p.neuron_grid = match n {
                    Choice::Fixed(n) => vec![n],
                    Choice::Auto => options.neuron_grid.clone().unwrap_or(p.neuron_grid),
                };
                p.regularization_grid = match l {
                    Choice::Fixed(l) => vec![l],
                    Choice::Auto => options
                        .regularization_grid
                        .clone()
                        .unwrap_or(p.regularization_grid),
                };
                let (elm, report) =
                    elm::select(&data, &p, ctl, par).map_err(engine(context.clone()))?;
                (elm, Some(report))
            }
        };
        let mut members = Vec::with_capacity(options.ensemble);
        members.push(elm);
        for k in 1..options.ensemble {
            let seed = member_seed(options.seed, k);
            let member = match &selection {
                Some(report) => elm::select::refit_member(&data, &report.targets, seed, ctl, par),
                None => {
                    let fit = &members[0].fits[0];
                    let p = FitParams {
                        neurons: fit.neurons,
                        regularization: fit.regularization,
                        seed,
                    };
                    elm::fit_with(&data, &p, elm::PathChoice::Auto, ctl, par)
                }
            };
            members.push(member.map_err(engine(context.clone()))?);
        }
        models.push(MotionModel {
            members,
            domain,
            selection,
            rows: x.nrows(),
        });
    }
    let pitch = models.pop().expect("two motions");
    let heave = models.pop().expect("two motions");
    Ok(SectionModel {
        section: section.clone(),
        heave,
        pitch,
        seed: options.seed,
        training_seconds: start.elapsed().as_secs_f64(),
    })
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
