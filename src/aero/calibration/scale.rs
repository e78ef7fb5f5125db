//! A motion's calibration and the half-widths it gives: at each level (the lowest, the
//! reference and the highest trained amplitude) a relative half-width per coefficient,
//! from the deployed ensemble's scores between the records nearest the reduced velocity
//! asked (uniform over the reduced velocities in a file from before 2026-12-25), and
//! between two levels linear in amplitude.

use super::measure::Level;
use super::width::local_scale;

/// A motion model's band calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Half-width of each derivative in `harmonic_fit`'s order, relative to its
    /// component's transfer-function magnitude, at [`Calibration::amplitude`]: the one
    /// width over every reduced velocity of a model without [`Calibration::local`], and
    /// otherwise the width where the deployed ensemble's scores are at their 90 %
    /// quantile (what a model's summary reports).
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
    /// Per level (`Level as usize`), what a band at a given reduced velocity comes from
    /// (`local_scale`); none in a file written before they were (version 11), whose
    /// bands keep their uniform scales.
    pub local: Option<Box<[LevelScores; 3]>>,
}

/// One level's scores behind the bands at each reduced velocity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LevelScores {
    /// The held-out quantiles per coefficient, which no band exceeds.
    pub held_out: [f64; 4],
    /// The deployed ensemble's scores half-way between neighbouring record groups: each
    /// point's reduced velocity and its four coefficients' relative errors, ascending in
    /// reduced velocity. Empty where the level has too few held-out groups for them
    /// (fewer than [`super::PER_COEFFICIENT_GROUPS`]): its uniform scale stands.
    pub between: Vec<(f64, [f64; 4])>,
}

impl Calibration {
    /// Half-width of each of the four derivatives `values` (in `harmonic_fit`'s order)
    /// read at reduced velocity `v_r` and amplitude `amp`.
    pub fn half_width(&self, values: [f64; 4], v_r: f64, amp: f64) -> [f64; 4] {
        let scale = self.scale_at(v_r, amp);
        let m = magnitudes(values);
        std::array::from_fn(|j| scale[j] * m[j])
    }

    /// A level's relative half-widths at `v_r`: from its scores nearest `v_r` where it
    /// has them, otherwise its `uniform` scales.
    fn level_at(&self, level: Level, uniform: [f64; 4], v_r: f64) -> [f64; 4] {
        match self.local.as_deref().map(|l| &l[level as usize]) {
            Some(scores) if !scores.between.is_empty() => local_scale(scores, v_r),
            _ => uniform,
        }
    }

    /// The relative half-widths at reduced velocity `v_r` and amplitude `amp`, from
    /// those calibrated at the lowest, the reference and the highest trained amplitude:
    /// between two of them, the scale times the amplitude (the force error a derivative
    /// error comes from) is linear in amplitude; below the lowest that force error is
    /// held (the scale grows as 1 / amp), above the highest the scale is. (Linear in the
    /// scale itself, tried first, let the lowest amplitude's large relative errors widen
    /// the bands at every amplitude below a_ref: at 5 degrees on the non-linear plate 5x
    /// the earlier width, BENCHMARKS.md.) Without the ends (an older file), the
    /// reference's scales, grown as a_ref / amp below a_ref and not narrowed above it.
    fn scale_at(&self, v_r: f64, amp: f64) -> [f64; 4] {
        let reference = (
            self.amplitude,
            self.level_at(Level::Reference, self.scale, v_r),
        );
        let Some([lo, hi]) = self.ends else {
            let grow = (self.amplitude / amp).max(1.0);
            return reference.1.map(|s| s * grow);
        };
        // An end's scales at `v_r`, read only where `amp` needs them (not at the default
        // amplitude, the reference).
        let at =
            |level: Level, (a, uniform): (f64, [f64; 4])| (a, self.level_at(level, uniform, v_r));
        let between = |(a, p): (f64, [f64; 4]), (b, q): (f64, [f64; 4])| {
            let t = (amp - a) / (b - a);
            std::array::from_fn(|j| (a * p[j] + t * (b * q[j] - a * p[j])) / amp)
        };
        if amp == reference.0 {
            // Exactly the reference's (the default amplitude), without a rounding.
            reference.1
        } else if amp <= lo.0 {
            at(Level::Lowest, lo).1.map(|s| s * lo.0 / amp)
        } else if amp < reference.0 {
            between(at(Level::Lowest, lo), reference)
        } else if amp < hi.0 {
            between(reference, at(Level::Highest, hi))
        } else {
            at(Level::Highest, hi).1
        }
    }

