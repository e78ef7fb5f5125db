//! Lag states of the motion: a memory the networks read beside the instantaneous state.
//!
//! A network of (x, x', x'') alone is nearly linear near zero motion, C = J0 x + J1 x' +
//! J2 x'', so its small-amplitude derivatives are A2* = J1 / K and A3* = J0 / K^2 - J2 at
//! every K: the frequency dependence of real aerodynamics (Theodorsen's C(k), Wagner's
//! lags) cannot be represented, and the compromise puts a non-linear section's onset 4 %
//! early (BENCHMARKS.md, "Lag-state inputs"). Lag states z' = beta (x - z), in reduced
//! time s = U t / B, of each motion's non-dimensional displacement and velocity (the
//! first two features, which are x and dx/ds) at a few poles beta (on K = B omega / U)
//! give the network that memory.
//!
//! The lag states are read the same way wherever the network is: for a harmonic motion
//! (derivatives, bands, probes) as their steady state, z = beta (beta x - x') /
//! (beta^2 + K^2); along a history (records, predictions, the integrator) by the filter,
//! exact for a motion cubic between samples (each lagged feature's Hermite cubic through
//! its values and its derivative, the next feature, at both ends), started in the
//! harmonic steady state at the history's own frequency (so a harmonic record needs no
//! warm-up). The two agree for a harmonic history to the interpolation's error, of order
//! (K ds)^4 / 720 of the amplitude: 1e-7 at 40 samples per cycle. (The filter exact for a
//! motion linear between samples, until 2026-12-25, erred by (K ds)^2 / 12: 0.2 % at 40
//! samples per cycle, 0.8 % at the bundled records' 20, so a network learnt lag states
//! that its derivatives, read at the steady state, never see, and a history's forces
//! moved with its sampling: 20x the force band's width at 40 samples per cycle on the
//! sampling study's first case, BENCHMARKS.md.)

use super::error::AeroError;
use super::records::Motion;

/// Poles a model may have at most.
pub const MAX_POLES: usize = 4;
/// Lag states of one motion: of its displacement at each pole, then of its velocity.
pub type Lags = [f64; 2 * MAX_POLES];
/// One motion's network inputs at most: its three features and its lag states.
pub const MAX_WIDTH: usize = 3 + 2 * MAX_POLES;
/// Accepted poles (on K): a time constant from 0.01 to 100 reduced time units (chords
/// travelled), the range over which a deck's aerodynamic memory lives.
pub const POLE_RANGE: [f64; 2] = [0.01, 100.0];

/// The poles of a model's lag states; none: a memoryless model (the networks read the
/// three features of each motion only).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Memory {
    poles: Vec<f64>,
}

impl Memory {
    /// Validated poles: at most [`MAX_POLES`], each in [`POLE_RANGE`], distinct.
    pub fn new(poles: Vec<f64>) -> Result<Self, AeroError> {
        if poles.len() > MAX_POLES {
            return Err(AeroError::invalid(
                "training/lag_poles",
                format!("{} poles; at most {MAX_POLES}", poles.len()),
            ));
        }
        for (i, &p) in poles.iter().enumerate() {
            let field = format!("training/lag_poles/{i}");
            if !(POLE_RANGE[0]..=POLE_RANGE[1]).contains(&p) {
                return Err(AeroError::invalid(
                    field,
                    format!("{p} is outside [{}, {}]", POLE_RANGE[0], POLE_RANGE[1]),
                ));
            }
            if poles[..i].iter().any(|&q| (q - p).abs() <= 1e-9 * p) {
                return Err(AeroError::invalid(field, format!("{p} is given twice")));
            }
        }
        Ok(Self { poles })
    }

    /// The poles (on K).
    pub fn poles(&self) -> &[f64] {
        &self.poles
    }

    /// Network inputs per motion: 3 + 2 x poles.
    pub fn width(&self) -> usize {
        3 + 2 * self.poles.len()
    }

    /// Writes one motion's inputs, `state` (x, x', x'') then `lags`, into `out[..width]`.
    #[inline]
    pub fn inputs(&self, state: &[f64; 3], lags: &Lags, out: &mut [f64]) {
        let p = self.poles.len();
        out[..3].copy_from_slice(state);
        out[3..3 + p].copy_from_slice(&lags[..p]);
        out[3 + p..3 + 2 * p].copy_from_slice(&lags[MAX_POLES..MAX_POLES + p]);
    }

    /// One motion's inputs at its state (x, x', x'') of a harmonic motion at reduced
    /// frequency `kk`: the state and its lag states' steady state, into `out[..width]`.
    #[inline]
    pub fn harmonic_inputs(&self, state: &[f64; 3], kk: f64, out: &mut [f64]) {
        self.inputs(state, &self.steady(state, kk), out);
    }

    /// The lag states of a harmonic motion at reduced frequency `kk` in its steady
    /// state, at the motion's state (x, x', x''). At `kk` = 0 with the motion at rest:
    /// a section held at x (z = x, the velocity's lag zero).
    pub fn steady(&self, state: &[f64; 3], kk: f64) -> Lags {
        let mut z = [0.0; 2 * MAX_POLES];
        for (j, &b) in self.poles.iter().enumerate() {
            let d = b * b + kk * kk;
            z[j] = b * (b * state[0] - state[1]) / d;
            z[MAX_POLES + j] = b * (b * state[1] - state[2]) / d;
        }
        z
    }

