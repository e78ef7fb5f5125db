//! Response histories of the 2-DOF section under the model's forces, and the limit cycle
//! they settle on: the post-flutter behaviour a linear derivative model cannot give.
//!
//! The integration is the flutter search's ([`Integrator`]); the run is never stopped
//! early except when the motion leaves the trained amplitudes, by the search's rule
//! ([`super::trained`]; then it stops with a warning: no silent extrapolation). A limit
//! cycle is declared when the peak pitch amplitudes of the last two windows (each a fifth
//! of the run) differ by under 1 % and the motion has not died out (to under 1 % of its
//! start).

use super::integrator::Integrator;
use super::start::Start;
use super::structure::Modal;
use super::time_domain::{
    SimulationOptions, default_dt, energy, mode_frequency, mode_warnings, slope,
};
use super::trained::TrainedCheck;
use crate::aero::AeroError;
use crate::aero::calculus::dominant_frequency;
use crate::aero::error::positive_at_most;
use crate::aero::model::SectionModel;
use crate::control::Control;

/// Steps per response at most (2,000 s at T_a / 100 of a 0.278 Hz pitch mode is 56,000).
pub const MAX_STEPS: usize = 2_000_000;
/// Samples kept at most (raise `every` for longer runs).
pub const MAX_SAMPLES: usize = 200_000;
/// Largest time step (s).
const MAX_DT: f64 = 10.0;
/// Steps between cancellation checks.
const CHECK_EVERY: usize = 4096;

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseOptions {
    /// U (m/s).
    pub wind_speed: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Initial displacements [h (m), a (rad)], at rest.
    pub initial: [f64; 2],
    /// Time step (s); default T_a / 100.
    pub dt: Option<f64>,
    /// Keep every n-th step.
    pub every: usize,
}

/// A limit cycle: steady amplitudes and frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCycle {
    /// Heave amplitude (m).
    pub heave_amplitude: f64,
    /// Pitch amplitude (rad).
    pub pitch_amplitude: f64,
    /// Frequency (Hz).
    pub frequency: Option<f64>,
}

/// A response history.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Time (s) of each kept sample.
    pub time: Vec<f64>,
    /// h (m).
    pub heave: Vec<f64>,
    /// a (rad).
    pub pitch: Vec<f64>,
    /// Lift (N/m).
    pub lift: Vec<f64>,
    /// Moment (N m/m).
    pub moment: Vec<f64>,
    /// Growth rate (1/s) of the structural energy envelope over the run's second half
    /// (of the whole run when it left the trained amplitudes first).
    pub growth_rate: f64,
    /// Frequency (Hz) of the mode that dominates the end of the run (a matrix-pencil fit
    /// of both motions over the second half, as the flutter search's simulations).
    pub frequency: Option<f64>,
    /// The limit cycle the run settled on, if it did.
    pub limit_cycle: Option<LimitCycle>,
    /// The motion left the trained amplitudes (the run stopped there).
    pub left_domain: bool,
    /// The motion died out: the last fifth's peak pitch under 1 % of the start's (or of
    /// a hundredth of the largest trained amplitude, from a heave start).
    pub at_rest: bool,
    /// The motion settled off rest without oscillating: the last fifth's mean [h (m), a
    /// (rad)] where its pitch swings by under [`STATIC_SWING`] of its peak (a static
    /// divergence, or a mean force, held by the model's non-linearity): no limit cycle.
    pub static_deflection: Option<[f64; 2]>,
    /// Explanations.
    pub warnings: Vec<String>,
}

