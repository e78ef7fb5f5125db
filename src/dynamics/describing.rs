//! Describing-function estimate of limit cycles, the cross-check of the time-domain
//! diagram: the frequency-domain flutter speed of the derivatives the model gives at each
//! pitch amplitude a, with heave at the flutter mode's own amplitude (the mode's
//! heave-to-pitch ratio times a, found by [`MODE_PASSES`] passes from the smallest
//! trained heave amplitude). Where U_cr(a) grows with the amplitude the cycle is stable,
//! and its amplitude at a wind speed U is the a with U_cr(a) = U (interpolated linearly
//! between the grid's amplitudes). It treats the motion as one harmonic, so it is a
//! check, not the answer. (Heave at the middle of its trained range, as first built,
//! agreed with the onset by compensation of saturated heave derivatives: BENCHMARKS.md.)
//!
//! Each amplitude's U_cr carries the interval of the derivatives' 90 % bands at that
//! amplitude ([`super::interval`]), and the estimate inverts both ends of it
//! ([`amplitude_interval`]): the amplitudes the bands allow at a speed. Near the onset
//! the amplitude grows as the square root of the distance from it, so a small
//! uncertainty in U_cr is a large one in the amplitude: at 1.03 U_cr an onset known to
//! 1 % leaves the amplitude uncertain by about +-15 %.

use super::frequency::{frequency_domain, mode_ratio};
use super::interval::intervals;
use super::par_map_counted;
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::derivatives::{Extraction, extract_reusing, flutter_grid};
use crate::aero::model::SectionModel;
use crate::control::Control;
use faer::Par;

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
    /// U_cr's interval `[low, high]` (m/s) from the derivatives' 90 % bands at that
    /// amplitude; none without bands, or when within them the section may not flutter
    /// in the range.
    pub interval: Option<[f64; 2]>,
}

/// U_cr, with its band interval, at pitch amplitudes log-spaced over the trained range;
/// the amplitudes in parallel on `par`'s threads.
pub fn flutter_by_amplitude(
    model: &SectionModel,
    s: &Modal,
    par: Par,
    ctl: Control<'_>,
) -> Result<Vec<AmplitudeFlutter>, AeroError> {
    let [lo, hi] = model.pitch.amplitude;
    let grid = flutter_grid(model);
    let amplitudes: Vec<f64> = (0..AMPLITUDES)
        .map(|k| lo * (hi / lo).powf(k as f64 / (AMPLITUDES - 1) as f64))
        .collect();
    // Progress per amplitude done; the extractions' own (per reduced velocity) would
    // restart at each pass.
    let one = |&a: &f64, quiet| at_amplitude(model, s, &grid, a, quiet);
    par_map_counted(par, &amplitudes, ctl, one)
        .into_iter()
        .collect()
}

/// U_cr, with its band interval, at pitch amplitude `a` on the flutter grid `grid`
/// ([`flutter_grid`]): heave at the flutter mode's amplitude after [`MODE_PASSES`].
pub(crate) fn at_amplitude(
    model: &SectionModel,
    s: &Modal,
    grid: &[f64],
    a: f64,
    ctl: Control<'_>,
) -> Result<AmplitudeFlutter, AeroError> {
    let [h_lo, h_hi] = model.heave.amplitude;
    // Pass k: the derivatives at heave h (the pitch ones, at the same a, carried over
    // from the pass before), their flutter point and, when a pass follows, its mode's
    // heave-to-pitch ratio.
    let pass = |k: usize, h: f64, previous: Option<&Extraction>| -> Result<_, AeroError> {
        let ex = extract_reusing(model, grid, (Some(h), Some(a)), previous, ctl)?;
        let r = frequency_domain(&ex.table, &model.section, s, None)?;
        let ratio = match r.reduced_velocity {
            Some(v_r) if k + 1 < MODE_PASSES => mode_ratio(&ex.table, &model.section, s, v_r)?,
            _ => None,
        };
        Ok((ex, r, ratio))
    };
    let (mut ex, mut r, mut ratio) = pass(0, h_lo, None)?;
    for k in 1..MODE_PASSES {
        let Some(q) = ratio else { break };
        (ex, r, ratio) = pass(k, (q * a).clamp(h_lo, h_hi), Some(&ex))?;
    }
    // The bands at the last pass's amplitudes, the ones its U_cr is read at.
    let interval = match &ex.bands {
        Some(b) => {
            let point = r.point();
            intervals(&ex.table, b, &model.section, s, None, point, &mut r)?
                .map(|iv| iv.critical_wind_speed)
        }
        None => None,
    };
    Ok(AmplitudeFlutter {
        pitch_amplitude: a,
        critical_wind_speed: r.critical_wind_speed,
        interval,
    })
}

/// The estimated limit-cycle pitch amplitude at `u`: where U_cr(a) crosses `u` upward
/// between two grid amplitudes; zero below the smallest amplitude's U_cr; none when
/// no crossing (beyond the grid, or U_cr falling with amplitude).
pub fn amplitude_at(points: &[AmplitudeFlutter], u: f64) -> Option<f64> {
    crossing(points, u, |p| p.critical_wind_speed)
}

/// The pitch amplitudes `[low, high]` the bands allow at `u`: `low` where the upper end
/// of U_cr's interval crosses `u` (zero below it: the section may be at rest), `high`
/// where the lower end does. None when either has no crossing on the grid (the bands
/// allow amplitudes beyond the trained ones, or amplitudes without an interval).
pub fn amplitude_interval(points: &[AmplitudeFlutter], u: f64) -> Option<[f64; 2]> {
    let low = crossing(points, u, |p| p.interval.map(|i| i[1]))?;
    let high = crossing(points, u, |p| p.interval.map(|i| i[0]))?;
    Some([low, high])
}

/// Where the curve `speed(a)` over the grid crosses `u` upward (see [`amplitude_at`]).
fn crossing(
    points: &[AmplitudeFlutter],
    u: f64,
    speed: impl Fn(&AmplitudeFlutter) -> Option<f64>,
) -> Option<f64> {
    let first = speed(points.first()?)?;
    if u < first {
        return Some(0.0);
    }
    points.windows(2).find_map(|w| {
        let (u0, u1) = (speed(&w[0])?, speed(&w[1])?);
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
            interval: u.map(|u| [u - 1.0, u + 1.0]),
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
        // U_cr +- 1 m/s: at 79 the upper curve (76, 78, 82) crosses at 0.025 and the
        // lower (74, 76, 80) at 0.035; at 75.5 the upper has not started (at rest).
        let [lo, hi] = amplitude_interval(&pts, 79.0).unwrap();
        assert!(
            (lo - 0.025).abs() < 1e-12 && (hi - 0.035).abs() < 1e-12,
            "{lo} {hi}"
        );
        let [lo, hi] = amplitude_interval(&pts, 75.5).unwrap();
        assert!(lo == 0.0 && (hi - 0.0175).abs() < 1e-12, "{lo} {hi}");
        // The lower curve passes the grid's end: the bands allow larger amplitudes.
        assert_eq!(amplitude_interval(&pts, 80.5), None);
        // No flutter in range at the largest amplitude: crossings below it still count.
        let open = [pts[0], pts[1], pts[2], p(0.08, None)];
        assert_eq!(
            amplitude_interval(&open, 79.0),
            amplitude_interval(&pts, 79.0)
        );
        assert_eq!(amplitude_interval(&open, 81.5), None);
    }
}
