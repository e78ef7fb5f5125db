//! The selection's derivative probe: each fold network's derivatives at the held-out
//! groups' reduced velocities, at the reference amplitude a_ref
//! ([`crate::aero::model::MotionDomain::reference_amplitude`]), against what the
//! held-out records say there (the bands' measure,
//! [`crate::aero::calibration::measure::measure_groups`]).

use crate::aero::calibration::measure::GroupMeasure;
use crate::aero::calibration::{Scored, magnitudes};
use crate::aero::derivatives::scanlan_fit;
use crate::aero::memory::Memory;
use crate::elm::probe::Probe;
use faer::Mat;
use std::f64::consts::PI;

/// Points of the one harmonic cycle each held-out group is read on.
const POINTS: usize = 32;

/// One held-out group's measured derivatives of one motion.
struct Block {
    group: usize,
    /// The motion's first input column.
    column: usize,
    /// Reduced frequency K.
    kk: f64,
    /// The cycle's non-dimensional states (displacement, velocity, acceleration).
    states: Vec<[f64; 3]>,
    /// The cycle's inputs of the motion (the states and their lag states), `width` each.
    inputs: Vec<f64>,
    /// The records' derivatives there, in [`scanlan_fit`]'s order.
    measured: [f64; 4],
    /// a / a_ref: the score of a group measured away from a_ref is taken to it.
    weight: f64,
}

/// The probe of a section network's selection.
pub struct DerivativeProbe {
    blocks: Vec<Block>,
    columns: usize,
    width: usize,
}

impl DerivativeProbe {
    /// The probe of a network whose inputs have `columns` columns, each motion's with the
    /// lag states of `memory`, from its groups' `measures`
    /// ([`crate::aero::calibration::measure::measure_groups`] of the motions `scored`;
    /// `group_reduced_velocity`: each group's v_r).
    pub fn new(
        measures: &[&GroupMeasure],
        scored: &[Scored<'_>],
        group_reduced_velocity: &[f64],
        columns: usize,
        memory: &Memory,
    ) -> Self {
        let width = memory.width();
        let blocks = measures
            .iter()
            .map(|m| {
                let (a, kk) = (m.amplitude, 2.0 * PI / group_reduced_velocity[m.group]);
                let states = (0..POINTS)
                    .map(|i| {
                        let (sn, cs) = (2.0 * PI * i as f64 / POINTS as f64).sin_cos();
                        [a * sn, a * kk * cs, -a * kk * kk * sn]
                    })
                    .collect::<Vec<[f64; 3]>>();
                let mut inputs = vec![0.0; POINTS * width];
                for (st, row) in states.iter().zip(inputs.chunks_exact_mut(width)) {
                    memory.harmonic_inputs(st, kk, row);
                }
                Block {
                    group: m.group,
                    column: scored[m.scored].column,
                    kk,
                    states,
                    inputs,
                    measured: m.derivatives,
                    weight: m.weight,
                }
            })
            .collect();
        Self {
            blocks,
            columns,
            width,
        }
    }

    fn held<'a>(&'a self, held: &'a [usize]) -> impl Iterator<Item = &'a Block> + 'a {
        self.blocks
            .iter()
            .filter(move |b| held.binary_search(&b.group).is_ok())
    }
}

impl Probe for DerivativeProbe {
    fn inputs(&self, held: &[usize]) -> Mat<f64> {
        let blocks: Vec<&Block> = self.held(held).collect();
        let mut x = Mat::zeros(blocks.len() * POINTS, self.columns);
        for (i, b) in blocks.iter().enumerate() {
            for (p, row) in b.inputs.chunks_exact(self.width).enumerate() {
                for (d, &v) in row.iter().enumerate() {
                    x[(i * POINTS + p, b.column + d)] = v;
                }
            }
        }
        x
    }

    /// The mean over the fold's blocks of the squared error of the target's component
    /// (its velocity and displacement coefficients), relative to the measured magnitude.
    fn score(&self, held: &[usize], target: usize, predictions: &[f64]) -> Option<f64> {
        let (mut sum, mut count) = (0.0, 0usize);
        for (b, chunk) in self.held(held).zip(predictions.chunks_exact(POINTS)) {
            let (fit, _) = scanlan_fit(&b.states, chunk, chunk, b.kk);
            let own = [b.measured[2 * target], b.measured[2 * target + 1]];
            let m = magnitudes(b.measured)[2 * target].max(f64::MIN_POSITIVE);
            let e = b.weight * (fit[0] - own[0]).hypot(fit[1] - own[1]) / m;
            sum += e * e;
            count += 1;
        }
        (count > 0).then(|| sum / count as f64)
    }
}