    /// The lag states `z` advanced over a step of `ds` (reduced time) from the state
    /// `prev` to `next` (x, x', x''; derivatives in reduced time), exact for a motion
    /// whose lagged features (x and x') are each the cubic through their values and
    /// derivatives at both ends of the step.
    #[inline]
    pub fn advance(&self, z: &Lags, prev: &[f64; 3], next: &[f64; 3], ds: f64) -> Lags {
        let mut out = *z;
        for (j, &b) in self.poles.iter().enumerate() {
            let [e, m0, m1, m2, m3] = moments(b * ds);
            let (rise, start, end) = (3.0 * m2 - 2.0 * m3, m1 - 2.0 * m2 + m3, m3 - m2);
            for (k, offset) in [0, MAX_POLES].into_iter().enumerate() {
                let i = offset + j;
                out[i] = e * z[i]
                    + m0 * prev[k]
                    + rise * (next[k] - prev[k])
                    + ds * (start * prev[k + 1] + end * next[k + 1]);
            }
        }
        out
    }

    /// The lag states along a history of states sampled every `ds`, started in the
    /// harmonic steady state at `kk` about the history's mean (see the module's note).
    pub fn history(&self, states: &[[f64; 3]], ds: f64, kk: f64) -> Vec<Lags> {
        let Some(first) = states.first() else {
            return Vec::new();
        };
        let n = states.len() as f64;
        let mean = [0, 1].map(|k| states.iter().map(|s| s[k]).sum::<f64>() / n);
        let about = [first[0] - mean[0], first[1] - mean[1], first[2]];
        let mut z = self.steady(&about, kk);
        for j in 0..self.poles.len() {
            z[j] += mean[0];
            z[MAX_POLES + j] += mean[1];
        }
        let mut out = Vec::with_capacity(states.len());
        out.push(z);
        for w in states.windows(2) {
            z = self.advance(&z, &w[0], &w[1], ds);
            out.push(z);
        }
        out
    }
}

/// One motion's network inputs along its history, `width` per sample (row-major): its
/// features at wind speed `u` and chord `b`, then their lag states started at the
/// history's reduced frequency `kk` ([`Memory::history`]).
pub fn history_inputs(
    memory: &Memory,
    m: Motion,
    b: f64,
    u: f64,
    dt: f64,
    kk: f64,
    (x, v, a): (&[f64], &[f64], &[f64]),
) -> Vec<f64> {
    let states: Vec<[f64; 3]> = (0..x.len())
        .map(|i| m.features(b, u, x[i], v[i], a[i]))
        .collect();
    let w = memory.width();
    let mut out = vec![0.0; states.len() * w];
    let lags = memory.history(&states, u * dt / b, kk);
    for ((s, z), row) in states.iter().zip(&lags).zip(out.chunks_exact_mut(w)) {
        memory.inputs(s, z, row);
    }
    out
}

