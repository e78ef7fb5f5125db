//! The scores behind the bands: a network's derivatives read at each group's measure
//! (or between two groups), and their errors against what the records say there.

use super::measure::{GroupMeasure, Level};
use super::{CalibrationInput, magnitudes};
use crate::aero::derivatives::harmonic_fit;
use crate::aero::records::Motion;
use crate::elm::{Elm, Scratch};

/// Reads a network's derivatives at a measure: the harmonic fit of its forces at the
/// measure's reduced velocity and amplitude, the other motion at rest.
pub(super) struct Reader<'a> {
    input: &'a CalibrationInput<'a>,
    x: Vec<f64>,
    scratch: Scratch,
}

impl<'a> Reader<'a> {
    pub(super) fn new(input: &'a CalibrationInput<'a>) -> Self {
        Self {
            input,
            x: vec![0.0; input.data.inputs().ncols()],
            scratch: Scratch::default(),
        }
    }

    /// Adds `share` x `elm`'s derivatives at `m` to `sum`.
    pub(super) fn add(&mut self, elm: &Elm, m: &Point, share: f64, sum: &mut [f64; 4]) {
        let input = self.input;
        let s = &input.scored[m.scored];
        let (b, v_r) = (input.width, m.reduced_velocity);
        let scale = if s.motion == Motion::Heave { b } else { 1.0 };
        // The other motion at rest (a coupled network's other columns).
        self.x.fill(0.0);
        let (x, scratch) = (&mut self.x, &mut self.scratch);
        let mut forces = |f: &[f64]| {
            x[s.column..s.column + f.len()].copy_from_slice(f);
            let mut out = [0.0; 2];
            elm.predict_one(x, scratch, &mut out);
            (out[0], out[1])
        };
        let amp = m.amplitude * scale;
        let u = s.domain.mean_wind_speed;
        let (d, _) = harmonic_fit(&mut forces, input.memory, s.motion, b, u, v_r, amp);
        for j in 0..4 {
            sum[j] += share * d[j];
        }
    }
}

/// Where a network is read and what the records say there.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Point {
    /// The scored motion's index.
    pub scored: usize,
    /// The level whose scores it joins.
    pub level: Level,
    /// The reduced velocity it is read at.
    pub reduced_velocity: f64,
    /// The (non-dimensional) amplitude it is read at.
    pub amplitude: f64,
    /// What the records say of the derivatives there, in `harmonic_fit`'s order.
    pub derivatives: [f64; 4],
    /// The factor that takes its score to the level's amplitude
    /// ([`GroupMeasure::weight`]).
    pub weight: f64,
}

impl Point {
    /// A group's measure, read at the group's reduced velocity.
    pub(super) fn at_group(m: &GroupMeasure, group_reduced_velocity: &[f64]) -> Self {
        Self {
            scored: m.scored,
            level: m.level,
            reduced_velocity: group_reduced_velocity[m.group],
            amplitude: m.amplitude,
            derivatives: m.derivatives,
            weight: m.weight,
        }
    }
}

/// Read points' reduced velocities and their four coefficients' scores.
pub(super) type Located = Vec<(f64, [f64; 4])>;

/// Per scored motion (`motions` of them, [`Point::scored`] indexing them) and level
/// (indexed by `Level as usize`), each read point's reduced velocity and its four
/// coefficients' scores: the error of `derivatives` (one per point, none where not read)
/// against what the records say, relative to the component's magnitude there, taken to
/// the level's amplitude ([`Point::weight`]). In the points' order.
pub(super) fn relative_scores(
    motions: usize,
    points: &[Point],
    derivatives: &[Option<[f64; 4]>],
) -> Vec<[Located; 3]> {
    let mut scores: Vec<[Located; 3]> = (0..motions).map(|_| Default::default()).collect();
    for (m, d) in points.iter().zip(derivatives) {
        let Some(read) = d else { continue };
        let (own, mag) = (m.derivatives, magnitudes(m.derivatives));
        let e = std::array::from_fn(|j| {
            m.weight * (read[j] - own[j]).abs() / mag[j].max(f64::MIN_POSITIVE)
        });
        scores[m.scored][m.level as usize].push((m.reduced_velocity, e));
    }
    scores
}

/// Each coefficient's scores of `located` ([`relative_scores`]), for its quantiles.
pub(super) fn columns(located: &[(f64, [f64; 4])]) -> [Vec<f64>; 4] {
    std::array::from_fn(|j| located.iter().map(|(_, e)| e[j]).collect())
}
