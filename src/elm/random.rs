//! The seeded source of the hidden layer's random weights.
//!
//! The stream is ChaCha8 (`rand_chacha`, whose output is specified bit for bit by the
//! cipher and independent of platform and word size) keyed by the user's `u64` seed in
//! little-endian order in the first eight key bytes, the other 24 zero. We do not use
//! `SeedableRng::seed_from_u64` or `rand_distr` because neither promises value stability
//! across crate versions. Standard normals come from Marsaglia's polar method on 53-bit
//! uniforms: only IEEE arithmetic, `sqrt` (correctly rounded) and `ln`. Models store their
//! weights, so a saved model never depends on regenerating them.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// A reproducible stream of N(0, 1) variates.
pub struct NormalStream {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl NormalStream {
    /// The stream for `seed`.
    pub fn new(seed: u64) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        Self {
            rng: ChaCha8Rng::from_seed(key),
            spare: None,
        }
    }

    /// A uniform variate in (-1, 1) with 53 random bits.
    fn uniform_pm1(&mut self) -> f64 {
        let bits = self.rng.next_u64() >> 11;
        (bits as f64 + 0.5) * (2.0 / (1u64 << 53) as f64) - 1.0
    }

    /// A uniform variate in (0, 1) with 53 random bits.
    pub fn next_uniform(&mut self) -> f64 {
        0.5 * (self.uniform_pm1() + 1.0)
    }

    /// The next standard normal variate.
    pub fn next_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = self.uniform_pm1();
            let v = self.uniform_pm1();
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }
}

/// Fisher-Yates shuffle driven by the same ChaCha8 stream (independent of [`NormalStream`]'s
/// position: a fresh stream for `seed`). Uses `u64 % k`; its bias (< k / 2^64) is irrelevant
/// for fold assignment.
pub fn shuffle<T>(items: &mut [T], seed: u64) {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8] = 1;
    let mut rng = ChaCha8Rng::from_seed(key);
    for i in (1..items.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        items.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_and_moments_are_standard() {
        let mut a = NormalStream::new(42);
        let mut b = NormalStream::new(42);
        let xs: Vec<f64> = (0..200_000).map(|_| a.next_normal()).collect();
        assert!(xs.iter().all(|&x| x == b.next_normal()));
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032; 5 sigma.
        assert!(mean.abs() < 0.011, "mean {mean}");
        assert!((var - 1.0).abs() < 0.016, "var {var}");
        assert_ne!(
            NormalStream::new(43).next_normal(),
            NormalStream::new(42).next_normal()
        );
    }

    #[test]
    fn stream_is_pinned() {
        // Pins the generator: a change of crate version or algorithm that alters the
        // weights of newly trained models must fail here, not silently.
        let mut s = NormalStream::new(0);
        let first: Vec<f64> = (0..3).map(|_| s.next_normal()).collect();
        let expect = PINNED;
        for (a, b) in first.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15, "{first:?}");
        }
    }

    const PINNED: [f64; 3] = [1.0604953434326072, 0.41367435753873005, -0.300878308498645];
}
