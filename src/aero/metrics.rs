//! Comparison metrics of Kavrakov, Kareem & Morgenthal (2020), "Comparison metrics for
//! time-histories: application to bridge aerodynamics", J. Eng. Mech. 146(9).
//!
//! For a reference x1 and a candidate x2 sampled at dt: every metric is in [0, 1] with 1
//! meaning identical, except the correlation in [-1, 1].

use super::error::{AeroError, finite_all, positive};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;
use std::f64::consts::PI;

/// Longest series the DTW-based metric takes: classic DTW keeps an N x N table of path
/// directions (1 byte each), 100 MB at this size.
pub const MAX_DTW_SAMPLES: usize = 10_000;

/// Morlet wavelet's non-dimensional frequency (Torrence & Compo 1998).
const OMEGA0: f64 = 6.0;
/// Scales of the wavelet transform.
const SCALES: usize = 32;

/// All metrics of one comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// exp(-|rms1 - rms2| / rms1).
    pub rms: f64,
    /// exp(-|max|x1| - max|x2|| / max|x1|).
    pub peak: f64,
    /// exp(-|tau*| / T_phase), tau* the lag of the largest |normalised cross-correlation|.
    pub phase: f64,
    /// Pearson correlation.
    pub correlation: f64,
    /// max(1 - SSE / SST, 0).
    pub r2: f64,
    /// exp(-||(|W1| - |W2|)|| / ||W1||), Morlet CWT inside the cone of influence.
    pub wavelet: f64,
    /// exp(-||x1w - x2w|| / ||x1w||) after classic DTW alignment (squared local cost).
    pub magnitude: f64,
}

/// Options of [`compare`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CompareOptions {
    /// T_phase (s) of the phase metric; default: the period of the reference's dominant
    /// frequency (a lag of one period gives exp(-1)).
    pub phase_time_scale: Option<f64>,
    /// Frequency band (Hz) of the wavelet metric; default [4 / (N dt), 1 / (8 dt)]:
    /// at least four cycles in the record, at least eight samples per cycle.
    pub band: Option<[f64; 2]>,
}

/// Computes every metric; `reference` and `candidate` must have equal lengths >= 16.
pub fn compare(
    reference: &[f64],
    candidate: &[f64],
    dt: f64,
    opts: &CompareOptions,
) -> Result<Metrics, AeroError> {
    let n = reference.len();
    if candidate.len() != n {
        return Err(AeroError::invalid(
            "candidate",
            format!("has {} samples but reference has {n}", candidate.len()),
        ));
    }
    if n < 16 {
        return Err(AeroError::invalid(
            "reference",
            format!("has {n} samples; at least 16 are needed"),
        ));
    }
    if n > MAX_DTW_SAMPLES {
        return Err(AeroError::invalid(
            "reference",
            format!("has {n} samples; at most {MAX_DTW_SAMPLES} (classic DTW is O(N^2))"),
        ));
    }
    finite_all("reference", reference)?;
    finite_all("candidate", candidate)?;
    positive("dt", dt)?;
    let rms1 = rms(reference);
    if rms1 == 0.0 {
        return Err(AeroError::invalid(
            "reference",
            "is identically zero: the metrics normalise by it",
        ));
    }
    let t_phase = match opts.phase_time_scale {
        Some(t) => positive("phase_time_scale", t)?,
        None => {
            super::calculus::dominant_frequency(reference, dt).map_or(n as f64 * dt, |f| 1.0 / f)
        }
    };
    let peak1 = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let peak2 = candidate.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let lag = best_lag(reference, candidate) as f64 * dt;
    Ok(Metrics {
        rms: (-(rms1 - rms(candidate)).abs() / rms1).exp(),
        peak: (-(peak1 - peak2).abs() / peak1).exp(),
        phase: (-lag.abs() / t_phase).exp(),
        correlation: pearson(reference, candidate),
        r2: r2(reference, candidate),
        wavelet: wavelet_metric(reference, candidate, dt, opts.band)?,
        magnitude: magnitude_metric(reference, candidate),
    })
}

/// The root mean square of `x` (not empty).
pub(crate) fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    if va == 0.0 || vb == 0.0 {
        0.0
    } else {
        cov / (va * vb).sqrt()
    }
}

fn r2(a: &[f64], b: &[f64]) -> f64 {
    let ma = mean(a);
    let sse: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let sst: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    if sst == 0.0 {
        0.0
    } else {
        (1.0 - sse / sst).max(0.0)
    }
}

fn fft(buf: &mut [Complex64], inverse: bool) {
    let mut planner = FftPlanner::new();
    let plan = if inverse {
        planner.plan_fft_inverse(buf.len())
    } else {
        planner.plan_fft_forward(buf.len())
    };
    plan.process(buf);
}

