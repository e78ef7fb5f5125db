//! Calibrated bands on the derivatives, from held-out record groups.
//!
//! For each fold of the grouped cross-validation, the ensemble the model deploys (each
//! member's cell and seed) is fitted without the fold's groups, and its derivatives (the
//! members' mean) at each held-out group's
//! reduced velocity and at the reference amplitude a_ref, the middle of the trained
//! ones, are compared with what the group's records say there: each record's own
//! least-squares fit of Scanlan's model, interpolated linearly in amplitude between the
//! two records around a_ref (exact for a linear section, second order in their gap for a
//! saturated one). The comparison measures what a user gets between records (bias of the
//! regularisation and variance of the seed together; the seed spread alone misses the
//! bias). Like is compared with like: one fit pooling all of a group's amplitudes, the
//! first form of this score, counted a saturated section's genuine amplitude dependence
//! as error (bands 33-88x the error on the non-linear plate, 6-9x now; BENCHMARKS).
//! Scoring every record at its own amplitude instead, tried too, made the linear study's
//! bands 5 % narrower but let six of 30 samplings fall below 85 % coverage (one here): a
//! network can be right at the amplitudes it learnt and wrong between them, at a_ref,
//! where derivatives are read by default.
//!
//! Scores are relative to the magnitude of the component's transfer function,
//! |c_v + i c_d| for its velocity and displacement coefficients (H1 and H4 for C_Lh, ...):
//! the error measure of the derivatives against an oracle, and one that the records'
//! errors share across reduced velocities (scores normalised by v_r^2, tried first, were
//! dominated by the low-v_r groups and made the bands four times the error near flutter).
//! A fit's force error is about the same at every amplitude, so a derivative's error goes
//! as 1 / a: a group whose records lie all below or all above a_ref is scored at its
//! nearest record's amplitude a, taken to a_ref as score x a / a_ref. The band's
//! half-width is the scores' split-conformal quantile (per derivative; per component, its
//! two coefficients pooled, with fewer than [`PER_COEFFICIENT_GROUPS`] groups) times the
//! model's own magnitude at that v_r, and it grows as a_ref / a when derivatives are
//! asked at an amplitude a below a_ref (the same force error is a larger derivative error
//! there). Above a_ref it is not narrowed: on the non-linear plate the oracle is inside
//! at 91-92 % of the points at 10 degrees (a_ref 6.25), where the saturation makes the
//! force error grow with amplitude.

use super::derivatives::{harmonic_fit, scanlan_fit};
use super::memory::Memory;
use super::model::MotionDomain;
use super::records::{Motion, RecordKind};
use crate::control::Control;
use crate::elm::select::{Choices, FoldRows, assign_folds, fold_members, held_groups};
use crate::elm::{Dataset, Elm, ElmError, Scratch};
use faer::Par;
use std::f64::consts::PI;

/// The bands' nominal coverage.
pub const BAND_LEVEL: f64 = 0.9;

/// Fewest held-out groups for which the split-conformal quantile at [`BAND_LEVEL`] exists
/// once a component pools its two coefficients' scores: 2n of them need
/// ceil(0.9 (2n + 1)) <= 2n. Below, the largest score is used, without the guarantee.
pub const MIN_CALIBRATION_GROUPS: usize = 5;

/// Fewest held-out groups for a quantile per coefficient (n scores: ceil(0.9 (n + 1)) <=
/// n). From here each derivative has its own width; below, a component's two coefficients
/// pool their scores to keep the guarantee (down to [`MIN_CALIBRATION_GROUPS`]).
pub const PER_COEFFICIENT_GROUPS: usize = 9;

/// A motion model's band calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Half-width of each derivative in `harmonic_fit`'s order, relative to its
    /// component's transfer-function magnitude.
    pub scale: [f64; 4],
    /// Held-out groups the quantiles came from.
    pub groups: usize,
    /// The amplitude (m or rad) the scores are taken to: the middle of the trained ones.
    pub amplitude: f64,
}

impl Calibration {
    /// Half-width of each of the four derivatives `values` (in `harmonic_fit`'s order)
    /// asked at amplitude `amp`.
    pub fn half_width(&self, values: [f64; 4], amp: f64) -> [f64; 4] {
        let grow = (self.amplitude / amp).max(1.0);
        let m = magnitudes(values);
        std::array::from_fn(|j| self.scale[j] * m[j] * grow)
    }

