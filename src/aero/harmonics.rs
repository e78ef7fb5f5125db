//! Harmonic content of a forced record against the model and against Scanlan's linear
//! model: what a non-linear section adds above the first harmonic, and how much of it the
//! ELM captures (the paper's Great Belt comparison).
//!
//! Harmonic amplitudes come from a least-squares fit of a constant and cos/sin of k w t,
//! k = 1..n, at the record's frequency: exact for whole cycles, and still unbiased for a
//! record that does not end on one. The linear model is Scanlan's with the derivatives
//! the model gives at the record's reduced velocity and amplitude (what a derivative
//! table would predict for this record; for a coupled record each motion's derivatives
//! at its own amplitude, superposed).

use super::AeroError;
use super::derivatives::{PITCH_AMPLITUDE_RANGE, harmonic_fit};
use super::error::{MAX_WIND_SPEED, REDUCED_VELOCITY_RANGE, positive_at_most, within};
use super::memory::history_inputs;
use super::metrics::{CompareOptions, Metrics, compare, rms};
use super::model::SectionModel;
use super::records::{Motion, Record};
use crate::elm::Scratch;
use faer::Mat;
use std::f64::consts::PI;

/// Harmonics per comparison at most.
pub const MAX_HARMONICS: usize = 10;

/// Amplitudes of harmonics 1..=n of C_L and C_M.
#[derive(Debug, Clone, PartialEq)]
pub struct Content {
    /// C_L.
    pub cl: Vec<f64>,
    /// C_M.
    pub cm: Vec<f64>,
}

/// One candidate (the model, or the linear model) against the record.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its harmonic content.
    pub content: Content,
    /// Its C_L history on the record's samples.
    pub cl: Vec<f64>,
    /// Its C_M history.
    pub cm: Vec<f64>,
    /// Against the record (none for a forced motion without one).
    pub scores: Option<Scores>,
}

/// A candidate's scores against the record.
#[derive(Debug, Clone, PartialEq)]
pub struct Scores {
    /// The seven metrics of its C_L against the record's.
    pub metrics_cl: Metrics,
    /// Of its C_M.
    pub metrics_cm: Metrics,
    /// RMS error of C_L over the record's RMS.
    pub nrmse_cl: f64,
    /// Of C_M.
    pub nrmse_cm: f64,
}

/// A forced harmonic motion to analyse without a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedMotion {
    /// Heave or pitch.
    pub motion: Motion,
    /// Amplitude (m or rad).
    pub amplitude: f64,
    /// v_r = U / (f B).
    pub reduced_velocity: f64,
    /// U (m/s).
    pub wind_speed: f64,
    /// Samples per cycle.
    pub points_per_cycle: usize,
    /// Cycles.
    pub cycles: usize,
}

/// The comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicComparison {
    /// f (Hz).
    pub frequency: f64,
    /// v_r = U / (f B).
    pub reduced_velocity: f64,
    /// First-harmonic amplitude of the motion (m or rad; pitch's for a coupled record).
    pub amplitude: f64,
    /// The record's content (none for a forced motion).
    pub record: Option<Content>,
    /// The model.
    pub model: Candidate,
    /// Scanlan's linear model at this v_r and amplitude.
    pub linear: Candidate,
}

/// Amplitudes of harmonics 1..=n of `x` sampled at dt, at fundamental f.
pub fn amplitudes(x: &[f64], dt: f64, f: f64, n: usize) -> Vec<f64> {
    let w = 2.0 * PI * f;
    let a = Mat::from_fn(x.len(), 2 * n + 1, |i, j| {
        let t = i as f64 * dt;
        match j {
            0 => 1.0,
            j => {
                let k = j.div_ceil(2) as f64;
                if j % 2 == 1 {
                    (k * w * t).cos()
                } else {
                    (k * w * t).sin()
                }
            }
        }
    });
    let b = Mat::from_fn(x.len(), 1, |i, _| x[i]);
    let c = faer::linalg::solvers::SolveLstsq::solve_lstsq(&a.qr(), &b);
    (1..=n)
        .map(|k| c[(2 * k - 1, 0)].hypot(c[(2 * k, 0)]))
        .collect()
}