/// Lag k (samples) maximising |sum_i x1[i] x2[i + k]| of the de-meaned series: x2 delayed
/// by d samples relative to x1 gives k = d.
fn best_lag(x1: &[f64], x2: &[f64]) -> i64 {
    let n = x1.len();
    let len = (2 * n).next_power_of_two();
    let (m1, m2) = (mean(x1), mean(x2));
    let mut a: Vec<Complex64> = (0..len)
        .map(|i| Complex64::new(if i < n { x1[i] - m1 } else { 0.0 }, 0.0))
        .collect();
    let mut b: Vec<Complex64> = (0..len)
        .map(|i| Complex64::new(if i < n { x2[i] - m2 } else { 0.0 }, 0.0))
        .collect();
    fft(&mut a, false);
    fft(&mut b, false);
    let mut c: Vec<Complex64> = a.iter().zip(&b).map(|(x, y)| x.conj() * y).collect();
    fft(&mut c, true);
    let mut best = (0i64, f64::NEG_INFINITY);
    for (idx, v) in c.iter().enumerate() {
        let k = if idx < len / 2 {
            idx as i64
        } else {
            idx as i64 - len as i64
        };
        if k.unsigned_abs() as usize >= n {
            continue;
        }
        let mag = v.re.abs();
        // Ties (e.g. periodic signals) go to the smallest |lag|.
        if mag > best.1 * (1.0 + 1e-12) || (mag >= best.1 * (1.0 - 1e-12) && k.abs() < best.0.abs())
        {
            best = (k, mag);
        }
    }
    best.0
}