impl ResponseOptions {
    /// Checks the options for the structure `s`; the time step it will use.
    pub fn validate(&self, s: &Modal) -> Result<f64, AeroError> {
        positive_at_most(
            "wind_speed",
            self.wind_speed,
            crate::aero::error::MAX_WIND_SPEED,
        )?;
        positive_at_most("duration", self.duration, 1e6)?;
        let dt = match self.dt {
            Some(dt) => positive_at_most("dt", dt, MAX_DT)?,
            None => {
                let dt = default_dt(s);
                if !(dt.is_finite() && dt <= MAX_DT) {
                    return Err(AeroError::invalid(
                        "dt",
                        format!(
                            "the default T_a / 100 = {dt:.3e} s is over {MAX_DT} s (a very low pitch frequency): give dt"
                        ),
                    ));
                }
                dt
            }
        };
        for (i, x) in self.initial.iter().enumerate() {
            if !x.is_finite() {
                return Err(AeroError::invalid(
                    format!("initial/{}", ["heave", "pitch"][i]),
                    "must be finite",
                ));
            }
        }
        let steps = (self.duration / dt).ceil();
        if steps > MAX_STEPS as f64 {
            return Err(AeroError::invalid(
                "duration",
                format!(
                    "{steps:.0} steps of {dt:.4} s; at most {MAX_STEPS}: shorten it or give a larger dt"
                ),
            ));
        }
        if self.every == 0 || steps / self.every as f64 > MAX_SAMPLES as f64 {
            return Err(AeroError::invalid(
                "every",
                format!(
                    "must be at least 1 and keep at most {MAX_SAMPLES} samples of {steps:.0} steps"
                ),
            ));
        }
        Ok(dt)
    }
}

/// Peak |x| of a window.
fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Half the range of a window.
fn swing(x: &[f64]) -> f64 {
    let (lo, hi) = (x.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(*v), hi.max(*v))
    });
    0.5 * (hi - lo)
}

/// A settled motion whose pitch swings by less than this share of its peak is a static
/// deflection, not a limit cycle: a cycle's swing is of the order of its peak (all of it
/// about rest), and one about an offset 99 times its swing is no oscillation a user asks
/// for; a static state's residual swing decays towards zero (8e-4 of the peak after 120 s
/// on the bundled model diverging at 36 m/s, f_a 0.1 Hz).
pub const STATIC_SWING: f64 = 0.01;

