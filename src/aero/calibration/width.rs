//! How wide a band is: the split-conformal quantile of a level's scores, the cap from the
//! deployed ensemble's scores between its records, and the widening towards the ends of
//! the trained reduced velocities, where no held-out group is.

use super::BAND_LEVEL;

/// Fewest held-out groups for which the split-conformal quantile at [`BAND_LEVEL`] exists
/// once a component pools its two coefficients' scores: 2n of them need
/// ceil(0.9 (2n + 1)) <= 2n. Below, the largest score is used, without the guarantee.
pub const MIN_CALIBRATION_GROUPS: usize = 5;

/// Fewest held-out groups for a quantile per coefficient (n scores: ceil(0.9 (n + 1)) <=
/// n). From here each derivative has its own width; below, a component's two coefficients
/// pool their scores to keep the guarantee (down to [`MIN_CALIBRATION_GROUPS`]).
pub const PER_COEFFICIENT_GROUPS: usize = 9;

/// How much wider than the deployed ensemble's own 90 % quantile of scores half-way
/// between its records a band may be, below the held-out quantile, when there are at
/// least [`PER_COEFFICIENT_GROUPS`] held-out groups.
///
/// Why: the held-out quantile scores fold ensembles, each without a group, and where a
/// record's absence is what makes their error they are far worse than the ensemble the
/// model deploys. In the sampling study (60 noise-free samplings, two seeds, 480 sampling
/// x derivative pairs) the held-out quantile was 0.3-1,400x the 90 % quantile of the
/// deployed model's errors on the evaluation grid (median 1.3-1.4x, 90th percentile
/// 6-10x). The deployed ensemble is read where a user reads it, between its records, and
/// scored against the cubic through the four nearest groups' own fits (`between_points`).
/// Its scores at the records themselves, the cap's first form, are zero where a network
/// passes through them (seed 2027's case 14, heave), and needed a floor under the cap
/// (0.3 x the held-out quantile) that kept the median width at 3.22 and 3.18x; between
/// the records such a network scores what it misses. Of 1.1-1.5 (six study sets: two
/// seeds, noise-free, 1 % and 5 %; BENCHMARKS.md, "Between the records"), 1.2 is the
/// narrowest that moves no set's lowest sampling (noise-free 86.9 and 93.3 %), with
/// median half-widths 2.94 and 2.80x the median error (3.22 and 3.18x with the records'
/// own scores). With fewer groups the held-out quantile stands: capped from 5 groups,
/// seed 2027's 5 % set fell from 89.1 to 77.5 % at its lowest sampling, and the
/// non-linear plate's default records (8 groups) keep their bands.
pub const DEPLOYED_MARGIN: f64 = 1.2;

/// Where the bands start to widen towards the ends of the trained reduced velocities:
/// at this fraction of the half-range from its middle (xi, 0 at the middle, 1 at the
/// ends).
pub const EDGE_START: f64 = 0.7;

/// How much wider the bands are at the ends of the trained reduced velocities (linear in
/// xi from [`EDGE_START`]; beyond the ends, where a model extrapolates, they keep growing).
///
/// Why: the lowest and highest v_r never leave the training rows, so every held-out group
/// a quantile comes from is interior, while the deployed model's errors are largest in
/// the outer fifth of its range. The sampling study's two-member models (30 noise-free
/// samplings per seed; BENCHMARKS.md, "Where the bands miss") had 10-21 % of their points
/// outside a uniform band at xi 0.8-1.0 and 0-2 % near the middle; its lowest sampling
/// covered 82.6 %. Of 128 shapes measured offline on those models this one holds every
/// sampling of both seeds at >= 85 % (lowest 87.1 and 93.4 %) for the least width (3.76
/// and 3.52x the median error, from 3.36 and 3.37).
pub const EDGE_GROWTH: f64 = 0.5;

/// Where `v_r` lies in the trained `range`: 0 at its middle, 1 at either end (xi; above
/// 1 outside). The bands miss most in the outer fifth (BENCHMARKS.md, "Where the bands
/// miss"), where the calibration has no held-out group: the range's end groups always
/// train.
pub fn range_position(v_r: f64, range: [f64; 2]) -> f64 {
    let half = 0.5 * (range[1] - range[0]);
    (v_r - 0.5 * (range[0] + range[1])).abs() / half.max(f64::MIN_POSITIVE)
}

