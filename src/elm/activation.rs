//! The single-sample path's kernels, the logistic sigmoid and a dot product, written so
//! that loops over neurons vectorise.
//!
//! `std`'s `f64::exp` is a libm call that LLVM cannot vectorise; the hidden layer of a
//! single sample (the flutter simulation's hot loop) spends most of its time there.
//! [`exp`] is a Cody-Waite range reduction with a degree-13 Taylor polynomial on
//! |r| <= ln2/2, accurate to a few ulp (tested against `f64::exp`), with its argument
//! clamped so that it never overflows to infinity or produces a subnormal scale.

/// ln 2 split as in fdlibm: the high part has 32 trailing zero bits, so n * LN2_HI is exact.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer (ties to even).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// e^x for x in [-708, 709] (clamped outside), a few ulp from the correctly rounded value.
#[inline(always)]
#[allow(clippy::manual_clamp)] // max/min maps a NaN to a bound; clamp would propagate it
pub fn exp(x: f64) -> f64 {
    // max/min (not clamp) and integer work on the bits of t (not an f64 -> i64 cast):
    // both map to plain AVX2 instructions, so loops over neurons vectorise.
    let x = x.max(-708.0).min(709.0);
    let t = x * LOG2_E + ROUND_MAGIC;
    let n = t - ROUND_MAGIC;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // Horner form of sum_{k<=13} r^k / k!; the truncation error is below 2^-60 for |r| <= 0.347.
    // mul_add is one fused instruction on x86-64-v3 (.cargo/config.toml): half the
    // operations of a multiply and an add, and one rounding instead of two. (Built for a
    // CPU without FMA it becomes a call to libm's fma: the same numbers, slower.)
    let mut p: f64 = 1.0 / 6_227_020_800.0;
    p = p.mul_add(r, 1.0 / 479_001_600.0);
    p = p.mul_add(r, 1.0 / 39_916_800.0);
    p = p.mul_add(r, 1.0 / 3_628_800.0);
    p = p.mul_add(r, 1.0 / 362_880.0);
    p = p.mul_add(r, 1.0 / 40_320.0);
    p = p.mul_add(r, 1.0 / 5_040.0);
    p = p.mul_add(r, 1.0 / 720.0);
    p = p.mul_add(r, 1.0 / 120.0);
    p = p.mul_add(r, 1.0 / 24.0);
    p = p.mul_add(r, 1.0 / 6.0);
    p = p.mul_add(r, 0.5);
    p = p.mul_add(r, 1.0);
    p = p.mul_add(r, 1.0);
    // 2^n from the exponent bits. t = 1.5 * 2^52 + n exactly (its ulp is 1), so the low bits
    // of t hold n in two's complement; n is in [-1022, 1023] after the clamp.
    let n_bits = t.to_bits().wrapping_sub(ROUND_MAGIC.to_bits());
    let scale = f64::from_bits(n_bits.wrapping_add(1023) << 52);
    p * scale
}

/// The logistic sigmoid 1 / (1 + e^-x), finite and in [0, 1] for every finite x.
///
/// For large negative x, e^-x is clamped at e^708, giving about 3e-308 instead of the
/// (subnormal or zero) exact value: an absolute error below 1e-307.
#[inline(always)]
pub fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + exp(-x))
}

/// The dot product of two equal-length slices, in eight interleaved partial sums.
///
/// `Iterator::sum` adds in order, and LLVM may not reorder floating-point additions, so
/// an output neuron's sum over 1000 hidden neurons was one chain of dependent scalar
/// adds: a third of a flutter simulation's time (perf, 2026-12-17). Eight lanes map to
/// two AVX2 registers. (faer's dot product dispatches at run time, which costs more than
/// the sum at these lengths.) Always inlined, as `HiddenLayer::activate_one`, so that
/// it is compiled for its caller's CPU features.
#[inline(always)]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0; 8];
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] = x[k].mul_add(y[k], acc[k]);
        }
    }
    let [a0, a1, a2, a3, a4, a5, a6, a7] = acc;
    ((a0 + a4) + (a1 + a5)) + ((a2 + a6) + (a3 + a7)) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_std_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = -700.0;
        while x < 700.0 {
            let rel = (exp(x) - x.exp()).abs() / x.exp();
            worst = worst.max(rel);
            x += 0.012_345_67;
        }
        // 4 ulp at 2^-52 per ulp: what a polynomial evaluated in f64 and scaled exactly achieves.
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
    }

    #[test]
    fn dot_matches_an_ordered_sum_at_every_tail_length() {
        for n in [0, 1, 7, 8, 9, 17, 1000, 1003] {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.11).cos() - 0.2).collect();
            let ordered: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let scale: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
            // Two summation orders of n products differ by at most about n eps times
            // the sum of their magnitudes (the recursive-summation error bound); a
            // dropped or repeated product would be off by ~0.1-1.
            let bound = n.max(1) as f64 * f64::EPSILON * scale;
            assert!((dot(&a, &b) - ordered).abs() <= bound, "n {n}");
        }
    }

    #[test]
    fn sigmoid_is_finite_and_bounded_everywhere() {
        for &x in &[
            -f64::MAX,
            -1e308,
            -1000.0,
            -40.0,
            -1.0,
            0.0,
            1.0,
            40.0,
            1000.0,
            f64::MAX,
        ] {
            let s = sigmoid(x);
            assert!(
                s.is_finite() && (0.0..=1.0).contains(&s),
                "sigmoid({x}) = {s}"
            );
        }
        assert_eq!(sigmoid(0.0), 0.5);
        assert!((sigmoid(2.0) - 1.0 / (1.0 + (-2.0f64).exp())).abs() < 1e-16);
        assert!((sigmoid(-30.0) - (-30.0f64).exp() / (1.0 + (-30.0f64).exp())).abs() < 1e-28);
    }
}
