//! The reference amplitude: where a motion's model is read by default.

/// Record amplitudes within this fraction of each other count as one level: a rig holds
/// a nominal amplitude to a few per cent, and its records should count together.
const SAME_LEVEL: f64 = 0.1;

/// Reduced velocities within this fraction of each other count as one, as the
/// cross-validation groups do (`training_arrays`).
const SAME_REDUCED_VELOCITY: f64 = 5e-3;

/// One record of a motion as the reference rule sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordLevel {
    /// Its amplitude (m or rad).
    pub amplitude: f64,
    /// Its reduced velocity U / (f B).
    pub reduced_velocity: f64,
}

/// The reference amplitude of `records` (not empty): among the amplitudes trained at the
/// most reduced velocities (at least half as many as the best-covered level, a level
/// being the records within 10 % of an amplitude, `SAME_LEVEL`), the one nearest the
/// middle of all the trained amplitudes, the larger of two as near (its records carry
/// the same force error over a larger motion; with two amplitudes both are as near).
///
/// Why a trained amplitude: the middle itself, where the default read until 2026-12-24,
/// often lies between records, in a gap, and a network can be right at the amplitudes
/// it learnt and wrong between them. In the sampling study (both seeds, noise-free,
/// retrained) the 90th percentile of the per-sampling largest transfer-function error
/// fell from 3.07 and 3.57 % to 0.80 and 1.49 %, the largest U_cr error from 1.21 and
/// 1.03 % to 0.42 and 0.36 % (BENCHMARKS.md, "Reading at a trained amplitude").
///
/// Why the coverage: an amplitude recorded at one or two reduced velocities (spot checks
/// beside a campaign at another amplitude) is no place to read derivatives at every
/// other one. Flat-plate records at 1 and 3 degrees (0.01 B and 0.03 B in heave), the
/// larger at one or two of 15 reduced velocities: read at the larger, the median
/// transfer-function error was 0.9-10 % (its largest 12-53 %) and U_cr up to 3.6 %
/// off; with this rule, which also calibrates the selection's probe and the bands at
/// the smaller, 0.01-0.07 % (0.2-1.0 %) and within 0.09 % (BENCHMARKS.md, "Unbalanced
/// amplitudes"). Where every amplitude is recorded at every reduced velocity (the
/// study's samplings) every level qualifies and the rule is the nearest to the middle
/// alone.
///
/// A record on the middle to rounding (evenly spaced amplitudes) gives the middle itself:
/// the same amplitude, to the bit, as before the reference was a record's.
pub fn reference_amplitude(records: &[RecordLevel]) -> f64 {
    let (lo, hi) = (records.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
        (l.min(r.amplitude), h.max(r.amplitude))
    });
    let middle = 0.5 * (lo + hi);
    let tie = 1e-9 * hi.abs();
    let coverage: Vec<usize> = records
        .iter()
        .map(|r| coverage(records, r.amplitude))
        .collect();
    let best = coverage.iter().copied().max().unwrap_or(0);
    let nearest = (records.iter().zip(&coverage))
        .filter(|&(_, &c)| 2 * c >= best)
        .map(|(r, _)| r.amplitude)
        .fold(f64::NAN, |best, a| {
            let (d, db) = ((a - middle).abs(), (best - middle).abs());
            if best.is_nan() || d < db - tie || (d <= db + tie && a > best) {
                a
            } else {
                best
            }
        });
    if (nearest - middle).abs() <= tie {
        middle
    } else {
        nearest
    }
}

/// How many distinct reduced velocities have a record at amplitude `a`'s level.
fn coverage(records: &[RecordLevel], a: f64) -> usize {
    let mut v: Vec<f64> = (records.iter())
        .filter(|r| (r.amplitude - a).abs() <= SAME_LEVEL * a.abs())
        .map(|r| r.reduced_velocity)
        .collect();
    v.sort_by(f64::total_cmp);
    let mut distinct = 0;
    let mut last = f64::NEG_INFINITY;
    for x in v {
        if x - last > SAME_REDUCED_VELOCITY * x.abs() {
            distinct += 1;
            last = x;
        }
    }
    distinct
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records at each of `amplitudes` at each of `reduced_velocities`.
    fn grid(amplitudes: &[f64], reduced_velocities: &[f64]) -> Vec<RecordLevel> {
        (amplitudes.iter())
            .flat_map(|&amplitude| {
                (reduced_velocities.iter()).map(move |&reduced_velocity| RecordLevel {
                    amplitude,
                    reduced_velocity,
                })
            })
            .collect()
    }

    #[test]
    fn the_reference_is_the_record_amplitude_nearest_the_middle_the_larger_of_two() {
        let at = |a: &[f64]| reference_amplitude(&grid(a, &[4.0, 8.0]));
        // Middle 2.03: 3.0 is nearer than 0.98.
        assert_eq!(at(&[3.07, 0.98, 3.0]), 3.0);
        // Two amplitudes (and repeats of them) are always as near: the larger.
        assert_eq!(at(&[0.53, 2.07, 0.53]), 2.07);
        // An amplitude on the middle to rounding is the middle; one amplitude is itself.
        let mid = 0.5 * (0.31 + 0.93);
        assert_eq!(at(&[0.31, mid * (1.0 + 1e-15), 0.93]), mid);
        assert_eq!(at(&[0.4]), 0.4);
    }

    #[test]
    fn an_amplitude_recorded_at_few_reduced_velocities_is_not_the_reference() {
        let speeds: Vec<f64> = (2..=16).map(f64::from).collect();
        // 1 degree at every reduced velocity, 3 degrees at one: the middle (2) is as near
        // to both, and the larger would be read at 14 reduced velocities it never saw.
        let mut records = grid(&[1.0], &speeds);
        records.extend(grid(&[3.0], &[9.0]));
        assert_eq!(reference_amplitude(&records), 1.0);
        // At half the reduced velocities (9.02 is 9 again, to 0.5 %) it counts.
        records.extend(grid(&[3.0], &[2.0, 4.0, 6.0, 8.0, 9.02, 10.0, 12.0, 14.0]));
        assert_eq!(reference_amplitude(&records), 3.0);
        // A rig's scatter around a nominal amplitude is one level: 2.9-3.1 at eight
        // reduced velocities, 1 at fifteen, 5 at one (the middle, 3, is the 3 degrees).
        let mut scattered = grid(&[1.0], &speeds);
        scattered.extend(grid(&[5.0], &[9.0]));
        for (k, &v) in speeds.iter().step_by(2).enumerate() {
            let amplitude = 2.9 + 0.2 * (k as f64) / 7.0;
            scattered.push(RecordLevel {
                amplitude,
                reduced_velocity: v,
            });
        }
        let got = reference_amplitude(&scattered);
        assert!((2.9..=3.1).contains(&got), "{got}");
    }
}