    /// Whether the quantile carries the conformal guarantee (see
    /// [`MIN_CALIBRATION_GROUPS`]).
    pub fn is_conformal(&self) -> bool {
        self.groups >= MIN_CALIBRATION_GROUPS
    }
}

/// Each coefficient's component magnitude |c_v + i c_d| (pairs 0-1 and 2-3).
pub(crate) fn magnitudes(c: [f64; 4]) -> [f64; 4] {
    let (l, m) = (c[0].hypot(c[1]), c[2].hypot(c[3]));
    [l, l, m, m]
}

/// The split-conformal quantile of `scores` (not empty) at `level`: the
/// ceil(level (n + 1))-th smallest, or the largest when there are too few.
fn conformal_quantile(mut scores: Vec<f64>, level: f64) -> f64 {
    scores.sort_by(f64::total_cmp);
    let n = scores.len();
    let rank = ((level * (n + 1) as f64).ceil() as usize).clamp(1, n);
    scores[rank - 1]
}

/// A motion whose single-motion records are scored.
pub struct Scored<'a> {
    /// The motion.
    pub motion: Motion,
    /// The data's column of its first input (0 for a one-motion network, 0 or the
    /// memory's width for a coupled one).
    pub column: usize,
    /// Where it was trained (its amplitudes set the scores' reference).
    pub domain: &'a MotionDomain,
}

/// What [`calibrate`] needs of a network's training set.
pub struct CalibrationInput<'a> {
    /// Every training row.
    pub data: &'a Dataset<'a>,
    /// What each group's records say of each scored motion ([`measure_groups`]).
    pub measures: &'a [GroupMeasure],
    /// Reduced velocity of each group id.
    pub group_reduced_velocity: &'a [f64],
    /// Groups that never leave the training rows.
    pub train_only: &'a [usize],
    /// Folds (at most the held-out groups).
    pub folds: usize,
    /// Each ensemble member's choices, member 0's first (its seed, the training's, also
    /// draws the folds): a fold's network is the ensemble the model deploys, without the
    /// fold's groups.
    pub members: &'a [Choices<'a>],
    /// Chord B (m).
    pub width: f64,
    /// The motions to calibrate.
    pub scored: &'a [Scored<'a>],
    /// The rows the selection saw (every row, or the thinned ones): each fold network
    /// takes those outside its fold, as the selection's did.
    pub rows: &'a [usize],
    /// The lag states of the network's inputs.
    pub memory: &'a Memory,
}