    /// The factor on a band's half-width at `v_r` for a model trained over reduced
    /// velocities `range`: [`super::edge_factor`] where the bands follow the reduced
    /// velocity, [`super::uniform_edge_factor`] for one width over the range (the shape
    /// it was calibrated with).
    pub fn edge_factor(&self, v_r: f64, range: [f64; 2]) -> f64 {
        if self.local.is_some() {
            super::edge_factor(v_r, range)
        } else {
            super::uniform_edge_factor(v_r, range)
        }
    }

    /// Whether the quantile carries the conformal guarantee (see
    /// [`super::MIN_CALIBRATION_GROUPS`]).
    pub fn is_conformal(&self) -> bool {
        self.groups >= super::MIN_CALIBRATION_GROUPS
    }
}

/// Each coefficient's component magnitude |c_v + i c_d| (pairs 0-1 and 2-3).
pub(crate) fn magnitudes(c: [f64; 4]) -> [f64; 4] {
    let (l, m) = (c[0].hypot(c[1]), c[2].hypot(c[3]));
    [l, l, m, m]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn calibration() -> Calibration {
        Calibration {
            scale: [0.02; 4],
            groups: 9,
            amplitude: 0.05,
            ends: Some([(0.01, [0.10; 4]), (0.09, [0.04; 4])]),
            force: None,
            local: None,
        }
    }

    // Magnitudes 5 (lift) and 1 (moment): half-width = scale x magnitude.
    const VALUES: [f64; 4] = [3.0, 4.0, 0.6, 0.8];

    fn close(got: [f64; 4], scale: f64) -> bool {
        (got.iter().zip([5.0, 5.0, 1.0, 1.0])).all(|(g, m)| (g - scale * m).abs() < 1e-12)
    }

    #[test]
    fn half_widths_are_linear_in_amplitude_between_the_calibrated_ones() {
        let c = calibration();
        let at = |amp| c.half_width(VALUES, 8.0, amp);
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
        assert!(close(old.half_width(VALUES, 8.0, 0.025), 0.04));
        assert!(close(old.half_width(VALUES, 8.0, 0.09), 0.02));
    }

    #[test]
    fn a_local_calibration_follows_the_scores_nearest_the_reduced_velocity() {
        // The reference level's scores at v_r 2, 4, ..., 14 peak at 4 and again, lower,
        // at 10; the ends' levels have none (their uniform scales stand).
        let peaks = [0.001, 0.004, 0.001, 0.001, 0.002, 0.001, 0.001];
        let between = (peaks.iter().enumerate())
            .map(|(i, &x)| (2.0 + 2.0 * i as f64, [x; 4]))
            .collect();
        let mut levels: [LevelScores; 3] = Default::default();
        levels[Level::Reference as usize] = LevelScores {
            held_out: [0.1, 0.1, 0.1, 0.004],
            between,
        };
        let c = Calibration {
            local: Some(Box::new(levels)),
            ..calibration()
        };
        let margin = super::super::DEPLOYED_MARGIN;
        let lift = |v_r: f64| c.half_width(VALUES, v_r, 0.05)[0] / 5.0;
        let near = |v_r: f64, score: f64| (lift(v_r) - margin * score).abs() < 1e-15;
        // The three nearest 3 are 2, 4, 6; nearest 7.5 are 8, 6, 10; nearest 13 are 12,
        // 14, 10; nearest 0.5 (outside) are 2, 4, 6.
        assert!(near(3.0, 0.004) && near(0.5, 0.004), "at the first peak");
        assert!(near(7.5, 0.002) && near(13.0, 0.002), "{}", lift(7.5));
        // The held-out quantile bounds the moment's A4 (0.004 < 1.2 x 0.004).
        assert!((c.half_width(VALUES, 3.0, 0.05)[3] - 0.004).abs() < 1e-15);
        // The ends' levels, without scores, keep their uniform widths.
        assert!(close(c.half_width(VALUES, 8.0, 0.09), 0.04));
        // At the ends of the trained range the bands widen 2x; one width over the range
        // (an older file's) 1.5x, as it was calibrated.
        assert_eq!(c.edge_factor(16.0, [2.0, 16.0]), 2.0);
        assert_eq!(calibration().edge_factor(16.0, [2.0, 16.0]), 1.5);
    }
}
