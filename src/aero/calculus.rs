//! Time derivatives of sampled motion and the dominant frequency of a record.
//!
//! Derivatives use 7-point finite-difference stencils with weights from Fornberg's
//! algorithm: central (6th order) in the interior, one-sided over the first/last seven
//! samples at the ends. On a clean harmonic at 25 points per cycle the worst error,
//! relative to the derivative's amplitude, is 2.9e-5 for the first derivative and 5.7e-4
//! for the second, both at the ends (test `derivative_accuracy_at_25_points_per_cycle`);
//! the interior is 6th-order accurate. Second-order central differences are ~1% off.
//!
//! Noise: a stencil amplifies white measurement noise of standard deviation sigma to
//! about 1.5 sigma / dt in the first and 4 sigma / dt^2 in the second derivative (the
//! norms of the central weights), i.e. by (N_tp / 2 pi) and (N_tp / 2 pi)^2 relative to the
//! signal's derivatives. Noisy records should bring measured velocity and acceleration,
//! or be low-pass filtered first.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// Finite-difference weights for derivatives 0..=m at `z` from samples at `x`
/// (Fornberg 1988, "Generation of finite difference formulas on arbitrarily spaced grids").
/// Returns `w[k][j]`: weight of sample j in derivative k.
pub fn fornberg(z: f64, x: &[f64], m: usize) -> Vec<Vec<f64>> {
    let n = x.len();
    let mut c = vec![vec![0.0; n]; m + 1];
    let mut c1 = 1.0;
    let mut c4 = x[0] - z;
    c[0][0] = 1.0;
    for i in 1..n {
        let mn = i.min(m);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - z;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=mn).rev() {
                    c[k][i] = c1 * (k as f64 * c[k - 1][i - 1] - c5 * c[k][i - 1]) / c2;
                }
                c[0][i] = -c1 * c5 * c[0][i - 1] / c2;
            }
            for k in (1..=mn).rev() {
                c[k][j] = (c4 * c[k][j] - k as f64 * c[k - 1][j]) / c3;
            }
            c[0][j] *= c4 / c3;
        }
        c1 = c2;
    }
    c
}

const STENCIL: usize = 7;

/// The `order`-th (1 or 2) time derivative of `y` sampled at interval `dt`.
/// Needs at least 7 samples.
pub fn derivative(y: &[f64], dt: f64, order: usize) -> Vec<f64> {
    let n = y.len();
    assert!(n >= STENCIL && (1..=2).contains(&order));
    let half = STENCIL / 2;
    let offsets: Vec<f64> = (0..STENCIL).map(|j| j as f64).collect();
    let scale = dt.powi(order as i32);
    let weights_at = |z: f64| fornberg(z, &offsets, order).swap_remove(order);
    let central = weights_at(half as f64);
    let mut out = vec![0.0; n];
    for (i, o) in out.iter_mut().enumerate() {
        let (start, w) = if i < half {
            (0, weights_at(i as f64))
        } else if i + half >= n {
            (n - STENCIL, weights_at((i + STENCIL - n) as f64))
        } else {
            (i - half, central.clone())
        };
        *o = w
            .iter()
            .zip(&y[start..start + STENCIL])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / scale;
    }
    out
}