/// The calibration of each scored motion (see the module documentation), from the same
/// fold networks: a held-out group's single-motion records of a motion are scored on it.
pub fn calibrate(
    input: &CalibrationInput<'_>,
    control: Control<'_>,
    par: Par,
) -> Result<Vec<Calibration>, ElmError> {
    let data = input.data;
    let Some(first) = input.members.first() else {
        return Err(ElmError::Empty {
            what: "ensemble members of the band calibration",
        });
    };
    let fold_of_row = assign_folds(data.groups(), input.folds, first.seed, input.train_only)?;
    let b = input.width;
    // The fold ensembles' derivatives of each measure (each group is held out by one
    // fold): harmonic_fit is linear in the forces, so the members' mean of derivatives is
    // the derivatives of the ensemble's mean forces.
    let mut derivatives: Vec<Option<[f64; 4]>> = vec![None; input.measures.len()];
    let share = 1.0 / input.members.len() as f64;
    let mut scratch = Scratch::default();
    let mut x = vec![0.0; data.inputs().ncols()];
    let mut score_fold = |k: usize, elm: Elm| {
        control.checkpoint().map_err(|_| ElmError::Cancelled)?;
        let held_rows: Vec<usize> = (0..data.rows()).filter(|&r| fold_of_row[r] == k).collect();
        let held = held_groups(data.groups(), &held_rows);
        let held_measures = (input.measures.iter().enumerate())
            .filter(|(_, m)| held.binary_search(&m.group).is_ok());
        for (i, m) in held_measures {
            let s = &input.scored[m.scored];
            let v_r = input.group_reduced_velocity[m.group];
            let scale = if s.motion == Motion::Heave { b } else { 1.0 };
            let u = s.domain.mean_wind_speed;
            // The other motion at rest (a coupled network's other columns).
            x.fill(0.0);
            let mut forces = |f: &[f64]| {
                x[s.column..s.column + f.len()].copy_from_slice(f);
                let mut out = [0.0; 2];
                elm.predict_one(&x, &mut scratch, &mut out);
                (out[0], out[1])
            };
            let amp = m.amplitude * scale;
            let (fold, _) = harmonic_fit(&mut forces, input.memory, s.motion, b, u, v_r, amp);
            let sum = derivatives[i].get_or_insert([0.0; 4]);
            for j in 0..4 {
                sum[j] += share * fold[j];
            }
        }
        Ok(())
    };
    let split = FoldRows {
        rows: input.rows,
        fold_of_row: &fold_of_row,
        folds: input.folds,
    };
    for &choices in input.members {
        fold_members(data, split, choices, control, par, &mut score_fold)?;
    }
    let mut scores: Vec<[Vec<f64>; 4]> = input.scored.iter().map(|_| Default::default()).collect();
    for (m, d) in input.measures.iter().zip(&derivatives) {
        let Some(fold) = d else { continue };
        let (own, mag) = (m.derivatives, magnitudes(m.derivatives));
        for j in 0..4 {
            let e = m.weight * (fold[j] - own[j]).abs() / mag[j].max(f64::MIN_POSITIVE);
            scores[m.scored][j].push(e);
        }
    }
    input
        .scored
        .iter()
        .zip(scores)
        .map(|(s, scores)| {
            let groups = scores[0].len();
            if groups == 0 {
                return Err(ElmError::Empty {
                    what: "held-out record groups for the derivative bands",
                });
            }
            // A quantile per coefficient: the two coefficients of a component share its
            // magnitude but not their errors (the sampling study, 12 noise-free cases:
            // median half-width 5.6x the median error pooled, 4.3x per coefficient, the
            // lowest coverage 90 % either way). With too few groups for that, pooling
            // doubles the scores behind each quantile.
            let scale = if groups >= PER_COEFFICIENT_GROUPS {
                scores.map(|s| conformal_quantile(s, BAND_LEVEL))
            } else {
                let [a, b, c, d] = scores;
                let lift = conformal_quantile([a, b].concat(), BAND_LEVEL);
                let moment = conformal_quantile([c, d].concat(), BAND_LEVEL);
                [lift, lift, moment, moment]
            };
            Ok(Calibration {
                scale,
                groups,
                amplitude: mid(s.domain.amplitude),
            })
        })
        .collect()
}

/// What one group's records say of one scored motion at the reference amplitude a_ref
/// (see `measured`).
pub struct GroupMeasure {
    /// The group.
    pub group: usize,
    /// The motion's index in the scored motions.
    pub scored: usize,
    /// The (non-dimensional) amplitude it is measured at: a_ref, or the nearest record's
    /// when all of the group's records lie on one side of it.
    pub amplitude: f64,
    /// The derivatives there, in `harmonic_fit`'s order.
    pub derivatives: [f64; 4],
    /// amplitude / a_ref: a derivative's error goes as 1 / amplitude for a force error
    /// that is the same at every amplitude, so a score measured away from a_ref is taken
    /// to it with this factor.
    pub weight: f64,
}

/// Every group's measure of every scored motion, in (group, motion) order: the reference
/// of the bands' scores and of the selection's derivative probe (`records`: each row's
/// record; `kinds`: its kind; groups without single-motion records of a motion are left
/// out).
pub fn measure_groups(
    data: &Dataset<'_>,
    kinds: &[RecordKind],
    records: &[usize],
    group_reduced_velocity: &[f64],
    scored: &[Scored<'_>],
) -> Vec<GroupMeasure> {
    let mut out = Vec::new();
    for (group, &v_r) in group_reduced_velocity.iter().enumerate() {
        let kk = 2.0 * PI / v_r;
        for (i, s) in scored.iter().enumerate() {
            let members: Vec<usize> = (0..data.rows())
                .filter(|&r| data.groups()[r] == group && kinds[r].single() == Some(s.motion))
                .collect();
            let reference = mid(s.domain.amplitude_nondimensional);
            if let Some((a, d)) = measured(data, records, &members, s.column, kk, reference) {
                out.push(GroupMeasure {
                    group,
                    scored: i,
                    amplitude: a,
                    derivatives: d,
                    weight: a / reference,
                });
            }
        }
    }
    out
}

/// A held-out group's measured derivatives of one motion at the reference amplitude
/// `reference` (non-dimensional; `members`: its single-motion rows, features from
/// `column`): each record's own Scanlan fit at its amplitude, interpolated linearly in
/// amplitude between the two records around `reference` (exact for a linear section,
/// second order in their gap for a saturated one); below or above the records'
/// amplitudes, the nearest record's. Returns that amplitude and its derivatives.
fn measured(
    data: &Dataset<'_>,
    record_of_row: &[usize],
    members: &[usize],
    column: usize,
    kk: f64,
    reference: f64,
) -> Option<(f64, [f64; 4])> {
    let mut records: Vec<usize> = members.iter().map(|&r| record_of_row[r]).collect();
    records.sort_unstable();
    records.dedup();
    let points: Vec<(f64, [f64; 4])> = records
        .iter()
        .map(|&record| {
            let rows: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&r| record_of_row[r] == record)
                .collect();
            let features: Vec<[f64; 3]> = rows
                .iter()
                .map(|&r| std::array::from_fn(|d| data.inputs()[(r, column + d)]))
                .collect();
            let target = |j| rows.iter().map(|&r| data.targets()[(r, j)]).collect();
            let (cl, cm): (Vec<f64>, Vec<f64>) = (target(0), target(1));
            (
                amplitude(&features, kk),
                scanlan_fit(&features, &cl, &cm, kk).0,
            )
        })
        .collect();
    at_reference(points, reference)
}