fn nrmse(candidate: &[f64], reference: &[f64]) -> f64 {
    let e: Vec<f64> = candidate
        .iter()
        .zip(reference)
        .map(|(a, b)| a - b)
        .collect();
    rms(&e) / rms(reference).max(f64::MIN_POSITIVE)
}

fn check_harmonics(n: usize, samples_per_cycle: f64) -> Result<(), AeroError> {
    if !(1..=MAX_HARMONICS).contains(&n) {
        return Err(AeroError::invalid(
            "harmonics",
            format!("must be an integer in 1..={MAX_HARMONICS}"),
        ));
    }
    if samples_per_cycle < 2.5 * n as f64 {
        return Err(AeroError::invalid(
            "harmonics",
            format!("{samples_per_cycle:.1} samples per cycle resolve fewer than {n} harmonics"),
        ));
    }
    Ok(())
}

/// Harmonics 1..=n of the record, the model and the linear model, and the metrics of
/// both candidates against the record.
pub fn compare_record(
    model: &SectionModel,
    rec: &Record,
    n: usize,
) -> Result<HarmonicComparison, AeroError> {
    let motions = Motion::ALL
        .into_iter()
        .filter(|&m| rec.kind.moves(m))
        .map(|m| {
            let s = rec.state(m);
            (m, &s.displacement[..], &s.velocity[..], &s.acceleration[..])
        })
        .collect();
    let k = Kinematics {
        motions,
        wind_speed: rec.wind_speed,
        dt: rec.dt,
        frequency: rec.frequency,
    };
    compare_kinematics(model, &k, Some((&rec.cl, &rec.cm)), n)
}

/// Harmonics 1..=n of the model and the linear model for a forced harmonic motion.
pub fn compare_motion(
    model: &SectionModel,
    m: &ForcedMotion,
    n: usize,
) -> Result<HarmonicComparison, AeroError> {
    let b = model.section.width;
    let u = positive_at_most("motion/wind_speed", m.wind_speed, MAX_WIND_SPEED)?;
    within(
        "motion/reduced_velocity",
        m.reduced_velocity,
        REDUCED_VELOCITY_RANGE,
    )?;
    match m.motion {
        Motion::Heave => within("motion/amplitude", m.amplitude, [1e-6 * b, b])?,
        Motion::Pitch => within("motion/amplitude", m.amplitude, PITCH_AMPLITUDE_RANGE)?,
    };
    if !(8..=10_000).contains(&m.points_per_cycle) || !(1..=100).contains(&m.cycles) {
        return Err(AeroError::invalid(
            "motion/points_per_cycle",
            "points_per_cycle must be in 8..=10000 and cycles in 1..=100",
        ));
    }
    let f = u / (m.reduced_velocity * b);
    let w = 2.0 * PI * f;
    let dt = 1.0 / (f * m.points_per_cycle as f64);
    let t = (0..m.points_per_cycle * m.cycles).map(|i| i as f64 * dt);
    let x: Vec<f64> = t.clone().map(|t| m.amplitude * (w * t).sin()).collect();
    let v: Vec<f64> = t.clone().map(|t| m.amplitude * w * (w * t).cos()).collect();
    let a: Vec<f64> = x.iter().map(|x| -w * w * x).collect();
    let k = Kinematics {
        motions: vec![(m.motion, &x, &v, &a)],
        wind_speed: u,
        dt,
        frequency: f,
    };
    compare_kinematics(model, &k, None, n)
}

/// One moving motion's displacement, velocity and acceleration.
type History<'a> = (Motion, &'a [f64], &'a [f64], &'a [f64]);

/// A sampled motion: the moving motions' histories (one, or both for a coupled record).
struct Kinematics<'a> {
    motions: Vec<History<'a>>,
    wind_speed: f64,
    dt: f64,
    frequency: f64,
}