/// Dominant frequency (Hz) of `y` sampled at `dt`: the peak of the zero-padded (x8)
/// periodogram of the de-meaned signal, refined by maximising the variance explained by
/// a least-squares sinusoid a sin + b cos + c (golden-section search over one padded bin
/// on either side). The refinement is exact for a clean sinusoid, which the periodogram
/// peak is not for short records (leakage of the negative-frequency image: ~1% bias at
/// four cycles). None when the signal has no variation.
pub fn dominant_frequency(y: &[f64], dt: f64) -> Option<f64> {
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n as f64;
    let spread = y.iter().fold(0.0f64, |m, v| m.max((v - mean).abs()));
    if n < 4 || spread <= 1e-12 * mean.abs() || spread == 0.0 {
        return None;
    }
    let len = (n * 8).next_power_of_two();
    let mut buf: Vec<Complex64> = (0..len)
        .map(|i| Complex64::new(if i < n { y[i] - mean } else { 0.0 }, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(len).process(&mut buf);
    let (peak, _) = buf[..len / 2]
        .iter()
        .map(|c| c.norm_sqr())
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let bin = 1.0 / (len as f64 * dt);
    let explained = |f: f64| sinusoid_fit_energy(y, dt, f);
    let (mut lo, mut hi) = (
        ((peak as f64) - 1.0).max(0.5) * bin,
        (peak as f64 + 1.0) * bin,
    );
    let g = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fa, mut fb) = (explained(a), explained(b));
    for _ in 0..60 {
        if fa > fb {
            hi = b;
            (b, fb) = (a, fa);
            a = hi - g * (hi - lo);
            fa = explained(a);
        } else {
            lo = a;
            (a, fa) = (b, fb);
            b = lo + g * (hi - lo);
            fb = explained(b);
        }
    }
    Some(0.5 * (lo + hi))
}

/// Sum of squares of `y` explained by its least-squares fit a sin(wt) + b cos(wt) + c
/// (3 x 3 normal equations, Cramer's rule); the constant is fitted jointly, so a record
/// of a fractional number of cycles is not biased by de-meaning.
fn sinusoid_fit_energy(y: &[f64], dt: f64, f: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f;
    let mut g = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (i, v) in y.iter().enumerate() {
        let (s, c) = (w * i as f64 * dt).sin_cos();
        let basis = [1.0, s, c];
        for p in 0..3 {
            r[p] += v * basis[p];
            for q in 0..3 {
                g[p][q] += basis[p] * basis[q];
            }
        }
    }
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(&g);
    if d.abs() <= 1e-300 {
        return 0.0;
    }
    (0..3)
        .map(|k| {
            let mut m = g;
            for (row, rv) in m.iter_mut().zip(&r) {
                row[k] = *rv;
            }
            det3(&m) / d * r[k]
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn fornberg_reproduces_the_classic_central_weights() {
        let w = fornberg(0.0, &[-2.0, -1.0, 0.0, 1.0, 2.0], 2);
        let d1 = [1.0 / 12.0, -2.0 / 3.0, 0.0, 2.0 / 3.0, -1.0 / 12.0];
        let d2 = [-1.0 / 12.0, 4.0 / 3.0, -5.0 / 2.0, 4.0 / 3.0, -1.0 / 12.0];
        for j in 0..5 {
            assert!((w[1][j] - d1[j]).abs() < 1e-14 && (w[2][j] - d2[j]).abs() < 1e-14);
        }
    }

    #[test]
    fn derivative_accuracy_at_25_points_per_cycle() {
        let (f, n_tp) = (0.7, 25.0);
        let w = 2.0 * PI * f;
        let dt = 1.0 / (f * n_tp);
        let y: Vec<f64> = (0..250).map(|i| (w * i as f64 * dt + 0.3).sin()).collect();
        let d1 = derivative(&y, dt, 1);
        let d2 = derivative(&y, dt, 2);
        let mut e1: f64 = 0.0;
        let mut e2: f64 = 0.0;
        for i in 0..250 {
            let t = i as f64 * dt;
            e1 = e1.max((d1[i] - w * (w * t + 0.3).cos()).abs() / w);
            e2 = e2.max((d2[i] + w * w * (w * t + 0.3).sin()).abs() / (w * w));
        }
        // Issue target: <= 0.1% of the amplitude of each derivative, ends included.
        assert!(e1 < 1e-4, "first derivative {e1:e}");
        assert!(e2 < 1e-3, "second derivative {e2:e}");
    }

    #[test]
    fn dominant_frequency_of_a_harmonic() {
        let dt = 0.01;
        for f in [0.37, 1.0, 2.345] {
            let y: Vec<f64> = (0..3000)
                .map(|i| 2.0 + (2.0 * PI * f * i as f64 * dt + 0.4).sin())
                .collect();
            let est = dominant_frequency(&y, dt).unwrap();
            assert!((est - f).abs() / f < 1e-6, "{f} -> {est}");
        }
        // Four cycles only.
        let y: Vec<f64> = (0..100)
            .map(|i| (2.0 * PI * i as f64 / 25.0 + 1.0).sin())
            .collect();
        let est = dominant_frequency(&y, 1.0).unwrap();
        assert!((est - 0.04).abs() / 0.04 < 1e-6, "{est}");
        assert_eq!(dominant_frequency(&[1.0; 64], 0.1), None);
    }
}
