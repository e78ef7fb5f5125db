//! What the derivatives' bands say of the steady state a response or a diagram row
//! settles on: intervals on a limit cycle's amplitudes, from the describing function's
//! U_cr intervals ([`super::describing`]) taken to the time domain as ratios; and, at
//! rest, whether the bands allow flutter at that speed.

use super::describing::{
    AmplitudeFlutter, amplitude_at, amplitude_interval, at_amplitude, flutter_by_amplitude,
};
use super::response::Response;
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::derivatives::flutter_grid;
use crate::aero::model::SectionModel;
use crate::control::Control;
use faer::Par;

/// The intervals `[pitch, heave]` (rad, m) of a limit cycle's amplitudes; none each
/// where there is none.
pub type CycleIntervals = [Option<[f64; 2]>; 2];

/// The interval of a time-domain limit-cycle pitch amplitude `td` at a speed where the
/// estimate is `est` with the bands' interval `iv` ([`amplitude_interval`]): `td` times
/// `iv / est`. The estimate is biased against the time domain (one harmonic, heave at
/// the mode's ratio: 10-15 % high at 5-7 degrees on the non-linear plate) but moves with
/// the derivatives as it does: shifting U_cr(a) by the bands moves either curve along
/// the speed axis, and two curves in proportion keep that proportion. Where the
/// estimate is at rest (`est` 0, below its onset) there is no ratio, and the interval
/// is the estimate's, spanned to hold `td`.
pub fn time_domain_interval(td: f64, est: f64, iv: [f64; 2]) -> [f64; 2] {
    if est > 0.0 {
        iv.map(|a| td * a / est)
    } else {
        [iv[0].min(td), iv[1].max(td)]
    }
}

/// The intervals `[pitch, heave]` of a diagram row's steady amplitudes (rad, m) from the
/// estimate `est` and its interval `iv` at the row's speed: pitch by
/// [`time_domain_interval`], heave at the same ratios (the flutter mode's heave goes with
/// its pitch; none at rest, where there is no ratio). None where an input is.
pub fn cycle_intervals(
    (pitch, heave): (Option<f64>, Option<f64>),
    est: Option<f64>,
    iv: Option<[f64; 2]>,
) -> CycleIntervals {
    let pitch_iv = match (pitch, est, iv) {
        (Some(td), Some(est), Some(iv)) => Some(time_domain_interval(td, est, iv)),
        _ => None,
    };
    let heave_iv = match (pitch, heave, pitch_iv) {
        (Some(a), Some(h), Some(iv)) if a > 0.0 => Some(iv.map(|x| h * x / a)),
        _ => None,
    };
    [pitch_iv, heave_iv]
}

/// [`flutter_by_amplitude`] beside an answer that stands without it (a diagram, a
/// response): a failure other than cancellation becomes a warning and no points (no
/// estimate, no intervals), not the answer's error, whose field names would belong to
/// the describing function's extractions rather than to the request.
pub fn flutter_by_amplitude_or_warning(
    model: &SectionModel,
    s: &Modal,
    par: Par,
    ctl: Control<'_>,
) -> Result<(Vec<AmplitudeFlutter>, Option<String>), AeroError> {
    or_warning(flutter_by_amplitude(model, s, par, ctl))
}

/// See [`flutter_by_amplitude_or_warning`].
fn or_warning(
    df: Result<Vec<AmplitudeFlutter>, AeroError>,
) -> Result<(Vec<AmplitudeFlutter>, Option<String>), AeroError> {
    match df {
        Ok(points) => Ok((points, None)),
        Err(AeroError::Cancelled) => Err(AeroError::Cancelled),
        Err(e) => Ok((
            Vec::new(),
            Some(format!(
                "no describing function, so no limit-cycle intervals: {e}"
            )),
        )),
    }
}

