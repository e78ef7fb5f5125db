//! The sampling study: a seeded family of flat-plate record sets sampled the ways users
//! sample theirs, the oracle's structures, and the scores a model is judged by. Defaults
//! (selection rule, ensemble size, band rule) are chosen from it, never from one data set
//! (`examples/sampling_study/` runs it; a few cases run in `cargo test`).

use super::AeroError;
use super::derivatives::{Bands, DerivativeTable, extract};
use super::flat_plate::Harmonic;
use super::model::SectionModel;
use super::records::{Motion, RecordInput, Section};
use crate::control::Control;
use crate::dynamics::structure::Structure;
use crate::elm::random::NormalStream;
use std::f64::consts::PI;

/// Most rows per motion a study case has: N_c is lowered (then N_tp) to stay under it, so
/// that one case trains in seconds.
pub const MAX_STUDY_ROWS: usize = 48_000;

/// One sampling of the flat plate.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyCase {
    /// Position in the family.
    pub index: usize,
    /// Reduced velocities of the records.
    pub reduced_velocities: Vec<f64>,
    /// Heave amplitudes (m).
    pub heave_amplitudes: Vec<f64>,
    /// Pitch amplitudes (rad).
    pub pitch_amplitudes: Vec<f64>,
    /// Samples per cycle.
    pub points_per_cycle: usize,
    /// Cycles per record.
    pub cycles: usize,
    /// Additive Gaussian noise on C_L and C_M, a fraction of each record's RMS.
    pub noise: f64,
    /// Seed of the start phases and the noise.
    pub seed: u64,
}

/// B, rho and U of every study record (the reference deck at 40 m/s).
pub fn study_section() -> Section {
    Section {
        width: 31.0,
        air_density: 1.2,
        description: Some("flat plate (Theodorsen), sampling study".into()),
    }
}

const WIND_SPEED: f64 = 40.0;

