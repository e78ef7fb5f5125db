//! Modal identification of a free response by the matrix-pencil method (Hua & Sarkar 1990).
//!
//! A simulated section's response near flutter holds both of its modes: the critical one,
//! barely damped, and the other, decaying. The frequency of the whole signal (an FFT peak
//! of a tail) can blend the two, depending on how long the run lasted. The pencil fits a
//! sum of damped complex exponentials to every channel at once and returns each pole's
//! frequency and growth rate, so the critical mode's frequency is read off its own pole.
//! (On the sampling study's models the FFT of the pitch tail had been within 0.1 % of it:
//! the 1.6 % median gap between the time- and frequency-domain flutter frequencies of one
//! model is the model's amplitude dependence, not the estimator; BENCHMARKS.md.)
//!
//! Method: the channels' Hankel matrices, stacked, are reduced to their `order` leading
//! right singular vectors V (an SVD, which also filters the noise); the poles z are the
//! eigenvalues of the least-squares solution X of V[0..L] X = V[1..L+1], s = ln z / dt.
//! Each pole's amplitude per channel follows by least squares on the poles' Vandermonde
//! matrix.

use faer::Mat;
use faer::c64;
use faer::linalg::solvers::SolveLstsq;
use std::f64::consts::PI;

/// One identified mode (a pole with positive frequency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    /// Frequency (Hz).
    pub frequency: f64,
    /// Growth rate Re(s) (1/s); negative when the mode decays.
    pub growth_rate: f64,
    /// Root-sum-square over channels of the mode's real amplitude at the last sample.
    pub final_amplitude: f64,
}

/// The oscillating modes of `channels` (equal lengths, sampled every `dt` seconds), at most
/// `max_order / 2` of them; empty when the signal is too short or zero. The model order is
/// the number of singular values above `1e-6` of the largest (at least 2, at most
/// `max_order`): noise-free simulations need only their modes and a few harmonics.
pub fn poles(channels: &[&[f64]], dt: f64, max_order: usize) -> Vec<Pole> {
    let n = channels.iter().map(|c| c.len()).min().unwrap_or(0);
    if n < 8 || max_order < 2 {
        return Vec::new();
    }
    // Pencil parameter between n/3 and n/2 is the least noise-sensitive (Hua & Sarkar).
    let l = n / 3;
    let rows = n - l;
    let y = Mat::<f64>::from_fn(channels.len() * rows, l + 1, |i, j| {
        channels[i / rows][i % rows + j]
    });
    let Ok(svd) = y.thin_svd() else {
        return Vec::new();
    };
    let s = svd.S().column_vector();
    let top = s[0];
    if !(top > 0.0 && top.is_finite()) {
        return Vec::new();
    }
    let order = (0..s.nrows())
        .filter(|&k| s[k] > 1e-6 * top)
        .count()
        .clamp(2, max_order.min(l));
    let v = svd.V();
    let v1 = Mat::<f64>::from_fn(l, order, |i, j| v[(i, j)]);
    let v2 = Mat::<f64>::from_fn(l, order, |i, j| v[(i + 1, j)]);
    let a = v1.qr().solve_lstsq(&v2);
    let Ok(z) = a.eigenvalues() else {
        return Vec::new();
    };
    let z: Vec<c64> = z.into_iter().filter(|z| z.norm() > 0.0).collect();
    let amplitudes = residues(channels, n, &z);
    z.iter()
        .zip(amplitudes)
        .filter(|(z, _)| z.im > 0.0)
        .map(|(z, final_amplitude)| Pole {
            frequency: z.im.atan2(z.re) / (2.0 * PI * dt),
            growth_rate: z.norm().ln() / dt,
            final_amplitude,
        })
        .collect()
}

