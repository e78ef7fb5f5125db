//! The bifurcation diagram: a response per wind speed, each reduced to the amplitudes it
//! settles on (issue 12's limit cycles against wind speed). The speeds are independent
//! runs, so they are the one coarse grain of parallel work here (a single response's
//! force evaluations depend on each other step by step).

use super::par_map_counted;
use super::response::{ResponseOptions, respond, superposed_cycle_warning};
use super::structure::Modal;
use crate::aero::AeroError;
use crate::aero::model::SectionModel;
use crate::control::Control;
use faer::Par;

/// One wind speed of a bifurcation diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleRow {
    /// U (m/s).
    pub wind_speed: f64,
    /// Steady pitch amplitude (rad); zero when the motion died out; none when it did not
    /// settle.
    pub pitch_amplitude: Option<f64>,
    /// Steady heave amplitude (m), as `pitch_amplitude`.
    pub heave_amplitude: Option<f64>,
    /// Limit-cycle frequency (Hz).
    pub frequency: Option<f64>,
    /// It settled: on a limit cycle, or at rest.
    pub converged: bool,
}

/// One speed's run of a bifurcation diagram (no samples kept but the start).
fn diagram_run(wind_speed: f64, initial: [f64; 2], duration: f64) -> ResponseOptions {
    ResponseOptions {
        wind_speed,
        duration,
        initial,
        dt: None,
        every: usize::MAX,
    }
}

/// Checks every speed's run of a diagram (a bad speed is named `wind_speeds/i`); the
/// integration steps of all runs together.
pub fn check_diagram(
    s: &Modal,
    speeds: &[f64],
    initial: [f64; 2],
    duration: f64,
) -> Result<f64, AeroError> {
    let mut total = 0.0;
    for (i, &u) in speeds.iter().enumerate() {
        let dt = diagram_run(u, initial, duration)
            .validate(s)
            .map_err(|e| match e {
                AeroError::Invalid { path, reason } if path == "wind_speed" => {
                    AeroError::invalid(format!("wind_speeds/{i}"), reason)
                }
                e => e,
            })?;
        total += (duration / dt).ceil();
    }
    Ok(total)
}

/// The bifurcation diagram: a response per wind speed (in order) from the same start,
/// each reduced to its steady amplitudes; the speeds run in parallel on `par`'s threads.
/// Warnings name the speeds that did not settle, and give a superposed model's caveat
/// when any speed is on a limit cycle ([`superposed_cycle_warning`]).
pub fn limit_cycles(
    model: &SectionModel,
    s: &Modal,
    speeds: &[f64],
    initial: [f64; 2],
    duration: f64,
    par: Par,
    ctl: Control<'_>,
) -> Result<(Vec<CycleRow>, Vec<String>), AeroError> {
    check_diagram(s, speeds, initial, duration)?;
    let one = |&u: &f64, quiet| -> Result<(CycleRow, Option<String>), AeroError> {
        let r = respond(model, s, &diagram_run(u, initial, duration), quiet)?;
        Ok(match (r.limit_cycle, r.at_rest) {
            (Some(c), _) => (
                CycleRow {
                    wind_speed: u,
                    pitch_amplitude: Some(c.pitch_amplitude),
                    heave_amplitude: Some(c.heave_amplitude),
                    frequency: c.frequency,
                    converged: true,
                },
                None,
            ),
            (None, true) => (
                CycleRow {
                    wind_speed: u,
                    pitch_amplitude: Some(0.0),
                    heave_amplitude: Some(0.0),
                    frequency: None,
                    converged: true,
                },
                None,
            ),
            (None, false) => {
                let why = match (r.left_domain, r.static_deflection) {
                    (true, _) => "left the trained amplitudes".to_string(),
                    (false, Some([_, a])) => format!(
                        "settled on a static deflection (pitch {a:.4} rad) without oscillating, not a cycle,"
                    ),
                    (false, None) => "did not settle".to_string(),
                };
                let row = CycleRow {
                    wind_speed: u,
                    pitch_amplitude: None,
                    heave_amplitude: None,
                    frequency: r.frequency,
                    converged: false,
                };
                (row, Some(format!("U = {u} m/s: {why} within {duration} s")))
            }
        })
    };
    // Progress per finished speed.
    let results = par_map_counted(par, speeds, ctl, one);
    let mut rows = Vec::with_capacity(speeds.len());
    let mut warnings = Vec::new();
    for r in results {
        let (row, warning) = r?;
        rows.push(row);
        warnings.extend(warning);
    }
    if rows
        .iter()
        .any(|r| r.pitch_amplitude.is_some_and(|a| a > 0.0))
    {
        warnings.extend(superposed_cycle_warning(model));
    }
    Ok((rows, warnings))
}
