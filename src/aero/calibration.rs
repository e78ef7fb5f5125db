//! Calibrated bands on the derivatives, from held-out record groups.
//!
//! For each fold of the grouped cross-validation, the ensemble the model deploys (each
//! member's cell and seed) is fitted without the fold's groups, and its derivatives (the
//! members' mean) at each held-out group's reduced velocity and at the reference
//! amplitude a_ref, a trained one near the middle of the trained ones
//! ([`MotionDomain::reference_amplitude`]), are compared with what the group's records
//! say there: each record's own least-squares fit of Scanlan's model, interpolated
//! linearly in amplitude between the two records around a_ref (exact for a linear
//! section, second order in their gap for a saturated one). The comparison measures what
//! a user gets between records (bias of the regularisation and variance of the seed
//! together; the seed spread alone misses the bias). Like is compared with like: one fit
//! pooling all of a group's amplitudes, the first form of this score, counted a saturated
//! section's genuine amplitude dependence as error (bands 33-88x the error on the
//! non-linear plate, 6-9x now; BENCHMARKS). Scoring every record at its own amplitude
//! instead, tried too, made the linear study's bands 5 % narrower but let six of 30
//! samplings fall below 85 % coverage (one here): a network can be right at the
//! amplitudes it learnt and wrong between them, at the middle of the trained amplitudes,
//! where a_ref and the default reading were until 2026-12-24 (now a trained amplitude,
//! where the models are better still).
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
//! two coefficients pooled, with fewer than [`PER_COEFFICIENT_GROUPS`] groups), capped
//! (from that many groups) at [`DEPLOYED_MARGIN`] x the quantile of the deployed
//! ensemble's own scores half-way between neighbouring groups (fold ensembles without a
//! group can be far worse than the model a user gets; `between`), times the model's own
//! magnitude at that v_r, widened towards the ends of the trained v_r ([`edge_factor`]),
//! where no held-out group is.
//!
//! The same scores are taken at the lowest and at the highest trained amplitude too
//! ([`Level`]), and a band asked at another amplitude comes from the nearest two
//! ([`Calibration::half_width`]). With a_ref's quantile alone, grown as a_ref / a below
//! a_ref (the same force error is a larger derivative error there) and held above it,
//! the bands on the non-linear plate (pitch 0.5-12 degrees) were 9.7-16x the error at 1.5
//! degrees (the oracle inside at every point) and held it at 86.5-89.6 % at 10, where
//! the saturation makes the force error grow with amplitude; calibrated at the ends,
//! 3.1-4.3x with 94-98 % inside at 1.5 degrees and 88.5-89.6 % inside at 10
//! (BENCHMARKS.md, a_s 6 and 10, both forms).

mod between;
mod forces;
pub mod measure;
mod scores;
mod width;

use super::memory::Memory;
use super::model::MotionDomain;
use super::records::Motion;
use crate::control::Control;
use crate::elm::select::{Choices, FoldRows, assign_folds, fold_members, held_groups};
use crate::elm::{Dataset, Elm, ElmError};
use between::between_points;
use faer::Par;
use forces::ForceScores;
use measure::{GroupMeasure, Level};
use scores::{Point, Reader, relative_scores};
pub use width::{
    DEPLOYED_MARGIN, EDGE_GROWTH, EDGE_START, MIN_CALIBRATION_GROUPS, PER_COEFFICIENT_GROUPS,
    edge_factor, range_position,
};
use width::{capped, quantiles};

/// The bands' nominal coverage.
pub const BAND_LEVEL: f64 = 0.9;

/// A motion model's band calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Half-width of each derivative in `harmonic_fit`'s order, relative to its
    /// component's transfer-function magnitude, at [`Calibration::amplitude`].
    pub scale: [f64; 4],
    /// Held-out groups the quantiles came from.
    pub groups: usize,
    /// The amplitude (m or rad) the scores are taken to: the reference amplitude (in a
    /// file from before 2026-12-24 the middle of the trained ones).
    pub amplitude: f64,
    /// The same scales calibrated at the lowest and at the highest trained amplitude,
    /// each with its amplitude (m or rad); none in a file written before they were
    /// (version 8).
    pub ends: Option<[(f64, [f64; 4]); 2]>,
    /// The 90 % half-widths of the forces (C_L, C_M) of a history of this motion,
    /// relative to the RMS of its predicted component: the fold ensembles' errors on the
    /// single-motion rows they held out, relative to their record's (`forces`); none in a
    /// file written before they were (version 10).
    pub force: Option<[f64; 2]>,
}