/// `count` samplings drawn from `seed`: 6-30 reduced velocities spread (evenly, jittered)
/// over [lo, hi] with lo in [2, 3.5] and hi in [14.5, 16] (the three structures flutter
/// at v_r 10-13.4), 1-6 amplitudes per motion (heave 0.005-0.04 B, pitch 0.5-4 deg),
/// N_tp log-uniform in 20-250, N_c 1-10, noise-free ([`StudyCase::with_noise`] adds it).
pub fn family(count: usize, seed: u64) -> Vec<StudyCase> {
    let mut rng = NormalStream::new(seed);
    let mut u = move || rng.next_uniform();
    (0..count)
        .map(|index| {
            let n_v = 6 + (u() * 25.0) as usize;
            let (lo, hi) = (2.0 + 1.5 * u(), 14.5 + 1.5 * u());
            let step = (hi - lo) / (n_v - 1) as f64;
            let reduced_velocities = (0..n_v)
                .map(|i| {
                    let jitter = if i == 0 || i + 1 == n_v {
                        0.0
                    } else {
                        0.3 * (u() - 0.5)
                    };
                    lo + step * (i as f64 + jitter)
                })
                .collect();
            let mut amplitudes = |lo: f64, hi: f64| {
                let n = 1 + (u() * 6.0) as usize;
                let mut a: Vec<f64> = (0..n).map(|_| lo + (hi - lo) * u()).collect();
                a.sort_by(f64::total_cmp);
                a
            };
            let heave_amplitudes = amplitudes(0.005 * 31.0, 0.04 * 31.0);
            let pitch_amplitudes = amplitudes(0.5f64.to_radians(), 4f64.to_radians());
            let mut points_per_cycle = (20.0 * (250.0f64 / 20.0).powf(u())).round() as usize;
            let mut cycles = 1 + (u() * 10.0) as usize;
            let per_cycle = n_v * heave_amplitudes.len().max(pitch_amplitudes.len());
            while per_cycle * points_per_cycle * cycles > MAX_STUDY_ROWS {
                if cycles > 1 {
                    cycles -= 1;
                } else {
                    points_per_cycle = MAX_STUDY_ROWS / per_cycle;
                }
            }
            StudyCase {
                index,
                reduced_velocities,
                heave_amplitudes,
                pitch_amplitudes,
                points_per_cycle,
                cycles: cycles.min(10),
                noise: 0.0,
                seed: seed ^ (index as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            }
        })
        .collect()
}

/// The paper's flat-plate sampling: v_r 2-16 step 2, h = 1 m, alpha = 1 deg, N_tp 25, N_c 1.
pub fn paper_sampling() -> StudyCase {
    StudyCase {
        index: 0,
        reduced_velocities: (1..=8).map(|i| 2.0 * i as f64).collect(),
        heave_amplitudes: vec![1.0],
        pitch_amplitudes: vec![1f64.to_radians()],
        points_per_cycle: 25,
        cycles: 1,
        noise: 0.0,
        seed: 1,
    }
}

impl StudyCase {
    /// The same sampling with noise of `fraction` of each record's force RMS.
    pub fn with_noise(&self, fraction: f64) -> Self {
        Self {
            noise: fraction,
            ..self.clone()
        }
    }

    /// Rows per motion.
    pub fn rows(&self) -> [usize; 2] {
        let n = self.reduced_velocities.len() * self.points_per_cycle * self.cycles;
        [
            n * self.heave_amplitudes.len(),
            n * self.pitch_amplitudes.len(),
        ]
    }

    /// The reduced-velocity range of the records.
    pub fn range(&self) -> [f64; 2] {
        let v = &self.reduced_velocities;
        [v[0], v[v.len() - 1]]
    }

    /// The records: steady-state Theodorsen forces (as C_L, C_M), exact velocity and
    /// acceleration, given frequency, a uniform random start phase per record.
    pub fn records(&self) -> Vec<RecordInput> {
        let mut rng = NormalStream::new(self.seed);
        let b = study_section().width;
        let mut out = Vec::new();
        for (motion, amps) in [
            (Motion::Heave, &self.heave_amplitudes),
            (Motion::Pitch, &self.pitch_amplitudes),
        ] {
            for &v_r in &self.reduced_velocities {
                for &amp in amps {
                    let mut rec = Harmonic {
                        motion,
                        width: b,
                        wind_speed: WIND_SPEED,
                        reduced_velocity: v_r,
                        amplitude: amp,
                        points_per_cycle: self.points_per_cycle,
                        cycles: self.cycles,
                        phase: 2.0 * PI * rng.next_uniform(),
                    }
                    .record();
                    for y in [&mut rec.cl, &mut rec.cm].into_iter().flatten() {
                        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
                        for v in y.iter_mut() {
                            *v += self.noise * rms * rng.next_normal();
                        }
                    }
                    out.push(rec);
                }
            }
        }
        out
    }
}

/// The three structures of the study: the reference deck (1 % damping), a lighter and
/// stiffer one (0.5 %) and a lighter, softer one (2 %); Theodorsen flutter at v_r 13.4,
/// 10.0 and 13.3.
pub fn structures() -> [Structure; 3] {
    let s = |mass, inertia, heave_frequency, pitch_frequency, damping_ratio| Structure {
        mass,
        inertia,
        heave_frequency,
        pitch_frequency,
        damping_ratio,
        heave_damping_ratio: None,
        pitch_damping_ratio: None,
    };
    [
        Structure::reference_deck(0.01),
        s(15_000.0, 1.6e6, 0.130, 0.320, 0.005),
        s(20_000.0, 2.2e6, 0.080, 0.240, 0.02),
    ]
}

/// Median and maximum relative transfer-function error against Theodorsen of `table`.
pub fn tf_error(table: &DerivativeTable) -> [f64; 2] {
    let mut e: Vec<f64> = table.flat_plate_errors().into_iter().flatten().collect();
    e.sort_by(f64::total_cmp);
    [e[e.len() / 2], e[e.len() - 1]]
}

/// The evaluation grid of a case: steps of 0.125 over its range inside [2.5, 15.5].
pub fn evaluation_grid(range: [f64; 2]) -> Vec<f64> {
    let (lo, hi) = (range[0].max(2.5), range[1].min(15.5));
    let n = ((hi - lo) / 0.125).floor() as usize;
    (0..=n).map(|i| lo + 0.125 * i as f64).collect()
}

/// The model's derivatives on `grid` and its transfer-function error there.
pub fn score(model: &SectionModel, grid: &[f64]) -> Result<(DerivativeTable, [f64; 2]), AeroError> {
    let table = extract(model, grid, None, None, Control::none())?.table;
    let e = tf_error(&table);
    Ok((table, e))
}

/// One (v_r, derivative) point of a table with bands, against an oracle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPoint {
    /// Its reduced velocity.
    pub reduced_velocity: f64,
    /// The oracle's value.
    pub oracle: f64,
    /// |table - oracle|.
    pub error: f64,
    /// Half the band's width.
    pub half_width: f64,
    /// Whether the oracle lies inside the band.
    pub inside: bool,
}