/// The section's response at one wind speed under the model's forces.
pub fn respond(
    model: &SectionModel,
    s: &Modal,
    opts: &ResponseOptions,
    ctl: Control<'_>,
) -> Result<Response, AeroError> {
    let dt = opts.validate(s)?;
    let steps = (opts.duration / dt).ceil() as usize;
    let (h_max, a_max) = (model.heave.amplitude[1], model.pitch.amplitude[1]);
    let mut warnings: Vec<String> = (model.features_warning().into_iter())
        .chain(mode_warnings(model, s, opts.wind_speed))
        .collect();
    if opts.initial[0].abs() > h_max || opts.initial[1].abs() > a_max {
        return Err(AeroError::invalid(
            "initial",
            format!(
                "starts outside the trained amplitudes (heave {h_max:.3} m, pitch {a_max:.4} rad)"
            ),
        ));
    }
    let sim = SimulationOptions::default();
    // Read as it is: a response's amplitude dependence is the point.
    let start = Start::at(opts.initial, [0.0; 2]);
    let mut it = Integrator::new(model, s, opts.wind_speed, dt, &start, &sim);
    let scale = [h_max.max(1e-12), a_max.max(1e-12)];
    let mut trained = TrainedCheck::new([h_max, a_max]);
    // Every step's displacements (for the windows), the kept samples for the answer.
    let (mut hs, mut als) = (Vec::with_capacity(steps + 1), Vec::with_capacity(steps + 1));
    let mut out = Response {
        time: Vec::new(),
        heave: Vec::new(),
        pitch: Vec::new(),
        lift: Vec::new(),
        moment: Vec::new(),
        growth_rate: 0.0,
        frequency: None,
        limit_cycle: None,
        left_domain: false,
        at_rest: false,
        static_deflection: None,
        warnings: Vec::new(),
    };
    let (mut peak_t, mut peak_ln) = (Vec::new(), Vec::new());
    let mut e = [f64::NAN, energy(s, scale, it.x, it.v)];
    let mut unconverged = 0;
    let mut t_end = 0.0;
    for n in 0..=steps {
        t_end = n as f64 * dt;
        if n > 0 {
            if !it.step() {
                unconverged += 1;
            }
            let en = energy(s, scale, it.x, it.v);
            if 2 * n > steps && e[1] > e[0] && e[1] >= en {
                peak_t.push((n - 1) as f64 * dt);
                peak_ln.push(e[1].ln());
            }
            e = [e[1], en];
        }
        if n % CHECK_EVERY == 0 {
            ctl.checkpoint().map_err(|_| AeroError::Cancelled)?;
            ctl.report(n as f64 / steps as f64);
        }
        hs.push(it.x[0]);
        als.push(it.x[1]);
        if n % opts.every == 0 {
            let (l, m) = it.forces();
            out.time.push(n as f64 * dt);
            out.heave.push(it.x[0]);
            out.pitch.push(it.x[1]);
            out.lift.push(l);
            out.moment.push(m);
        }
        if trained.left(it.x, it.v, [true; 2]) {
            out.left_domain = true;
            warnings.push(format!(
                "stopped at t = {:.1} s: the motion left the trained amplitudes (heave {h_max:.3} m, pitch {a_max:.4} rad); the model is not extrapolated",
                n as f64 * dt
            ));
            break;
        }
    }
    if unconverged > 0 {
        warnings.push(format!(
            "{unconverged} steps' force iteration did not converge"
        ));
    }
    if peak_t.len() >= 3 {
        out.growth_rate = 0.5 * slope(&peak_t, &peak_ln).0;
    } else if out.left_domain {
        // Grew out of the domain before the envelope could be fitted: the average rate.
        let t = t_end;
        let (e0, e1) = (
            energy(s, scale, opts.initial, [0.0; 2]),
            energy(s, scale, it.x, it.v),
        );
        out.growth_rate = (e1 / e0.max(1e-300)).ln() / (2.0 * t.max(dt));
    }
    let w = als.len() / 5;
    let start = opts.initial[1].abs().max(0.01 * a_max);
    out.at_rest = !out.left_domain && w >= 16 && peak(&als[als.len() - w..]) < 0.01 * start;
    let half = als.len() / 2;
    if !out.at_rest && als.len() - half >= 16 {
        let scaled = |v: &[f64], by: f64| v[half..].iter().map(|x| x / by).collect::<Vec<_>>();
        let (h, a) = (scaled(&hs, scale[0]), scaled(&als, scale[1]));
        out.frequency = mode_frequency(s, dt, &h, &a);
    }
    if !out.left_domain && !out.at_rest && w >= 16 {
        let (prev, last) = (
            &als[als.len() - 2 * w..als.len() - w],
            &als[als.len() - w..],
        );
        let (a1, a2) = (peak(prev), peak(last));
        if swing(last) < STATIC_SWING * a2 {
            let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
            let [h, a] = [mean(&hs[hs.len() - w..]), mean(last)];
            out.static_deflection = Some([h, a]);
            let beyond = if a.abs() > a_max || h.abs() > h_max {
                format!(
                    ", beyond the trained amplitudes (heave {h_max:.3} m, pitch {a_max:.4} rad): there the model is extrapolated"
                )
            } else {
                String::new()
            };
            warnings.push(format!(
                "settled on a static deflection, heave {h:.3} m and pitch {a:.4} rad, without oscillating: a static divergence (see the flutter answer's divergence_wind_speed) or a mean force, not a limit cycle{beyond}"
            ));
        } else if (a2 / a1 - 1.0).abs() < 0.01 {
            out.limit_cycle = Some(LimitCycle {
                heave_amplitude: peak(&hs[hs.len() - w..]),
                pitch_amplitude: a2,
                frequency: dominant_frequency(last, dt),
            });
            warnings.extend(superposed_cycle_warning(model));
        } else if a2 > a1 {
            warnings.push("still growing at the end: no limit cycle yet (run longer)".into());
        }
    }
    ctl.report(1.0);
    let histories = [&out.time, &out.heave, &out.pitch, &out.lift, &out.moment];
    if histories.iter().any(|h| h.iter().any(|v| !v.is_finite())) || !out.growth_rate.is_finite() {
        return Err(AeroError::invalid(
            "dt",
            "the integration diverged (a non-finite state): give a smaller dt",
        ));
    }
    out.warnings = warnings;
    Ok(out)
}

/// The caveat of a superposed model's limit cycles (on a response's, and once on a
/// diagram's): none of their figures, nor the intervals the bands give them, holds the
/// coupling the superposition drops. None for a coupled model.
pub fn superposed_cycle_warning(model: &SectionModel) -> Option<String> {
    model.reads_motions_apart().then(|| {
        "superposed model: each motion's forces are learnt alone and added, so the \
         aerodynamic coupling of heave and pitch, which shapes a limit cycle, is in \
         neither these amplitudes nor their intervals (on the non-linear reference \
         section such cycles were 17-21 % off, outside their intervals); for limit \
         cycles train the coupled form on coupled records"
            .to_string()
    })
}
