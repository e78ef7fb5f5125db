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
//! (from that many groups) at [`DEPLOYED_MARGIN`] x the largest of the deployed
//! ensemble's own scores half-way between neighbouring groups at the [`NEAREST_SCORES`]
//! points nearest the reduced velocity asked (fold ensembles without a group can be far
//! worse than the model a user gets, `between`; and one width over the range must be
//! several times the typical error where the model is worst), times the model's own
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
mod scale;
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
pub(crate) use scale::magnitudes;
pub use scale::{Calibration, LevelScores};
use scores::{Point, Reader, columns, relative_scores};
pub use width::{
    DEPLOYED_MARGIN, EDGE_GROWTH, EDGE_START, MIN_CALIBRATION_GROUPS, NEAREST_SCORES,
    PER_COEFFICIENT_GROUPS, UNIFORM_EDGE_GROWTH, edge_factor, range_position, uniform_edge_factor,
};
use width::{capped, quantiles};

/// The bands' nominal coverage.
pub const BAND_LEVEL: f64 = 0.9;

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
            let groups = out[Level::Reference as usize].len();
            if groups == 0 {
                return Err(ElmError::Empty {
                    what: "held-out record groups for the derivative bands",
                });
            }
            // Between-points were read only where a level has the groups a quantile per
            // coefficient needs (`groups_at`); elsewhere the held-out quantile stands.
            let levels: [LevelScores; 3] = std::array::from_fn(|l| LevelScores {
                held_out: if out[l].is_empty() {
                    [f64::NAN; 4]
                } else {
                    quantiles(columns(&out[l]))
                },
                between: between[l].clone(),
            });
            let uniform = |l: Level| {
                let level = &levels[l as usize];
                if level.between.is_empty() {
                    level.held_out
                } else {
                    capped(level.held_out, quantiles(columns(&level.between)))
                }
            };
            let ends = (!out[0].is_empty() && !out[2].is_empty())
                .then(|| [Level::Lowest, Level::Highest].map(|l| (l.of(s.domain), uniform(l))));
            let scale = uniform(Level::Reference);
            let local = levels.iter().any(|l| !l.between.is_empty());
            Ok(Calibration {
                scale,
                groups,
                amplitude: Level::Reference.of(s.domain),
                ends,
                force,
                local: local.then(|| Box::new(levels)),
            })
        })
        .collect()
}
