//! When a run leaves the trained amplitudes: one rule for the flutter search's runs and
//! for response histories, so a response at a speed the search judged stable is not
//! stopped where the search's runs went on.
//!
//! A motion leaves when its *swing* (half its last maximum to minimum) passes 1.05x the
//! largest trained amplitude, or its displacement [`RUNAWAY`] times it. Not its
//! displacement alone: a model's mean force under oscillation shifts the whole motion,
//! and the records were oscillations about rest. Measured on a thin sampling (the sampling
//! study's seed-2026 case 27, 34 samples of one cycle per record), a static heave of 12 %
//! of the trained amplitude took runs out of a 5 %-wide trained heave by their
//! displacement while their swing stayed inside, and put the time-domain U_cr 0.35 %
//! below the frequency domain's.

/// The largest displacement of a run, relative to the largest trained amplitude, before
/// it stops as leaving the trained states whatever its swing: a runaway within half a
/// cycle, or a static deflection larger than the trained amplitudes.
pub const RUNAWAY: f64 = 2.0;

/// The slack on the largest trained amplitude a swing may reach.
const SLACK: f64 = 1.05;

/// One motion's swing: half the distance between its last maximum and minimum, taken at
/// the first step after its velocity changes sign (at most a step past the peak: within
/// 1 - cos(2 pi dt / T) of it, 2e-3 at 100 steps per period).
#[derive(Debug, Clone, Copy, Default)]
struct Swing {
    max: Option<f64>,
    min: Option<f64>,
    velocity: f64,
}

impl Swing {
    /// Takes the motion's next step (displacement, velocity): its swing, once it has had a
    /// maximum and a minimum.
    fn push(&mut self, x: f64, v: f64) -> Option<f64> {
        if self.velocity > 0.0 && v <= 0.0 {
            self.max = Some(x);
        } else if self.velocity < 0.0 && v >= 0.0 {
            self.min = Some(x);
        }
        self.velocity = v;
        Some(0.5 * (self.max? - self.min?))
    }
}

/// Both motions of a run against their largest trained amplitudes [h (m), a (rad)], step
/// by step.
#[derive(Debug, Clone, Copy)]
pub struct TrainedCheck {
    largest: [f64; 2],
    swings: [Swing; 2],
}

impl TrainedCheck {
    /// A check against the largest trained amplitudes [h, a].
    pub fn new(largest: [f64; 2]) -> Self {
        Self {
            largest,
            swings: [Swing::default(); 2],
        }
    }

    /// Takes the run's next step (displacements and velocities as the model reads them):
    /// whether a motion that is `free` (not held at a trained amplitude) has left the
    /// trained amplitudes. Both swings follow every step, free or not.
    pub fn left(&mut self, x: [f64; 2], v: [f64; 2], free: [bool; 2]) -> bool {
        let mut left = false;
        for k in 0..2 {
            let s = self.swings[k].push(x[k], v[k]);
            let largest = self.largest[k];
            left |= free[k]
                && (s.is_some_and(|s| s > SLACK * largest) || x[k].abs() > RUNAWAY * largest);
        }
        left
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The swing of a sampled x = d + A cos(w t) is A whatever the offset d, to the
    /// sampling of its peaks (1 - cos(2 pi / 100) = 2e-3 at 100 steps per period; the
    /// samples here fall 0.91 of a step past each peak, 1.6e-3), and is known only once
    /// the motion has had a maximum and a minimum.
    #[test]
    fn the_swing_is_the_amplitude_about_a_static_offset() {
        let (d, amp, w, dt) = (0.3, 0.8, 2.0 * PI, 0.01);
        let mut swing = Swing::default();
        let mut last = None;
        for n in 0..250 {
            let t = n as f64 * dt + 0.0191;
            let s = swing.push(d + amp * (w * t).cos(), -amp * w * (w * t).sin());
            if n < 50 {
                assert_eq!(s, None, "no minimum yet at step {n}");
            }
            last = s;
        }
        let s = last.expect("a swing after two periods");
        assert!((s / amp - 1.0).abs() < 2e-3, "{s} against {amp}");
    }

    /// A motion of amplitude A about an offset d, against a largest trained amplitude L:
    /// inside while A <= 1.05 L and |d| + A <= 2 L, however far |d| + A passes L; out
    /// when its swing passes 1.05 L, or its displacement 2 L; a motion held at its trained
    /// amplitude (not free) never leaves.
    #[test]
    fn a_run_leaves_by_its_swing_or_a_runaway() {
        let run = |d: f64, amp: f64, free: bool| {
            let mut check = TrainedCheck::new([1.0, 0.1]);
            let (w, dt) = (2.0 * PI, 0.01);
            (0..300).any(|n| {
                let t = n as f64 * dt + 0.0191;
                let (x, v) = (d + amp * (w * t).cos(), -amp * w * (w * t).sin());
                check.left([x, 0.05], [v, 0.0], [free, true])
            })
        };
        assert!(!run(0.0, 1.0, true), "at the largest trained amplitude");
        assert!(
            !run(0.5, 1.0, true),
            "offset by half of it: displacement 1.5 L"
        );
        assert!(run(0.0, 1.1, true), "a swing of 1.1 L");
        assert!(run(1.5, 0.6, true), "displacement 2.1 L");
        assert!(!run(0.0, 1.1, false), "held at its trained amplitude");
    }
}
