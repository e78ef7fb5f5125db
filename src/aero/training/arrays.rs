//! The training arrays of a network: the features and targets of the records it learns
//! from, their cross-validation groups, and where each motion was trained.

use crate::aero::error::AeroError;
use crate::aero::memory::{Memory, history_inputs};
use crate::aero::model::{MotionDomain, RecordLevel, reference_amplitude};
use crate::aero::records::{Motion, Record, RecordKind, Sampling, Section};
use faer::Mat;
use std::f64::consts::PI;

/// The training arrays of one network.
pub struct TrainingArrays {
    /// Inputs, rows x width (one motion's, [`Memory::width`]) or rows x 2 width (heave's,
    /// then pitch's).
    pub inputs: Mat<f64>,
    /// Targets, rows x 2: C_L, C_M.
    pub targets: Mat<f64>,
    /// Cross-validation group of each row.
    pub groups: Vec<usize>,
    /// The kind of record each row comes from.
    pub kinds: Vec<RecordKind>,
    /// The index (in the training's records) of the record each row comes from.
    pub records: Vec<usize>,
    /// The reduced velocity of each group.
    pub group_reduced_velocity: Vec<f64>,
}

impl TrainingArrays {
    /// Per input, the smallest and the largest value.
    pub fn feature_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let x = &self.inputs;
        (0..x.ncols())
            .map(|d| {
                (0..x.nrows()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
                    (lo.min(x[(i, d)]), hi.max(x[(i, d)]))
                })
            })
            .unzip()
    }
}

/// Which records a network learns from, and its inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inputs {
    /// The single-motion records of one motion; its inputs.
    Single(Motion),
    /// Every record; both motions' inputs.
    Both,
}

/// Applies sampling to validated records and returns the training arrays of a network
/// whose inputs carry the lag states of `memory` (computed over each whole record, then
/// sampled).
pub fn training_arrays(
    section: &Section,
    records: &[Record],
    inputs: Inputs,
    sampling: &Sampling,
    memory: &Memory,
) -> Result<TrainingArrays, AeroError> {
    let b = section.width;
    let w = memory.width();
    let cols = if inputs == Inputs::Both { 2 * w } else { w };
    let (mut feats, mut targets): (Vec<f64>, Vec<[f64; 2]>) = (Vec::new(), Vec::new());
    let (mut groups, mut kinds, mut rows_record) = (Vec::new(), Vec::new(), Vec::new());
    // Cross-validation groups: records at the same reduced velocity (to 0.5%) form one
    // group. For a linear section they are scaled copies of each other, so holding out
    // one while training on its twin would measure amplitude interpolation only and
    // reward fitting noise between frequencies.
    let mut group_vr: Vec<f64> = Vec::new();
    let chosen = records.iter().enumerate().filter(|(_, r)| match inputs {
        Inputs::Single(m) => r.kind.single() == Some(m),
        Inputs::Both => true,
    });
    for (index, r) in chosen {
        let keep = sampling.indices(r, index)?;
        let v = r.wind_speed / (r.frequency * b);
        let group = match group_vr.iter().position(|g| (g - v).abs() <= 5e-3 * v) {
            Some(g) => g,
            None => {
                group_vr.push(v);
                group_vr.len() - 1
            }
        };
        let [h, a] = record_inputs(r, b, memory);
        for i in keep {
            let (h, a) = (&h[i * w..(i + 1) * w], &a[i * w..(i + 1) * w]);
            match inputs {
                Inputs::Single(Motion::Heave) => feats.extend_from_slice(h),
                Inputs::Single(Motion::Pitch) => feats.extend_from_slice(a),
                Inputs::Both => {
                    feats.extend_from_slice(h);
                    feats.extend_from_slice(a);
                }
            }
            targets.push([r.cl[i], r.cm[i]]);
            groups.push(group);
            kinds.push(r.kind);
            rows_record.push(index);
        }
    }
    if targets.is_empty() {
        let what = match inputs {
            Inputs::Single(m) => format!(
                "no {} records: a superposed model needs both heave and pitch records",
                m.name()
            ),
            Inputs::Both => "no records".to_string(),
        };
        return Err(AeroError::invalid("records", what));
    }
    Ok(TrainingArrays {
        inputs: Mat::from_fn(targets.len(), cols, |i, d| feats[i * cols + d]),
        targets: Mat::from_fn(targets.len(), 2, |i, j| targets[i][j]),
        groups,
        kinds,
        records: rows_record,
        group_reduced_velocity: group_vr,
    })
}

/// Heave's and pitch's inputs on every sample of a record (row-major, [`Memory::width`]
/// per sample): its lag states start in the steady state of the record's frequency.
pub fn record_inputs(r: &Record, b: f64, memory: &Memory) -> [Vec<f64>; 2] {
    let kk = 2.0 * PI * r.frequency * b / r.wind_speed;
    Motion::ALL.map(|m| {
        let s = r.state(m);
        let history = (&s.displacement[..], &s.velocity[..], &s.acceleration[..]);
        history_inputs(memory, m, b, r.wind_speed, r.dt, kk, history)
    })
}

