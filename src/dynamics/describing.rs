//! Describing-function estimate of limit cycles, the cross-check of the time-domain
//! diagram: the frequency-domain flutter speed of the derivatives the model gives at each
//! pitch amplitude a, with heave at the flutter mode's own amplitude (the mode's
//! heave-to-pitch ratio times a, found by [`MODE_PASSES`] passes from the smallest
//! trained heave amplitude). Where U_cr(a) grows with the amplitude the cycle is stable,
//! and its amplitude at a wind speed U is the a with U_cr(a) = U (interpolated linearly
//! between the grid's amplitudes). It treats the motion as one harmonic, so it is a
//! check, not the answer. (Heave at the middle of its trained range, as first built,
//! agreed with the onset by compensation of saturated heave derivatives: BENCHMARKS.md.)

use super::frequency::{frequency_domain, mode_ratio};
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::derivatives::{extract, flutter_grid};
use crate::aero::model::SectionModel;
use crate::control::Control;

/// Pitch amplitudes of the estimate.
const AMPLITUDES: usize = 8;

/// Passes of the heave amplitude to the flutter mode's: the ratio moves by a few per
/// cent between the first and the second, by less than 1 % after.
pub const MODE_PASSES: usize = 3;

/// U_cr of the derivatives at one pitch amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmplitudeFlutter {
    /// Pitch amplitude (rad).
    pub pitch_amplitude: f64,
    /// U_cr (m/s) of the derivatives at that amplitude; none when no flutter in range.
    pub critical_wind_speed: Option<f64>,
}

/// U_cr at pitch amplitudes log-spaced over the trained range.
pub fn flutter_by_amplitude(
    model: &SectionModel,
    s: &Modal,
    ctl: Control<'_>,
) -> Result<Vec<AmplitudeFlutter>, AeroError> {
    let [lo, hi] = model.pitch.amplitude;
    let grid = flutter_grid(model);
    let [h_lo, h_hi] = model.heave.amplitude;
    (0..AMPLITUDES)
        .map(|k| {
            let a = lo * (hi / lo).powf(k as f64 / (AMPLITUDES - 1) as f64);
            let mut h = h_lo;
            let mut u_cr = None;
            for _ in 0..MODE_PASSES {
                let ex = extract(model, &grid, Some(h), Some(a), ctl)?;
                let r = frequency_domain(&ex.table, &model.section, s, None)?;
                u_cr = r.critical_wind_speed;
                let Some(v_r) = r.reduced_velocity else {
                    break;
                };
                match mode_ratio(&ex.table, &model.section, s, v_r)? {
                    Some(ratio) => h = (ratio * a).clamp(h_lo, h_hi),
                    None => break,
                }
            }
            Ok(AmplitudeFlutter {
                pitch_amplitude: a,
                critical_wind_speed: u_cr,
            })
        })
        .collect()
}

/// The estimated limit-cycle pitch amplitude at `u`: where U_cr(a) crosses `u` upward
/// between two grid amplitudes; zero below the smallest amplitude's U_cr; none when
/// no crossing (beyond the grid, or U_cr falling with amplitude).
pub fn amplitude_at(points: &[AmplitudeFlutter], u: f64) -> Option<f64> {
    let first = points.first()?.critical_wind_speed?;
    if u < first {
        return Some(0.0);
    }
    points.windows(2).find_map(|w| {
        let (u0, u1) = (w[0].critical_wind_speed?, w[1].critical_wind_speed?);
        (u0 <= u && u <= u1 && u1 > u0).then(|| {
            let t = (u - u0) / (u1 - u0);
            w[0].pitch_amplitude + t * (w[1].pitch_amplitude - w[0].pitch_amplitude)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitude_at_interpolates_an_upward_crossing() {
        let p = |a: f64, u: Option<f64>| AmplitudeFlutter {
            pitch_amplitude: a,
            critical_wind_speed: u,
        };
        let pts = [
            p(0.01, Some(75.0)),
            p(0.02, Some(77.0)),
            p(0.04, Some(81.0)),
        ];
        assert_eq!(amplitude_at(&pts, 70.0), Some(0.0));
        assert!((amplitude_at(&pts, 79.0).unwrap() - 0.03).abs() < 1e-12);
        assert_eq!(amplitude_at(&pts, 90.0), None);
        let falling = [p(0.01, Some(80.0)), p(0.02, Some(78.0))];
        assert_eq!(amplitude_at(&falling, 81.0), None);
    }
}