/// exp(-g) and the moments m_k = integral over t in [0, 1] of g e^{-g (1 - t)} t^k,
/// k = 0..3: a step of z' = beta (x - z) over g = beta ds adds sum_k m_k c_k to
/// e^{-g} z for x = sum_k c_k t^k. By parts m_k = 1 - k m_{k-1} / g, which loses digits
/// as k! / g^k: below g = 1 their series g sum_n (-g)^n k! / (k + n + 1)! (to 1e-17).
fn moments(g: f64) -> [f64; 5] {
    let e = (-g).exp();
    let mut m = [e, 1.0 - e, 0.0, 0.0, 0.0];
    if g >= 1.0 {
        for k in 1..4 {
            m[k + 1] = 1.0 - k as f64 * m[k] / g;
        }
        return m;
    }
    for k in 0..4 {
        let (mut term, mut sum) = (1.0 / (k as f64 + 1.0), 0.0);
        for n in 0..40 {
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            term *= -g / (k + n + 2) as f64;
        }
        m[k + 1] = g * sum;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn harmonic(kk: f64, s: f64) -> [f64; 3] {
        let (sn, cs) = (kk * s).sin_cos();
        [0.3 * sn + 0.1, 0.3 * kk * cs, -0.3 * kk * kk * sn]
    }

    /// The steady state solves z' = beta (x - z): checked by differencing it.
    #[test]
    fn steady_state_solves_the_lag_equation() {
        let m = Memory::new(vec![0.15, 0.45]).unwrap();
        let kk = 0.5;
        let h = 1e-5;
        let off = |s: f64| {
            let mut x = harmonic(kk, s);
            x[0] -= 0.1;
            x
        };
        for s in [0.0, 1.3, 4.0] {
            let (z, zp, zm) = (
                m.steady(&off(s), kk),
                m.steady(&off(s + h), kk),
                m.steady(&off(s - h), kk),
            );
            for (j, &b) in m.poles().iter().enumerate() {
                for (k, i) in [(0, j), (1, MAX_POLES + j)] {
                    let dz = (zp[i] - zm[i]) / (2.0 * h);
                    assert!((dz - b * (off(s)[k] - z[i])).abs() < 1e-8, "{dz}");
                }
            }
        }
    }

    /// A harmonic history (with an offset) started in its steady state stays there:
    /// the filter and the steady state agree to the cubic interpolation's error, bounded
    /// here by 1.5 (K ds)^4 / 720 of the amplitude (x K for the velocity's lag).
    #[test]
    fn a_harmonic_history_follows_its_steady_state() {
        let m = Memory::new(vec![0.15, 0.45, 2.0]).unwrap();
        for (kk, per_cycle) in [(0.48, 40.0), (2.5, 40.0), (0.48, 400.0)] {
            let ds = 2.0 * PI / kk / per_cycle;
            let states: Vec<[f64; 3]> = (0..(3.0 * per_cycle) as usize)
                .map(|i| harmonic(kk, i as f64 * ds))
                .collect();
            let lags = m.history(&states, ds, kk);
            let bound = 0.3 * (kk * ds).powi(4) / 720.0 * 1.5 * kk.max(1.0) + 1e-13;
            for (s, z) in states.iter().zip(&lags) {
                let mut about = *s;
                about[0] -= 0.1;
                let exact = m.steady(&about, kk);
                for j in 0..3 {
                    assert!((z[j] - 0.1 - exact[j]).abs() < bound, "{kk} {}", z[j]);
                    let zv = z[MAX_POLES + j] - exact[MAX_POLES + j];
                    assert!(zv.abs() < bound, "{kk} {zv}");
                }
            }
        }
    }

    /// A step is exact for a motion linear over it: against the closed form of
    /// z' = beta (x - z) for x = c t from z(0) = 0, z = c (t - (1 - e^{-beta t}) / beta).
    #[test]
    fn a_step_is_exact_for_linear_motion() {
        let m = Memory::new(vec![0.3]).unwrap();
        for ds in [1e-7, 1e-3, 0.7, 20.0] {
            let z = m.advance(
                &[0.0; 2 * MAX_POLES],
                &[0.0, 2.0, 0.0],
                &[2.0 * ds, 2.0, 0.0],
                ds,
            );
            let g = 0.3 * ds;
            let exact = if g < 1e-6 {
                // Below, the closed form is all rounding: its series, to g^3 / 24 relative.
                2.0 * ds * (g / 2.0 - g * g / 6.0)
            } else {
                2.0 * (ds - (1.0 - (-g).exp()) / 0.3)
            };
            // The closed form itself cancels to eps / (beta ds) relative at small steps.
            assert!(
                (z[0] - exact).abs() <= 1e-9 * exact.abs(),
                "{ds} {} {exact}",
                z[0]
            );
        }
    }

    /// A step is exact for a cubic: x = t^3 from z(0) = 0 has
    /// z = t^3 - 3 t^2 / b + 6 t / b^2 - 6 (1 - e^{-b t}) / b^3; on either side of the
    /// moments' switch from their series to the recurrence (g = 1).
    #[test]
    fn a_step_is_exact_for_cubic_motion() {
        let b = 0.3;
        let m = Memory::new(vec![b]).unwrap();
        let exact = |t: f64| {
            t.powi(3) - 3.0 * t * t / b + 6.0 * t / (b * b)
                - 6.0 * (1.0 - (-b * t).exp()) / b.powi(3)
        };
        for ds in [0.1, 1.0 / b - 1e-9, 1.0 / b + 1e-9, 12.0] {
            let next = [ds.powi(3), 3.0 * ds * ds, 6.0 * ds];
            let z = m.advance(&[0.0; 2 * MAX_POLES], &[0.0; 3], &next, ds);
            let want = exact(ds);
            assert!(
                (z[0] - want).abs() <= 1e-9 * want.abs(),
                "{ds} {} {want}",
                z[0]
            );
        }
        // The moments against their closed forms where those keep their digits.
        let g: f64 = 2.5;
        let e = (-g).exp();
        let m1 = 1.0 - (1.0 - e) / g;
        let m2 = 1.0 - 2.0 * m1 / g;
        let got = moments(g);
        assert!((got[2] - m1).abs() < 1e-15 && (got[3] - m2).abs() < 1e-15);
        let series = moments(0.999_999);
        let recurrence = moments(1.0);
        for k in 0..5 {
            assert!((series[k] - recurrence[k]).abs() < 1e-6, "{k}");
        }
    }

    #[test]
    fn poles_are_validated() {
        assert!(Memory::new(vec![]).unwrap().width() == 3);
        assert_eq!(Memory::new(vec![0.1, 0.5]).unwrap().width(), 7);
        let err = |p: Vec<f64>| Memory::new(p).unwrap_err().to_string();
        assert!(err(vec![0.1; 5]).contains("at most 4"));
        assert!(err(vec![0.1, 0.0]).contains("training/lag_poles/1"));
        assert!(err(vec![0.2, f64::NAN]).contains("lag_poles/1"));
        assert!(err(vec![0.2, 0.2]).contains("twice"));
    }
}