/// The amplitude of `motion` in record `r` over the samples `keep`: the largest radius
/// sqrt(x^2 + (x' / omega)^2) of its phase plane at the record's angular frequency omega.
/// For a harmonic record that is its amplitude at every sample, where the largest |x| of
/// the samples falls short of it by up to 1 - cos(pi / N_tp) (0.4 % at 37 samples per
/// cycle). That shortfall mattered: a model trained on one amplitude, read at the middle
/// of its trained amplitudes, was read about 0.05 % off the one it learnt, and its derivatives
/// moved by several times their calibrated bands there (two of the sampling study's 30
/// cases covered 59-60 % instead of 90-96 %, BENCHMARKS.md).
fn amplitude(r: &Record, motion: Motion, keep: &[usize]) -> f64 {
    let s = r.state(motion);
    let w = 2.0 * PI * r.frequency;
    (keep.iter())
        .map(|&i| s.displacement[i].hypot(s.velocity[i] / w))
        .fold(0.0, f64::max)
}

/// Where `motion` was trained: over the records (after sampling) that move in it.
pub fn motion_domain(
    section: &Section,
    records: &[Record],
    motion: Motion,
    sampling: &Sampling,
) -> Result<MotionDomain, AeroError> {
    let b = section.width;
    let mut vr = [f64::INFINITY, f64::NEG_INFINITY];
    let mut levels = Vec::new();
    let mut u_sum = 0.0;
    for (index, r) in records.iter().enumerate() {
        if !r.kind.moves(motion) {
            continue;
        }
        let keep = sampling.indices(r, index)?;
        let a = amplitude(r, motion, &keep);
        // A coupled record with this motion at rest does not train it.
        if a == 0.0 && r.kind == RecordKind::Coupled {
            continue;
        }
        let v = r.wind_speed / (r.frequency * b);
        vr = [vr[0].min(v), vr[1].max(v)];
        levels.push(RecordLevel {
            amplitude: a,
            reduced_velocity: v,
        });
        u_sum += r.wind_speed;
    }
    if levels.is_empty() {
        return Err(AeroError::invalid(
            "records",
            format!(
                "no {} records: a section model needs records that move in heave and in pitch",
                motion.name()
            ),
        ));
    }
    let amp = (levels.iter()).fold([f64::INFINITY, f64::NEG_INFINITY], |[l, h], r| {
        [l.min(r.amplitude), h.max(r.amplitude)]
    });
    let nd = |a: f64| if motion == Motion::Heave { a / b } else { a };
    Ok(MotionDomain {
        reduced_velocity: vr,
        amplitude: amp,
        amplitude_nondimensional: [nd(amp[0]), nd(amp[1])],
        reference_amplitude: reference_amplitude(&levels),
        mean_wind_speed: u_sum / levels.len() as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::flat_plate::Harmonic;
    use crate::aero::study::study_section;

    /// A harmonic record's trained amplitude is its amplitude, however coarsely sampled
    /// and wherever its samples fall: the largest sampled |x| falls short of it.
    #[test]
    fn a_harmonic_records_amplitude_is_read_off_its_phase_plane() {
        let section = study_section();
        let (amp, n_tp) = (2f64.to_radians(), 20);
        let records: Vec<Record> = [0.3, 1.1, 2.9]
            .iter()
            .enumerate()
            .map(|(i, &phase)| {
                let input = Harmonic {
                    motion: Motion::Pitch,
                    width: section.width,
                    wind_speed: 40.0,
                    reduced_velocity: 4.0 + 3.0 * i as f64,
                    amplitude: amp,
                    points_per_cycle: n_tp,
                    cycles: 2,
                    phase,
                }
                .record();
                input.validate(i, &section).unwrap()
            })
            .collect();
        let peak = (records.iter())
            .flat_map(|r| r.state(Motion::Pitch).displacement.iter())
            .fold(0.0f64, |m, x| m.max(x.abs()));
        // The samples miss the crest by up to 1 - cos(pi / 20) = 1.2 %.
        assert!(peak < amp * (1.0 - 1e-4), "{peak} vs {amp}");
        let d = motion_domain(&section, &records, Motion::Pitch, &Sampling::default()).unwrap();
        for a in d.amplitude.into_iter().chain(d.amplitude_nondimensional) {
            assert!((a / amp - 1.0).abs() < 1e-12, "{a} vs {amp}");
        }
    }

    /// A spot check at a larger amplitude, at one of the campaign's reduced velocities,
    /// is trained but not where the model is read (`reference_amplitude`).
    #[test]
    fn the_reference_amplitude_is_one_recorded_at_most_reduced_velocities() {
        let section = study_section();
        let record = |i: usize, v: f64, degrees: f64| {
            let input = Harmonic {
                motion: Motion::Pitch,
                width: section.width,
                wind_speed: 40.0,
                reduced_velocity: v,
                amplitude: degrees.to_radians(),
                points_per_cycle: 20,
                cycles: 1,
                phase: 0.0,
            }
            .record();
            input.validate(i, &section).unwrap()
        };
        let mut records: Vec<Record> = (0..5)
            .map(|i| record(i, 4.0 + 2.0 * i as f64, 1.0))
            .collect();
        records.push(record(5, 8.0, 3.0));
        let d = motion_domain(&section, &records, Motion::Pitch, &Sampling::default()).unwrap();
        let near = |a: f64, degrees: f64| (a / degrees.to_radians() - 1.0).abs() < 1e-12;
        assert!(near(d.amplitude[1], 3.0), "the spot check is trained");
        assert!(
            near(d.reference_amplitude, 1.0),
            "{}",
            d.reference_amplitude
        );
    }
}
