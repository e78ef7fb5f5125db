//! How wide a band is: the split-conformal quantile of a level's scores, the cap from the
//! deployed ensemble's scores between its records nearest the reduced velocity asked, and
//! the widening towards the ends of the trained reduced velocities, where no held-out
//! group is.

use super::BAND_LEVEL;
use super::scale::LevelScores;

/// Fewest held-out groups for which the split-conformal quantile at [`BAND_LEVEL`] exists
/// once a component pools its two coefficients' scores: 2n of them need
/// ceil(0.9 (2n + 1)) <= 2n. Below, the largest score is used, without the guarantee.
pub const MIN_CALIBRATION_GROUPS: usize = 5;

/// Fewest held-out groups for a quantile per coefficient (n scores: ceil(0.9 (n + 1)) <=
/// n). From here each derivative has its own width; below, a component's two coefficients
/// pool their scores to keep the guarantee (down to [`MIN_CALIBRATION_GROUPS`]).
pub const PER_COEFFICIENT_GROUPS: usize = 9;

/// How much wider than the deployed ensemble's own scores half-way between its records a
/// band may be, below the held-out quantile, when there are at least
/// [`PER_COEFFICIENT_GROUPS`] held-out groups: since 2026-12-25 than the largest of the
/// [`NEAREST_SCORES`] nearest the reduced velocity asked (`local_scale`), before than
/// their 90 % quantile over the range (still [`super::Calibration::scale`], what a
/// model's summary reports). The figures below are of that first form.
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

/// How many of the deployed ensemble's scores between the records, those nearest a
/// reduced velocity, set a band there (`local_scale`).
///
/// Why: a model's errors are far from uniform over the reduced velocities, so one width
/// per derivative over the whole range must be several times the typical error to hold
/// where the model is worst: in the sampling study even a factor chosen per sampling
/// with the oracle in hand left the uniform bands 2.9-3.1x the median error at 85 %
/// coverage, 3.3-3.4x at 90 % (three seeds, 30 noise-free samplings each; BENCHMARKS.md,
/// "Bands from the scores nearest each reduced velocity"). The largest of the nearest
/// three follows where the errors are without trusting one point. Of 720 rules measured
/// offline on seeds 2026 and 2027 (2, 3, 4 or 6 nearest, their largest or RMS, margins
/// 0.8-2, floors under them, the edge shapes below), this one with [`DEPLOYED_MARGIN`]
/// kept every sampling of both at >= 87 % (narrower ones, at 2.0-2.2x, held 85-86 %,
/// margins larger or more points held more at more width): retrained, lowest
/// 87.4 and 91.3 %, mean 96.2 %, median half-widths 2.35 and 2.37x the median error
/// (one width over the range: 4.51 and 4.03x); the held-out seed 2028 87.5 % at 2.62x
/// (4.08x). At 5 % noise the scores between the records are noisy too: mean 92.3 %, but
/// the lowest sampling 76.1 % (one width: 98.3 and 85.9 %, at 6.2x; 4.2x now).
pub const NEAREST_SCORES: usize = 3;

/// Where the derivative bands start to widen towards the ends of the trained reduced
/// velocities: at this fraction of the half-range from its middle (xi, 0 at the middle,
/// 1 at the ends).
pub const EDGE_START: f64 = 0.7;

/// How much wider the derivative bands are at the ends of the trained reduced velocities
/// (linear in xi from [`EDGE_START`]; beyond the ends, where a model extrapolates, they
/// keep growing).
///
/// Why: the lowest and highest v_r never leave the training rows, so every held-out group
/// a quantile comes from is interior, and no score between the records lies in the
/// outer gaps either, while the deployed model's errors are largest in the outer fifth
/// of its range. Measured with [`NEAREST_SCORES`] (its "Why"), the lowest sampling of
/// seeds 2026 and 2027 and their median half-widths: growth 0.5 from xi 0.7 85.1 and
/// 89.6 % (2.15 / 2.24x), 1 from 0.7 87.4 and 91.3 % (2.35 / 2.37x), 2 from 0.7 88.7 and
/// 92.7 % (2.56 / 2.53x), 2 from 0.8 87.4 and 91.5 % (2.44 / 2.40x); 2 from 0.8 put the
/// Great Belt bridge, which flutters near xi 0.9, in
/// reach of another mode on more samplings (seed 2027: the interval's half-width P90
/// 18.3 %, against 0.57 % with 1 from 0.7), and a coupled model's limit cycle at the
/// top of its range lost its interval. (With one width over the range 0.5 was best,
/// BENCHMARKS.md, "Where the bands miss": [`UNIFORM_EDGE_GROWTH`].)
pub const EDGE_GROWTH: f64 = 1.0;