/// |W| of the Morlet CWT of `x` at each scale, with each scale's cone of influence
/// (e-folding time sqrt(2) s) cut away: `[scale][time]`, NaN outside the cone.
fn cwt_magnitude(x: &[f64], dt: f64, freqs: &[f64]) -> Vec<Vec<f64>> {
    let n = x.len();
    let len = (2 * n).next_power_of_two();
    let m = mean(x);
    let mut xf: Vec<Complex64> = (0..len)
        .map(|i| Complex64::new(if i < n { x[i] - m } else { 0.0 }, 0.0))
        .collect();
    fft(&mut xf, false);
    // Fourier period of the Morlet wavelet: lambda = 4 pi s / (omega0 + sqrt(2 + omega0^2)).
    let fourier = 4.0 * PI / (OMEGA0 + (2.0 + OMEGA0 * OMEGA0).sqrt());
    freqs
        .iter()
        .map(|&f| {
            let s = 1.0 / (f * fourier);
            let mut w: Vec<Complex64> = (0..len)
                .map(|k| {
                    let kk = if k <= len / 2 {
                        k as f64
                    } else {
                        k as f64 - len as f64
                    };
                    let omega = 2.0 * PI * kk / (len as f64 * dt);
                    if omega <= 0.0 {
                        return Complex64::new(0.0, 0.0);
                    }
                    let psi = PI.powf(-0.25) * (-(s * omega - OMEGA0).powi(2) / 2.0).exp();
                    xf[k] * psi * (2.0 * PI * s / dt).sqrt()
                })
                .collect();
            fft(&mut w, true);
            let coi = (2f64.sqrt() * s / dt).ceil() as usize;
            (0..n)
                .map(|i| {
                    if i >= coi && i + coi < n {
                        w[i].norm() / len as f64
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect()
}

fn wavelet_metric(
    x1: &[f64],
    x2: &[f64],
    dt: f64,
    band: Option<[f64; 2]>,
) -> Result<f64, AeroError> {
    let n = x1.len();
    let [lo, hi] = band.unwrap_or([4.0 / (n as f64 * dt), 1.0 / (8.0 * dt)]);
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(AeroError::invalid(
            "band",
            format!("[{lo}, {hi}] Hz is not an increasing positive band"),
        ));
    }
    let freqs: Vec<f64> = (0..SCALES)
        .map(|i| lo * (hi / lo).powf(i as f64 / (SCALES - 1) as f64))
        .collect();
    let (w1, w2) = (cwt_magnitude(x1, dt, &freqs), cwt_magnitude(x2, dt, &freqs));
    let (mut num, mut den) = (0.0, 0.0);
    for (r1, r2) in w1.iter().zip(&w2) {
        for (a, b) in r1.iter().zip(r2) {
            if a.is_finite() {
                num += (a - b).powi(2);
                den += a * a;
            }
        }
    }
    if den == 0.0 {
        return Err(AeroError::invalid(
            "reference",
            "has no energy in the wavelet band inside the cone of influence (record too short for the band)",
        ));
    }
    Ok((-(num.sqrt() / den.sqrt())).exp())
}

/// Classic DTW (steps (1,0), (0,1), (1,1), squared local cost), then the metric on the
/// aligned series.
fn magnitude_metric(x1: &[f64], x2: &[f64]) -> f64 {
    let n = x1.len();
    let m = x2.len();
    let mut dir = vec![0u8; n * m];
    let mut prev = vec![f64::INFINITY; m];
    let mut cur = vec![f64::INFINITY; m];
    for i in 0..n {
        for j in 0..m {
            let cost = (x1[i] - x2[j]).powi(2);
            let (best, d) = if i == 0 && j == 0 {
                (0.0, 0)
            } else {
                let diag = if i > 0 && j > 0 {
                    prev[j - 1]
                } else {
                    f64::INFINITY
                };
                let up = if i > 0 { prev[j] } else { f64::INFINITY };
                let left = if j > 0 { cur[j - 1] } else { f64::INFINITY };
                if diag <= up && diag <= left {
                    (diag, 0)
                } else if up <= left {
                    (up, 1)
                } else {
                    (left, 2)
                }
            };
            cur[j] = best + cost;
            dir[i * m + j] = d;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let (mut i, mut j) = (n - 1, m - 1);
    let (mut num, mut den) = (0.0, 0.0);
    loop {
        num += (x1[i] - x2[j]).powi(2);
        den += x1[i] * x1[i];
        if i == 0 && j == 0 {
            break;
        }
        match dir[i * m + j] {
            0 if i > 0 && j > 0 => {
                i -= 1;
                j -= 1;
            }
            1 | 0 if i > 0 => i -= 1,
            _ => j -= 1,
        }
    }
    if den == 0.0 {
        0.0
    } else {
        (-(num.sqrt() / den.sqrt())).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(n: usize, dt: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                (2.0 * PI * 0.5 * t).sin()
                    + 0.4 * (2.0 * PI * 1.3 * t + 0.7).sin()
                    + 0.2 * (2.0 * PI * 0.21 * t).cos()
            })
            .collect()
    }

    #[test]
    fn identical_signals_score_one_everywhere() {
        let x = signal(2000, 0.02);
        let m = compare(&x, &x, 0.02, &CompareOptions::default()).unwrap();
        for v in [
            m.rms,
            m.peak,
            m.phase,
            m.correlation,
            m.r2,
            m.wavelet,
            m.magnitude,
        ] {
            assert!((v - 1.0).abs() < 1e-12, "{m:?}");
        }
    }

    #[test]
    fn scaled_delayed_and_inverted_signals() {
        let dt = 0.02;
        let x = signal(2000, dt);
        let scaled: Vec<f64> = x.iter().map(|v| 0.8 * v).collect();
        let m = compare(&x, &scaled, dt, &CompareOptions::default()).unwrap();
        assert!(
            (m.rms - (-0.2f64).exp()).abs() < 1e-12 && (m.peak - (-0.2f64).exp()).abs() < 1e-12
        );
        assert!((m.correlation - 1.0).abs() < 1e-12);
        // A delay of d = 15 samples (0.3 s), T_phase = 2 s -> exp(-0.15).
        let d = 15;
        let full = signal(2000 + d, dt);
        let delayed: Vec<f64> = full[..2000].to_vec();
        let original: Vec<f64> = full[d..].to_vec();
        let opts = CompareOptions {
            phase_time_scale: Some(2.0),
            ..Default::default()
        };
        let m = compare(&original, &delayed, dt, &opts).unwrap();
        assert!(
            (m.phase - (-0.3f64 / 2.0).exp()).abs() < 1e-12,
            "{}",
            m.phase
        );
        let inverted: Vec<f64> = x.iter().map(|v| -v).collect();
        let m = compare(&x, &inverted, dt, &CompareOptions::default()).unwrap();
        assert!((m.correlation + 1.0).abs() < 1e-12 && m.r2 == 0.0);
        assert!(m.wavelet > 0.999, "|W| ignores the sign: {}", m.wavelet);
    }

    #[test]
    fn bad_inputs_are_rejected() {
        let x = signal(100, 0.1);
        assert!(compare(&x, &x[..99], 0.1, &CompareOptions::default()).is_err());
        assert!(compare(&x, &x, 0.0, &CompareOptions::default()).is_err());
        assert!(compare(&[0.0; 100], &x, 0.1, &CompareOptions::default()).is_err());
        let mut bad = x.clone();
        bad[3] = f64::NAN;
        assert!(compare(&x, &bad, 0.1, &CompareOptions::default()).is_err());
    }
}