/// Every (v_r, derivative) point of `table` and its `bands` against `oracle` (all on the
/// same reduced velocities), derivative by derivative.
pub fn band_points(
    table: &DerivativeTable,
    bands: &Bands,
    oracle: &DerivativeTable,
) -> Vec<BandPoint> {
    let columns = table
        .columns()
        .into_iter()
        .zip(bands.lower.columns())
        .zip(bands.upper.columns())
        .zip(oracle.columns());
    let mut points = Vec::new();
    for ((((_, v), (_, lo)), (_, hi)), (_, o)) in columns {
        for i in 0..v.len() {
            points.push(BandPoint {
                reduced_velocity: table.reduced_velocity[i],
                oracle: o[i],
                error: (v[i] - o[i]).abs(),
                half_width: 0.5 * (hi[i] - lo[i]),
                inside: lo[i] <= o[i] && o[i] <= hi[i],
            });
        }
    }
    points
}

/// How the bands of `points` ([`band_points`]) hold their oracle: the share of points
/// with the oracle inside, and the median half-width over the median absolute error.
pub fn band_coverage(points: &[BandPoint]) -> [f64; 2] {
    let inside = points.iter().filter(|p| p.inside).count();
    let median =
        |f: fn(&BandPoint) -> f64| median_p90(&points.iter().map(f).collect::<Vec<_>>())[0];
    [
        inside as f64 / points.len() as f64,
        median(|p| p.half_width) / median(|p| p.error),
    ]
}

pub use crate::aero::calibration::range_position;

/// The distribution summary the study reports: (median, 90th percentile) of `values`.
pub fn median_p90(values: &[f64]) -> [f64; 2] {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    [at(0.5), at(0.9)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_position_is_zero_at_the_middle_and_one_at_the_ends() {
        let r = [2.0, 16.0];
        assert_eq!(range_position(9.0, r), 0.0);
        assert_eq!(range_position(2.0, r), 1.0);
        assert_eq!(range_position(16.0, r), 1.0);
        assert_eq!(range_position(12.5, r), 0.5);
        assert_eq!(range_position(5.5, r), 0.5);
    }

    #[test]
    fn the_family_is_seeded_and_inside_its_ranges() {
        let a = family(40, 3);
        assert_eq!(a, family(40, 3));
        assert_ne!(a, family(40, 4));
        for c in &a {
            let [lo, hi] = c.range();
            assert!(
                (2.0..=3.5).contains(&lo) && (14.5..=16.0).contains(&hi),
                "{lo} {hi}"
            );
            assert!((6..=30).contains(&c.reduced_velocities.len()));
            assert!(c.reduced_velocities.windows(2).all(|w| w[1] > w[0]));
            for n in [c.heave_amplitudes.len(), c.pitch_amplitudes.len()] {
                assert!((1..=6).contains(&n));
            }
            assert!((1..=10).contains(&c.cycles));
            assert!(c.rows().iter().all(|&r| r <= MAX_STUDY_ROWS));
        }
    }

    #[test]
    fn noise_is_the_asked_fraction_of_the_force_rms() {
        let clean = family(10, 3)
            .into_iter()
            .find(|c| c.rows()[0] >= 10_000)
            .expect("a large case");
        let noisy = clean.with_noise(0.05);
        let (a, b) = (clean.records(), noisy.records());
        let (mut e2, mut s2) = (0.0, 0.0);
        for (ra, rb) in a.iter().zip(&b) {
            let (ya, yb) = (ra.cl.as_ref().unwrap(), rb.cl.as_ref().unwrap());
            e2 += ya.iter().zip(yb).map(|(p, q)| (p - q).powi(2)).sum::<f64>();
            s2 += ya.iter().map(|p| p * p).sum::<f64>();
        }
        let ratio = (e2 / s2).sqrt();
        // At least 10,000 normal draws: the sample RMS is within 0.7 % of 0.05 (one
        // standard error, 1 / sqrt(2 n)); 5 % is seven of them.
        assert!((ratio - 0.05).abs() < 0.0025, "{ratio}");
    }
}