/// Least-squares amplitudes of the poles `z` in each channel; per pole the root-sum-square
/// over channels of |r| |z|^(n-1), its size at the last sample.
fn residues(channels: &[&[f64]], n: usize, z: &[c64]) -> Vec<f64> {
    // Each column is scaled to peak at 1 (a decaying mode from the first sample, a growing
    // one from the last): a strongly damped spurious pole's powers relative to the last
    // sample overflow, a growing mode's relative to the first do too.
    let origin = |z: c64| if z.norm() > 1.0 { (n - 1) as f64 } else { 0.0 };
    let vander = Mat::<c64>::from_fn(n, z.len(), |k, j| {
        let e = k as f64 - origin(z[j]);
        let (r, t) = (z[j].norm().powf(e), z[j].im.atan2(z[j].re) * e);
        c64::new(r * t.cos(), r * t.sin())
    });
    let y = Mat::<c64>::from_fn(n, channels.len(), |k, c| c64::new(channels[c][k], 0.0));
    // Through the SVD's pseudo-inverse, not QR: a slowly changing envelope (a non-linear
    // model's amplitude-dependent damping) is fitted by two nearly equal poles, and an
    // unpivoted QR of their near-parallel columns gave NaN amplitudes.
    let Ok(svd) = vander.thin_svd() else {
        return vec![f64::NAN; z.len()];
    };
    let r = svd.pseudoinverse() * &y;
    (0..z.len())
        .map(|j| {
            let size = (0..channels.len())
                .map(|c| r[(j, c)].norm_sqr())
                .sum::<f64>();
            // To the last sample; a real oscillation A cos(wt + p) is two conjugate poles
            // of residue A/2 each.
            let to_end = z[j].norm().ln() * ((n - 1) as f64 - origin(z[j]));
            2.0 * size.sqrt() * to_end.exp()
        })
        .collect()
}

/// The mode that dominates the end of the signal (largest final amplitude): in a run near
/// the critical speed, the critical mode, since the other one has been decaying all along.
pub fn dominant(poles: &[Pole]) -> Option<Pole> {
    poles
        .iter()
        .copied()
        .filter(|p| p.frequency.is_finite() && p.final_amplitude.is_finite())
        .max_by(|a, b| a.final_amplitude.total_cmp(&b.final_amplitude))
}

