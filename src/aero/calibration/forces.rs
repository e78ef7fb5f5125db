//! The force bands: each fold ensemble's C_L and C_M on the single-motion rows its fold
//! held out, against the records' own, relative to the RMS of the record's coefficient.
//! A history's forces come straight from the networks (no harmonic fit between), so their
//! band is a plain pooled quantile of those pointwise scores, one per motion and
//! coefficient, times the RMS of the predicted component. In coefficient units alone (the
//! first form) the bands held 92-99 % of a study sampling's samples but the bundled
//! model's heave lift at v_r 2-3 at a third, 4-38x outside: a heave record's forces grow
//! as K^2 towards low v_r, and so do their errors.

use super::{BAND_LEVEL, Scored};
use crate::aero::records::Motion;
use crate::elm::{Dataset, Elm, ElmError};
use faer::{Mat, Par};

/// The fold ensembles' predictions at the held-out rows, summed over members.
pub(super) struct ForceScores {
    /// Each scored row: its dataset row and its scored motion's index.
    rows: Vec<(usize, usize)>,
    /// Each scored row's record's RMS of C_L and C_M (over the rows the network has).
    rms: Vec<[f64; 2]>,
    /// Per fold, the positions in `rows` it holds out.
    by_fold: Vec<Vec<usize>>,
    /// Per position, the members' share-weighted sum of (C_L, C_M).
    sums: Vec<[f64; 2]>,
}

impl ForceScores {
    /// The rows of `rows` (the selection's) that some fold holds out
    /// (`fold_of_row[r] < folds`) and that come from a single-motion record of a scored
    /// motion (`row_motion`; `row_record`: each row's record).
    pub(super) fn new(
        data: &Dataset<'_>,
        rows: &[usize],
        (fold_of_row, folds): (&[usize], usize),
        (row_motion, row_record): (&[Option<Motion>], &[usize]),
        scored: &[Scored<'_>],
    ) -> Self {
        let y = data.targets();
        let records = row_record.iter().max().map_or(0, |m| m + 1);
        let mut squares = vec![[0.0; 3]; records];
        for (r, &k) in row_record.iter().enumerate() {
            let s = &mut squares[k];
            (s[0], s[1], s[2]) = (
                s[0] + y[(r, 0)].powi(2),
                s[1] + y[(r, 1)].powi(2),
                s[2] + 1.0,
            );
        }
        let rms_of = |k: usize| [0, 1].map(|t| (squares[k][t] / squares[k][2]).sqrt());
        let mut by_fold = vec![Vec::new(); folds];
        let (mut kept, mut rms) = (Vec::new(), Vec::new());
        for &r in rows {
            let motion = row_motion[r].and_then(|m| scored.iter().position(|s| s.motion == m));
            if let (Some(i), Some(fold)) = (motion, by_fold.get_mut(fold_of_row[r])) {
                fold.push(kept.len());
                kept.push((r, i));
                rms.push(rms_of(row_record[r]));
            }
        }
        Self {
            sums: vec![[0.0; 2]; kept.len()],
            rows: kept,
            rms,
            by_fold,
        }
    }

    /// Adds `share` x the forces of `elm` (fold `k`'s network) at the rows fold `k` held out.
    pub(super) fn add(
        &mut self,
        data: &Dataset<'_>,
        (k, elm): (usize, &Elm),
        share: f64,
        par: Par,
    ) -> Result<(), ElmError> {
        let at = &self.by_fold[k];
        if at.is_empty() {
            return Ok(());
        }
        let x = data.inputs();
        let held = Mat::from_fn(at.len(), x.ncols(), |i, j| x[(self.rows[at[i]].0, j)]);
        let out = elm.predict(held.as_ref(), par)?;
        for (i, &p) in at.iter().enumerate() {
            for t in 0..2 {
                self.sums[p][t] += share * out[(i, t)];
            }
        }
        Ok(())
    }

    /// Per scored motion (of `motions`), the [`BAND_LEVEL`] quantile of the |C_L| and
    /// |C_M| errors over its held-out rows, each relative to its record's RMS; None for a
    /// motion without any.
    pub(super) fn half_widths(&self, data: &Dataset<'_>, motions: usize) -> Vec<Option<[f64; 2]>> {
        let y = data.targets();
        (0..motions)
            .map(|m| {
                let errors = |t: usize| -> Vec<f64> {
                    (self.rows.iter().zip(&self.sums).zip(&self.rms))
                        .filter(|(((_, i), _), _)| *i == m)
                        .map(|((&(r, _), s), rms)| {
                            (s[t] - y[(r, t)]).abs() / rms[t].max(f64::MIN_POSITIVE)
                        })
                        .collect()
                };
                let (lift, moment) = (errors(0), errors(1));
                (!lift.is_empty()).then(|| [quantile(lift), quantile(moment)])
            })
            .collect()
    }
}

/// The empirical [`BAND_LEVEL`] quantile of `v` (not empty): the ceil(level n)-th smallest.
/// With hundreds of pooled rows the conformal rank's + 1 changes nothing.
fn quantile(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let rank = ((BAND_LEVEL * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quantile_is_the_empirical_order_statistic() {
        let v: Vec<f64> = (1..=20).rev().map(f64::from).collect();
        assert_eq!(quantile(v), 18.0);
        assert_eq!(quantile(vec![2.0]), 2.0);
    }
}