/// The derivatives of `points` (amplitude, derivatives) at `reference`: interpolated
/// linearly between the two points around it, or the nearest point's outside them.
fn at_reference(mut points: Vec<(f64, [f64; 4])>, reference: f64) -> Option<(f64, [f64; 4])> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let above = points.partition_point(|p| p.0 < reference);
    match (above.checked_sub(1).map(|i| points[i]), points.get(above)) {
        (Some((a, p)), Some(&(b, q))) => {
            let t = (reference - a) / (b - a);
            let d = std::array::from_fn(|j| p[j] + t * (q[j] - p[j]));
            Some((reference, d))
        }
        (Some(below), None) => Some(below),
        (None, above) => above.copied(),
    }
}

/// The middle of a motion's trained amplitudes: the scores' reference amplitude.
fn mid(range: [f64; 2]) -> f64 {
    0.5 * (range[0] + range[1])
}

/// The amplitude of a harmonic motion from its rows' features (displacement, velocity
/// and acceleration, non-dimensional) at reduced frequency `kk`: the mean of
/// sqrt(x^2 + (x' / K)^2), which is the amplitude at every point of a harmonic.
fn amplitude(features: &[[f64; 3]], kk: f64) -> f64 {
    let sum: f64 = features.iter().map(|f| f[0].hypot(f[1] / kk)).sum();
    sum / features.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quantile_is_the_conformal_order_statistic() {
        let s: Vec<f64> = (1..=19).map(f64::from).collect();
        // ceil(0.9 * 20) = 18.
        assert_eq!(conformal_quantile(s, 0.9), 18.0);
        // Too few scores: the largest.
        assert_eq!(conformal_quantile(vec![3.0, 1.0, 2.0], 0.9), 3.0);
    }

    #[test]
    fn measured_derivatives_are_interpolated_to_the_reference_amplitude() {
        let points = vec![
            (0.3, [3.0; 4]),
            (0.1, [1.0; 4]),
            (0.2, [2.0, 2.0, 4.0, 0.0]),
        ];
        // Between 0.2 and 0.3, a quarter of the way.
        let (a, d) = at_reference(points.clone(), 0.225).unwrap();
        assert_eq!(a, 0.225);
        for (got, want) in d.iter().zip([2.25, 2.25, 3.75, 0.75]) {
            assert!((got - want).abs() < 1e-12, "{d:?}");
        }
        // Outside the records' amplitudes: the nearest record, at its own amplitude.
        assert_eq!(at_reference(points.clone(), 0.05), Some((0.1, [1.0; 4])));
        assert_eq!(at_reference(points, 0.4), Some((0.3, [3.0; 4])));
        assert_eq!(at_reference(Vec::new(), 0.2), None);
    }

    #[test]
    fn a_harmonic_records_amplitude_is_read_at_every_point() {
        // x = A sin(t), non-dimensional velocity K A cos(t), acceleration -K^2 A sin(t),
        // at a handful of unevenly spaced phases (a thinned record).
        let (a, kk) = (0.07, 0.6);
        let rows: Vec<[f64; 3]> = [0.1, 0.9, 2.0, 4.4, 5.1]
            .iter()
            .map(|&t: &f64| [a * t.sin(), kk * a * t.cos(), -kk * kk * a * t.sin()])
            .collect();
        assert!((amplitude(&rows, kk) - a).abs() < 1e-15);
    }
}