fn compare_kinematics(
    model: &SectionModel,
    k: &Kinematics<'_>,
    reference: Option<(&[f64], &[f64])>,
    n: usize,
) -> Result<HarmonicComparison, AeroError> {
    let (b, u, f, dt) = (model.section.width, k.wind_speed, k.frequency, k.dt);
    check_harmonics(n, 1.0 / (f * dt))?;
    let v_r = u / (f * b);
    let kk = 2.0 * PI / v_r;
    let len = k.motions[0].1.len();
    let mut scratch = Scratch::default();
    // Per motion its inputs on every sample (zero for a motion at rest; lag states from
    // the steady state at the motion's frequency).
    let w = model.memory.width();
    let mut inputs = [vec![0.0; len * w], vec![0.0; len * w]];
    for &(m, x, v, a) in &k.motions {
        inputs[m as usize] = history_inputs(&model.memory, m, b, u, dt, kk, (x, v, a));
    }
    let (mut cl, mut cm) = (Vec::new(), Vec::new());
    for (h, a) in inputs[0].chunks_exact(w).zip(inputs[1].chunks_exact(w)) {
        let (l, m) = model.coefficients(h, a, &mut scratch);
        cl.push(l);
        cm.push(m);
    }
    // Scanlan's model with the derivatives at this v_r and each motion's amplitude,
    // superposed: regressors K x the velocity feature and K^2 x the displacement feature
    // (as the extraction's fit).
    let (mut lin_cl, mut lin_cm) = (vec![0.0; len], vec![0.0; len]);
    // The reported amplitude is the last moving motion's: pitch's for a coupled record.
    let mut amplitude = 0.0;
    for &(m, x, _, _) in &k.motions {
        amplitude = amplitudes(x, dt, f, 1)[0];
        let mut forces = |s: &[f64]| model.single(m, s, &mut scratch);
        let (d, _) = harmonic_fit(&mut forces, &model.memory, m, b, u, v_r, amplitude);
        for (i, s) in inputs[m as usize].chunks_exact(w).enumerate() {
            lin_cl[i] += d[0] * kk * s[1] + d[1] * kk * kk * s[0];
            lin_cm[i] += d[2] * kk * s[1] + d[3] * kk * kk * s[0];
        }
    }
    let opts = CompareOptions::default();
    let candidate = |cl: Vec<f64>, cm: Vec<f64>| -> Result<Candidate, AeroError> {
        let scores = match reference {
            Some((rcl, rcm)) => Some(Scores {
                metrics_cl: compare(rcl, &cl, dt, &opts)?,
                metrics_cm: compare(rcm, &cm, dt, &opts)?,
                nrmse_cl: nrmse(&cl, rcl),
                nrmse_cm: nrmse(&cm, rcm),
            }),
            None => None,
        };
        Ok(Candidate {
            content: Content {
                cl: amplitudes(&cl, dt, f, n),
                cm: amplitudes(&cm, dt, f, n),
            },
            scores,
            cl,
            cm,
        })
    };
    Ok(HarmonicComparison {
        frequency: f,
        reduced_velocity: v_r,
        amplitude,
        record: reference.map(|(rcl, rcm)| Content {
            cl: amplitudes(rcl, dt, f, n),
            cm: amplitudes(rcm, dt, f, n),
        }),
        model: candidate(cl, cm)?,
        linear: candidate(lin_cl, lin_cm)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitudes_of_a_known_signal_whole_cycles_or_not() {
        let (f, dt) = (0.5, 0.05);
        for n in [400, 437] {
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 * dt;
                    0.3 + 2.0 * (2.0 * PI * f * t).sin()
                        + 0.1 * (3.0 * 2.0 * PI * f * t + 1.0).cos()
                })
                .collect();
            let a = amplitudes(&x, dt, f, 5);
            let want = [2.0, 0.0, 0.1, 0.0, 0.0];
            for (k, (g, w)) in a.iter().zip(want).enumerate() {
                assert!(
                    (g - w).abs() < 1e-9,
                    "n {n}, harmonic {}: {g} vs {w}",
                    k + 1
                );
            }
        }
    }
}