/// The factor on a band's half-width at `v_r` for a model trained over reduced
/// velocities `range` (see [`EDGE_GROWTH`]).
pub fn edge_factor(v_r: f64, range: [f64; 2]) -> f64 {
    if range[1] <= range[0] {
        return 1.0;
    }
    let xi = range_position(v_r, range);
    1.0 + EDGE_GROWTH * ((xi - EDGE_START) / (1.0 - EDGE_START)).max(0.0)
}

/// The split-conformal quantile of `scores` (not empty) at `level`: the
/// ceil(level (n + 1))-th smallest, or the largest when there are too few.
fn conformal_quantile(mut scores: Vec<f64>, level: f64) -> f64 {
    scores.sort_by(f64::total_cmp);
    let n = scores.len();
    let rank = ((level * (n + 1) as f64).ceil() as usize).clamp(1, n);
    scores[rank - 1]
}

/// The band's relative half-widths from the held-out quantiles `held_out` and the
/// deployed ensemble's quantiles `between` of its scores between the records:
/// [`DEPLOYED_MARGIN`] x `between`, never above `held_out` (`held_out` itself where
/// either is not a finite score: no cap from a failed read).
pub(super) fn capped(held_out: [f64; 4], between: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|j| {
        let (out, cap) = (held_out[j], DEPLOYED_MARGIN * between[j]);
        if out.is_finite() && cap.is_finite() {
            cap.min(out)
        } else {
            out
        }
    })
}

/// The relative half-widths of one level's scores (per coefficient, in `harmonic_fit`'s
/// order). A quantile per coefficient: the two coefficients of a component share its
/// magnitude but not their errors (the sampling study, 12 noise-free cases: median
/// half-width 5.6x the median error pooled, 4.3x per coefficient, the lowest coverage
/// 90 % either way). With too few groups for that, pooling doubles the scores behind
/// each quantile.
pub(super) fn quantiles(scores: [Vec<f64>; 4]) -> [f64; 4] {
    if scores[0].len() >= PER_COEFFICIENT_GROUPS {
        scores.map(|s| conformal_quantile(s, BAND_LEVEL))
    } else {
        let [a, b, c, d] = scores;
        let lift = conformal_quantile([a, b].concat(), BAND_LEVEL);
        let moment = conformal_quantile([c, d].concat(), BAND_LEVEL);
        [lift, lift, moment, moment]
    }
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
    fn a_band_is_capped_by_the_deployed_ensembles_scores_between_the_records() {
        // Held-out quantiles 0.1; between the records 0.05 (capped at 0.06), 0.09 (1.2 x
        // 0.09 > 0.1: the held-out), 0.0 (a network right everywhere between: 0), 0.2
        // (never above the held-out).
        let got = capped([0.1; 4], [0.05, 0.09, 0.0, 0.2]);
        let want = [0.06, 0.1, 0.0, 0.1];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{got:?}");
        }
        // A score that is not finite caps nothing (and does not panic).
        let odd = capped(
            [0.1, f64::NAN, 0.1, 0.1],
            [f64::NAN, 0.05, f64::INFINITY, 0.05],
        );
        assert_eq!(odd[0], 0.1);
        assert!(odd[1].is_nan());
        assert_eq!(odd[2], 0.1);
    }

    #[test]
    fn bands_widen_linearly_over_the_outer_part_of_the_trained_range() {
        let r = [2.0, 16.0];
        // The middle (v_r 9) out to xi 0.7 (v_r 4.1 and 13.9): as calibrated.
        for v in [9.0, 4.2, 13.8, 11.0] {
            assert_eq!(edge_factor(v, r), 1.0, "v_r {v}");
        }
        let close = |v: f64, f: f64| (edge_factor(v, r) - f).abs() < 1e-12;
        assert!(close(16.0, 1.5) && close(2.0, 1.5), "the ends");
        assert!(close(14.95, 1.25), "half-way from xi 0.7 to the end");
        assert!(close(18.1, 2.0), "extrapolated: xi 1.3 keeps growing");
        assert_eq!(edge_factor(5.0, [5.0, 5.0]), 1.0, "one reduced velocity");
    }
}