/// [`EDGE_GROWTH`] of bands with one width over the range: a model stored before its
/// bands followed the reduced velocity (file versions before 11), or trained with fewer
/// than [`PER_COEFFICIENT_GROUPS`] held-out groups, and the force bands of a history
/// (`/predict`), which were calibrated with it.
pub const UNIFORM_EDGE_GROWTH: f64 = 0.5;

/// Where `v_r` lies in the trained `range`: 0 at its middle, 1 at either end (xi; above
/// 1 outside). The bands miss most in the outer fifth (BENCHMARKS.md, "Where the bands
/// miss"), where the calibration has no held-out group: the range's end groups always
/// train.
pub fn range_position(v_r: f64, range: [f64; 2]) -> f64 {
    let half = 0.5 * (range[1] - range[0]);
    (v_r - 0.5 * (range[0] + range[1])).abs() / half.max(f64::MIN_POSITIVE)
}

/// The factor on a derivative band's half-width at `v_r` for a model trained over
/// reduced velocities `range` whose bands follow the reduced velocity (see
/// [`EDGE_GROWTH`]).
pub fn edge_factor(v_r: f64, range: [f64; 2]) -> f64 {
    ramp(v_r, range, EDGE_GROWTH)
}

/// The same for a band of one width over the range, and for a force band at a history's
/// dominant reduced velocity `v_r` (see [`UNIFORM_EDGE_GROWTH`]).
pub fn uniform_edge_factor(v_r: f64, range: [f64; 2]) -> f64 {
    ramp(v_r, range, UNIFORM_EDGE_GROWTH)
}

/// 1 out to xi = [`EDGE_START`], then linear in xi to 1 + `growth` at the ends of
/// `range`.
fn ramp(v_r: f64, range: [f64; 2], growth: f64) -> f64 {
    if range[1] <= range[0] {
        return 1.0;
    }
    let xi = range_position(v_r, range);
    1.0 + growth * ((xi - EDGE_START) / (1.0 - EDGE_START)).max(0.0)
}

/// The relative half-widths at `v_r` of a level with scores between the records
/// (`level.between`, not empty): [`DEPLOYED_MARGIN`] x the largest of the
/// [`NEAREST_SCORES`] nearest `v_r`, never above the held-out quantile (which stands
/// where a nearby score is not finite: no cap from a failed read).
pub(super) fn local_scale(level: &LevelScores, v_r: f64) -> [f64; 4] {
    let mut near: Vec<&(f64, [f64; 4])> = level.between.iter().collect();
    near.sort_by(|a, b| (a.0 - v_r).abs().total_cmp(&(b.0 - v_r).abs()));
    near.truncate(NEAREST_SCORES);
    let largest = std::array::from_fn(|j| {
        let scores = near.iter().map(|p| p.1[j]);
        if scores.clone().all(f64::is_finite) {
            scores.fold(0.0, f64::max)
        } else {
            f64::NAN
        }
    });
    capped(level.held_out, largest)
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
        let close = |got: f64, f: f64| (got - f).abs() < 1e-12;
        assert!(close(edge_factor(16.0, r), 2.0) && close(edge_factor(2.0, r), 2.0));
        assert!(
            close(edge_factor(14.95, r), 1.5),
            "half-way from xi 0.7 to the end"
        );
        assert!(
            close(edge_factor(18.1, r), 3.0),
            "extrapolated: xi 1.3 keeps growing"
        );
        assert_eq!(edge_factor(5.0, [5.0, 5.0]), 1.0, "one reduced velocity");
        // One width's (and the force bands') shape: from xi 0.7 to 1.5x at the ends.
        assert_eq!(uniform_edge_factor(13.8, r), 1.0);
        assert!(close(uniform_edge_factor(14.95, r), 1.25));
        assert!(close(uniform_edge_factor(2.0, r), 1.5));
    }

    #[test]
    fn a_local_band_is_the_largest_of_the_nearest_scores_capped_by_the_held_out() {
        let level = LevelScores {
            held_out: [0.01, 0.01, 0.01, 0.01],
            between: vec![
                (4.0, [0.001, 0.002, 0.02, f64::NAN]),
                (6.0, [0.003, 0.001, 0.0, 0.001]),
                (8.0, [0.002, 0.001, 0.0, 0.001]),
                (10.0, [0.009, 0.009, 0.009, 0.009]),
            ],
        };
        // Nearest 5.9: 6, 4 and 8 (10 is fourth).
        let got = local_scale(&level, 5.9);
        let want = [
            DEPLOYED_MARGIN * 0.003,
            DEPLOYED_MARGIN * 0.002,
            0.01, // 1.2 x 0.02 above the held-out quantile
            0.01, // a score that is not finite: the held-out quantile
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{got:?}");
        }
        // Nearest 9.5: 10, 8 and 6, whose 1.2 x 0.009 is above the held-out quantile.
        assert_eq!(local_scale(&level, 9.5), [0.01; 4]);
    }
}