/// What the bands say of one response at `u` (`r`): on a limit cycle its intervals
/// `[pitch, heave]` (the describing function over the trained amplitudes, then
/// [`cycle_intervals`] at `u`); at rest, a warning when U_cr's interval at the smallest
/// trained pitch amplitude (the onset's; one amplitude of the describing function)
/// reaches down to `u`: the model is at rest there, the section it describes may not
/// be. Nothing otherwise, and nothing is run without bands. With the describing
/// function's own warning when it fails ([`flutter_by_amplitude_or_warning`]).
pub fn response_bands(
    model: &SectionModel,
    s: &Modal,
    u: f64,
    r: &Response,
    par: Par,
    ctl: Control<'_>,
) -> Result<(CycleIntervals, Option<String>), AeroError> {
    if model.calibration.is_none() {
        return Ok(([None, None], None));
    }
    match (&r.limit_cycle, r.at_rest) {
        (Some(c), _) => {
            let (df, warning) = flutter_by_amplitude_or_warning(model, s, par, ctl)?;
            let intervals = cycle_intervals(
                (Some(c.pitch_amplitude), Some(c.heave_amplitude)),
                amplitude_at(&df, u),
                amplitude_interval(&df, u),
            );
            Ok((intervals, warning))
        }
        (None, true) => Ok(([None, None], rest_warning(model, s, u, ctl)?)),
        (None, false) => Ok(([None, None], None)),
    }
}

/// See [`response_bands`], at rest.
fn rest_warning(
    model: &SectionModel,
    s: &Modal,
    u: f64,
    ctl: Control<'_>,
) -> Result<Option<String>, AeroError> {
    let a = model.pitch.amplitude[0];
    // Its extractions' progress would restart at each pass: the caller's stays put.
    let quiet = ctl.with_progress(&|_| {});
    match at_amplitude(model, s, &flutter_grid(model), a, quiet) {
        Ok(AmplitudeFlutter {
            critical_wind_speed: Some(u_cr),
            interval: Some([lo, hi]),
            ..
        }) if lo <= u => Ok(Some(format!(
            "at rest here, but within the derivatives' 90 % bands the section may flutter \
             from {lo:.2} m/s: at the smallest trained pitch amplitude ({a:.4} rad) U_cr is \
             {u_cr:.2} m/s in [{lo:.2}, {hi:.2}]"
        ))),
        Ok(_) => Ok(None),
        Err(AeroError::Cancelled) => Err(AeroError::Cancelled),
        Err(e) => Ok(Some(format!("no check of the bands at rest: {e}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_domain_amplitude_takes_the_estimates_relative_interval() {
        // 10 % above the estimate: the interval 10 % above the estimate's, as a ratio.
        let [lo, hi] = time_domain_interval(0.033, 0.03, [0.025, 0.035]);
        assert!((lo - 0.0275).abs() < 1e-15 && (hi - 0.0385).abs() < 1e-15);
        // The estimate at rest: its interval, spanned to hold the time domain's cycle.
        assert_eq!(time_domain_interval(0.02, 0.0, [0.0, 0.015]), [0.0, 0.02]);
        assert_eq!(time_domain_interval(0.0, 0.0, [0.0, 0.015]), [0.0, 0.015]);
        // Heave at the pitch interval's ratios; none at rest or without an estimate.
        let [p, h] = cycle_intervals((Some(0.04), Some(2.0)), Some(0.04), Some([0.03, 0.05]));
        let close = |[a, b]: [f64; 2], [c, d]: [f64; 2]| (a - c).abs() + (b - d).abs() < 1e-15;
        assert!(close(p.unwrap(), [0.03, 0.05]), "{p:?}");
        let [lo, hi] = h.unwrap();
        assert!((lo - 1.5).abs() < 1e-12 && (hi - 2.5).abs() < 1e-12);
        let rest = cycle_intervals((Some(0.0), Some(0.0)), Some(0.0), Some([0.0, 0.01]));
        assert_eq!(rest, [Some([0.0, 0.01]), None]);
        assert_eq!(
            cycle_intervals((Some(0.04), Some(2.0)), None, None),
            [None, None]
        );
    }

    #[test]
    fn a_failed_describing_function_is_a_warning_and_cancellation_stays_an_error() {
        let point = AmplitudeFlutter {
            pitch_amplitude: 0.01,
            critical_wind_speed: Some(78.0),
            interval: Some([77.0, 79.0]),
        };
        assert_eq!(or_warning(Ok(vec![point])).unwrap(), (vec![point], None));
        let failed = AeroError::invalid("derivatives/reduced_velocities", "too few points");
        let (points, warning) = or_warning(Err(failed)).unwrap();
        let warning = warning.unwrap();
        assert!(points.is_empty());
        assert!(
            warning.starts_with("no describing function, so no limit-cycle intervals")
                && warning.contains("too few points"),
            "{warning}"
        );
        assert!(matches!(
            or_warning(Err(AeroError::Cancelled)),
            Err(AeroError::Cancelled)
        ));
    }
}