/// The frequency (Hz) of the mode that dominates the end of `channels` among those with a
/// frequency inside `band` (sampled every `dt` seconds, with `period` samples per period
/// of the fastest mode expected): the signals are thinned to about 12 samples per such
/// period (the fastest mode and its third harmonic stay below Nyquist) and their last 600
/// samples analysed (for two channels an 800 x 201 SVD: milliseconds, beside the
/// simulation that produced them).
pub fn dominant_frequency(
    channels: &[&[f64]],
    dt: f64,
    period: f64,
    band: [f64; 2],
) -> Option<f64> {
    let stride = ((period / 12.0).floor() as usize).max(1);
    let thinned: Vec<Vec<f64>> = channels
        .iter()
        .map(|c| {
            let kept: Vec<f64> = c.iter().rev().step_by(stride).take(600).copied().collect();
            kept.into_iter().rev().collect()
        })
        .collect();
    let refs: Vec<&[f64]> = thinned.iter().map(Vec::as_slice).collect();
    let inside: Vec<Pole> = poles(&refs, dt * stride as f64, 8)
        .into_iter()
        .filter(|p| band[0] <= p.frequency && p.frequency <= band[1])
        .collect();
    dominant(&inside).map(|p| p.frequency)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two damped modes in two channels with different mixtures, as a simulation of a
    /// section near flutter has them.
    fn two_modes(n: usize, dt: f64) -> (Vec<f64>, Vec<f64>) {
        let mode = |k: usize, f: f64, s: f64, p: f64| {
            let t = k as f64 * dt;
            (s * t).exp() * (2.0 * PI * f * t + p).cos()
        };
        let h = (0..n)
            .map(|k| 1.0 * mode(k, 0.19, 0.002, 0.3) + 2.0 * mode(k, 0.11, -0.03, 1.0))
            .collect();
        let a = (0..n)
            .map(|k| 0.7 * mode(k, 0.19, 0.002, -1.2) + 0.4 * mode(k, 0.11, -0.03, 2.0))
            .collect();
        (h, a)
    }

    #[test]
    fn recovers_both_modes_and_picks_the_lasting_one() {
        let dt = 0.3;
        let (h, a) = two_modes(600, dt);
        let mut p = poles(&[&h, &a], dt, 8);
        p.sort_by(|x, y| x.frequency.total_cmp(&y.frequency));
        assert_eq!(p.len(), 2, "{p:?}");
        // Noise-free exponentials: exact up to the SVD's rounding.
        assert!((p[0].frequency - 0.11).abs() < 1e-9, "{p:?}");
        assert!((p[0].growth_rate + 0.03).abs() < 1e-9, "{p:?}");
        assert!((p[1].frequency - 0.19).abs() < 1e-9, "{p:?}");
        assert!((p[1].growth_rate - 0.002).abs() < 1e-9, "{p:?}");
        // Final amplitude of the lasting mode: sqrt(1 + 0.49) e^(0.002 t_end).
        let t_end = 599.0 * dt;
        let expected = (1.49f64).sqrt() * (0.002 * t_end).exp();
        assert!(
            (p[1].final_amplitude / expected - 1.0).abs() < 1e-6,
            "{p:?}"
        );
        assert_eq!(dominant(&p).map(|d| d.frequency), Some(p[1].frequency));
    }

    #[test]
    fn the_lasting_mode_whatever_the_record_length() {
        // The decaying mode at 0.11 Hz still holds energy in the second half: the pencil's
        // dominant pole stays at 0.19 Hz to 1e-9, whatever the record length.
        let dt = 0.3;
        for n in [60, 150, 400] {
            let (h, a) = two_modes(n, dt);
            let d = dominant(&poles(&[&h, &a], dt, 8)).unwrap();
            assert!((d.frequency - 0.19).abs() < 1e-8, "{n}: {d:?}");
        }
    }

    #[test]
    fn strongly_damped_and_growing_modes_keep_finite_amplitudes() {
        // A mode gone within a few samples (|z| ~ e^-0.3) beside a growing one: relative to
        // one end, one of the two would overflow the Vandermonde matrix.
        let dt = 0.3;
        let y: Vec<f64> = (0..600)
            .map(|k| {
                let t = k as f64 * dt;
                (0.01 * t).exp() * (2.0 * PI * 0.19 * t).cos()
                    + 5.0 * (-t).exp() * (2.0 * PI * 0.4 * t).sin()
            })
            .collect();
        let p = poles(&[&y], dt, 8);
        assert!(p.iter().all(|p| p.final_amplitude.is_finite()), "{p:?}");
        let d = dominant(&p).unwrap();
        assert!((d.frequency - 0.19).abs() < 1e-9, "{d:?}");
        let expected = (0.01 * 599.0 * dt).exp();
        assert!((d.final_amplitude / expected - 1.0).abs() < 1e-6, "{d:?}");
    }

    #[test]
    fn the_band_excludes_a_drift_and_harmonics() {
        // A slow drift (0.01 Hz) larger than the mode at the end, and a third harmonic.
        let dt = 0.3;
        let y: Vec<f64> = (0..600)
            .map(|k| {
                let t = k as f64 * dt;
                (-0.01 * t).exp() * (2.0 * PI * 0.19 * t).cos()
                    + 0.1 * (2.0 * PI * 0.57 * t).cos()
                    + 3.0 * (2.0 * PI * 0.01 * t).sin()
            })
            .collect();
        let all = dominant(&poles(&[&y], dt, 8)).unwrap();
        assert!((all.frequency - 0.01).abs() < 1e-6, "{all:?}");
        let f = dominant_frequency(&[&y], dt, 1.0, [0.1, 0.4]).unwrap();
        assert!((f - 0.19).abs() < 1e-6, "{f}");
        assert_eq!(dominant_frequency(&[&y], dt, 1.0, [0.7, 0.9]), None);
    }

    #[test]
    fn noisy_and_degenerate_signals() {
        // 1 % noise (deterministic): the frequency within 0.1 %.
        let dt = 0.3;
        let (mut h, mut a) = two_modes(600, dt);
        let mut state = 12345u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.02
        };
        for x in h.iter_mut().chain(a.iter_mut()) {
            *x += noise();
        }
        let d = dominant(&poles(&[&h, &a], dt, 8)).unwrap();
        assert!((d.frequency / 0.19 - 1.0).abs() < 1e-3, "{d:?}");
        assert!(poles(&[&[0.0; 100]], dt, 8).is_empty());
        assert!(poles(&[&[1.0; 5]], dt, 8).is_empty());
        // A constant is a real pole, not an oscillating mode.
        assert!(dominant(&poles(&[&[2.0; 100]], dt, 8)).is_none());
    }
}