impl Calibration {
    /// Half-width of each of the four derivatives `values` (in `harmonic_fit`'s order)
    /// asked at amplitude `amp`.
    pub fn half_width(&self, values: [f64; 4], amp: f64) -> [f64; 4] {
        let scale = self.scale_at(amp);
        let m = magnitudes(values);
        std::array::from_fn(|j| scale[j] * m[j])
    }

    /// The relative half-widths at amplitude `amp`, from those calibrated at the lowest,
    /// the reference and the highest trained amplitude: between two of them, the scale times
    /// the amplitude (the force error a derivative error comes from) is linear in
    /// amplitude; below the lowest that force error is held (the scale grows as 1 / amp),
    /// above the highest the scale is. (Linear in the scale itself, tried first, let the
    /// lowest amplitude's large relative errors widen the bands at every amplitude below
    /// a_ref: at 5 degrees on the non-linear plate 5x the earlier width, BENCHMARKS.md.)
    /// Without the ends (an older file), the reference's scales, grown as a_ref / amp below
    /// a_ref and not narrowed above it.
    fn scale_at(&self, amp: f64) -> [f64; 4] {
        let reference = (self.amplitude, self.scale);
        let Some([lo, hi]) = self.ends else {
            let grow = (self.amplitude / amp).max(1.0);
            return self.scale.map(|s| s * grow);
        };
        let between = |(a, p): (f64, [f64; 4]), (b, q): (f64, [f64; 4])| {
            let t = (amp - a) / (b - a);
            std::array::from_fn(|j| (a * p[j] + t * (b * q[j] - a * p[j])) / amp)
        };
        if amp == reference.0 {
            // Exactly the reference's (the default amplitude), without a rounding.
            self.scale
        } else if amp <= lo.0 {
            lo.1.map(|s| s * lo.0 / amp)
        } else if amp < reference.0 {
            between(lo, reference)
        } else if amp < hi.0 {
            between(reference, hi)
        } else {
            hi.1
        }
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
    /// What each group's records say of each scored motion at each [`Level`]
    /// ([`measure::measure_groups`]).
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
    /// The ensemble the model deploys, trained on every row: its scores between its
    /// records cap the bands ([`DEPLOYED_MARGIN`]).
    pub deployed: &'a [Elm],
    /// The motion of each row's record when it moves in one motion only.
    pub row_motion: &'a [Option<Motion>],
    /// The index of each row's record.
    pub row_record: &'a [usize],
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
    // The fold ensembles' derivatives of each measure (each group is held out by one
    // fold): harmonic_fit is linear in the forces, so the members' mean of derivatives is
    // the derivatives of the ensemble's mean forces.
    let at_groups: Vec<Point> = (input.measures.iter())
        .map(|m| Point::at_group(m, input.group_reduced_velocity))
        .collect();
    let mut held_out: Vec<Option<[f64; 4]>> = vec![None; input.measures.len()];
    let mut reader = Reader::new(input);
    let mut forces = ForceScores::new(
        data,
        input.rows,
        (&fold_of_row, input.folds),
        (input.row_motion, input.row_record),
        input.scored,
    );
    let fold_share = 1.0 / input.members.len() as f64;
    let mut score_fold = |k: usize, elm: Elm| {
        control.checkpoint().map_err(|_| ElmError::Cancelled)?;
        forces.add(data, (k, &elm), fold_share, par)?;
        let held_rows: Vec<usize> = (0..data.rows()).filter(|&r| fold_of_row[r] == k).collect();
        let held = held_groups(data.groups(), &held_rows);
        for (i, m) in input.measures.iter().enumerate() {
            if held.binary_search(&m.group).is_ok() {
                let sum = held_out[i].get_or_insert([0.0; 4]);
                reader.add(&elm, &at_groups[i], fold_share, sum);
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
    // The deployed ensemble half-way between neighbouring groups, where a scored
    // motion's level has the held-out groups the cap needs: elsewhere its scores would
    // go unused.
    let mut groups_at = vec![[0usize; 3]; input.scored.len()];
    for (m, d) in input.measures.iter().zip(&held_out) {
        if d.is_some() {
            groups_at[m.scored][m.level as usize] += 1;
        }
    }
    let between = between_points(&at_groups, input.scored.len(), |scored, level| {
        groups_at[scored][level as usize] >= PER_COEFFICIENT_GROUPS
    });
    let mut deployed: Vec<Option<[f64; 4]>> = vec![None; between.len()];
    let deployed_share = 1.0 / input.deployed.len() as f64;
    for elm in input.deployed {
        control.checkpoint().map_err(|_| ElmError::Cancelled)?;
        for (b, sum) in between.iter().zip(&mut deployed) {
            reader.add(elm, b, deployed_share, sum.get_or_insert([0.0; 4]));
        }
    }
    let held_out = relative_scores(input.scored.len(), &at_groups, &held_out);
    let deployed = relative_scores(input.scored.len(), &between, &deployed);
    let force = forces.half_widths(data, input.scored.len());
    input
        .scored
        .iter()
        .zip(held_out.into_iter().zip(deployed).zip(force))
        .map(|(s, ((out, between), force))| {
            let [lowest, reference, highest] = out;
            let groups = reference[0].len();
            if groups == 0 {
                return Err(ElmError::Empty {
                    what: "held-out record groups for the derivative bands",
                });
            }
            let [between_lowest, between_reference, between_highest] = between;
            // Between-points were read only where a level has the groups a quantile per
            // coefficient needs (`groups_at`); elsewhere the held-out quantile stands.
            let scale = |out: [Vec<f64>; 4], between: [Vec<f64>; 4]| {
                if between[0].is_empty() {
                    quantiles(out)
                } else {
                    capped(quantiles(out), quantiles(between))
                }
            };
            let ends = (!lowest[0].is_empty() && !highest[0].is_empty()).then(|| {
                [
                    (Level::Lowest.of(s.domain), scale(lowest, between_lowest)),
                    (Level::Highest.of(s.domain), scale(highest, between_highest)),
                ]
            });
            Ok(Calibration {
                scale: scale(reference, between_reference),
                groups,
                amplitude: Level::Reference.of(s.domain),
                ends,
                force,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_widths_are_linear_in_amplitude_between_the_calibrated_ones() {
        let c = Calibration {
            scale: [0.02; 4],
            groups: 9,
            amplitude: 0.05,
            ends: Some([(0.01, [0.10; 4]), (0.09, [0.04; 4])]),
            force: None,
        };
        // Magnitudes 5 (lift) and 1 (moment): half-width = scale x magnitude.
        let values = [3.0, 4.0, 0.6, 0.8];
        let at = |amp| c.half_width(values, amp);
        let close = |got: [f64; 4], scale: f64| {
            (got.iter().zip([5.0, 5.0, 1.0, 1.0])).all(|(g, m)| (g - scale * m).abs() < 1e-12)
        };
        assert!(close(at(0.05), 0.02));
        // Scale x amplitude 0.001 at 0.01 and at 0.05, 0.0036 at 0.09: linear between.
        assert!(
            close(at(0.03), 0.001 / 0.03),
            "between the lowest and the middle"
        );
        assert!(close(at(0.07), 0.00230 / 0.07), "half-way to the highest");
        assert!(
            close(at(0.09), 0.04) && close(at(0.2), 0.04),
            "held above the highest"
        );
        assert!(close(at(0.005), 0.2), "as 1 / amplitude below the lowest");
        // An older file's calibration: the middle's, grown below it, held above.
        let old = Calibration { ends: None, ..c };
        assert!(close(old.half_width(values, 0.025), 0.04));
        assert!(close(old.half_width(values, 0.09), 0.02));
    }
}
