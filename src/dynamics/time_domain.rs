//! Time-domain simulation of the 2-DOF section with ELM forces (the paper's method): a
//! run of the Newmark integrator ([`super::integrator`]) at one wind speed and the growth
//! rate and frequency of its motion.
//!
//! Growth rate: the least-squares slope of ln E over the local maxima of the normalised
//! structural energy E = (h/h_s)^2 + (h'/(w_h h_s))^2 + (a/a_s)^2 + (a'/(w_a a_s))^2 after
//! the transient, halved (E ~ amplitude^2). A run stops early when the motion leaves the
//! trained amplitudes (above: unstable; below half the smallest: stable), or when the
//! slope's sign is certain (|sigma| > 8 standard errors over at least 12 maxima). A run
//! leaves the trained amplitudes by its swing, not its displacement ([`super::trained`]):
//! a model's mean force under oscillation deflects the section statically, and that
//! offset is not growth.

use super::frequency::ModeShape;
use super::integrator::Integrator;
use super::pencil;
use super::start::initial_state;
use super::structure::Modal;
use super::trained::TrainedCheck;
use crate::aero::model::SectionModel;
use crate::aero::records::Motion;
use std::f64::consts::PI;

/// Options of one simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Time step (s); default 1/100 of the pitch period.
    pub dt: Option<f64>,
    /// Simulated duration in heave periods (upper bound; runs usually stop earlier).
    pub heave_periods: f64,
    /// Initial pitch displacement as a fraction of the largest trained pitch amplitude;
    /// default (`None`) the reference amplitude (the trained one nearest the middle among
    /// those recorded at the most reduced velocities), where
    /// the derivatives and their bands are read. (With a start from pitch alone the middle
    /// of the trained amplitudes, the reference until 2026-12-24, was no better than
    /// half the largest in the sampling study; in the flutter mode's shape it is: the
    /// runs then stay near the amplitude they start at. BENCHMARKS.md, "Sampling study".)
    pub initial_fraction: Option<f64>,
    /// Iteration tolerance on the accelerations, relative to (|a| + omega^2 x amplitude).
    /// Default 1e-6: growth rates agree to 5 significant digits between 1e-9 and 1e-5.
    pub tolerance: f64,
    /// Fixed-point iterations at most per step.
    pub max_iterations: usize,
    /// Allow early decisions (off: always simulate the whole duration).
    pub early_stop: bool,
    /// Start in this mode's shape (heave in its ratio and phase to the pitch, velocities
    /// of its frequency) instead of from a pitch displacement alone, which excites both
    /// modes and leaves the flutter mode with only part of the pitch (see
    /// [`crate::dynamics::search::start_in_flutter_mode`]).
    pub mode: Option<ModeShape>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            dt: None,
            heave_periods: 40.0,
            initial_fraction: None,
            tolerance: 1e-6,
            max_iterations: 30,
            early_stop: true,
            mode: None,
        }
    }
}

/// The default time step of a run of `s`: 1/100 of its still-air pitch period.
pub fn default_dt(s: &Modal) -> f64 {
    2.0 * PI / s.omega_a / 100.0
}

/// Outcome of one simulation at one wind speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    /// Wind speed (m/s).
    pub wind_speed: f64,
    /// Growth rate sigma (1/s).
    pub growth_rate: f64,
    /// Frequency (Hz) of the mode that dominates the end of the run (after the transient),
    /// from a matrix-pencil fit of both motions ([`pencil`]): near the critical speed, the
    /// critical mode's own frequency, not a blend with the decaying one.
    pub frequency: Option<f64>,
    /// The motion grew beyond the trained amplitudes.
    pub left_domain: bool,
    /// Steps simulated.
    pub steps: usize,
    /// Steps whose fixed point did not converge within `max_iterations`.
    pub unconverged_steps: usize,
    /// Per motion (heave, pitch), its mean displacement after the transient as the model
    /// reads it (gains applied), relative to its largest trained amplitude: a static
    /// deflection by the model's mean force under oscillation (the run subtracts its
    /// force at rest only), which the derivatives, first harmonics, leave out.
    pub offset: [f64; 2],
}

impl Simulation {
    /// Decaying response.
    pub fn stable(&self) -> bool {
        self.growth_rate < 0.0 && !self.left_domain
    }
}

/// Warnings for the still-air modes whose reduced velocity U / (f B) at wind speed `u`
/// lies outside the trained range of their motion: a time history holding that mode (the
/// heave branch near onset) evaluates the model there, extrapolating.
pub fn mode_warnings(model: &SectionModel, s: &Modal, u: f64) -> Vec<String> {
    let b = model.section.width;
    [(Motion::Heave, s.omega_h), (Motion::Pitch, s.omega_a)]
        .into_iter()
        .filter_map(|(m, w)| {
            let f = w / (2.0 * PI);
            let v = u / (f * b);
            let [lo, hi] = model.domain(m).reduced_velocity;
            // 5 % slack, as the history checks of a prediction.
            (v < 0.95 * lo || v > 1.05 * hi).then(|| {
                format!(
                    "at {u:.2} m/s the still-air {} mode ({f:.3} Hz) sits at v_r {v:.2}, outside the trained [{lo:.2}, {hi:.2}]: where the motion holds it, the forces are extrapolated",
                    m.name()
                )
            })
        })
        .collect()
}

/// Least-squares slope of y on x and its standard error.
pub fn slope(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let b = sxy / sxx;
    let res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, c)| (c - my - b * (a - mx)).powi(2))
        .sum();
    let se = if n > 2.0 {
        (res / (n - 2.0) / sxx).sqrt()
    } else {
        f64::INFINITY
    };
    (b, se)
}

/// The normalised structural energy
/// (h/h_s)^2 + (h'/(w_h h_s))^2 + (a/a_s)^2 + (a'/(w_a a_s))^2.
pub fn energy(s: &Modal, scale: [f64; 2], x: [f64; 2], v: [f64; 2]) -> f64 {
    let [hs, as_] = scale;
    (x[0] / hs).powi(2)
        + (v[0] / (s.omega_h * hs)).powi(2)
        + (x[1] / as_).powi(2)
        + (v[1] / (s.omega_a * as_)).powi(2)
}

/// The frequencies (Hz) a flutter mode of `s` can have: from half the lower still-air
/// frequency to 1.5 times the higher. Outside lie a slow drift of a decaying run (a pole
/// near 0 Hz) and the harmonics of a non-linear model's motion (3 f and up).
fn modal_band(s: &Modal) -> [f64; 2] {
    let (lo, hi) = (s.omega_h.min(s.omega_a), s.omega_h.max(s.omega_a));
    [0.5 * lo / (2.0 * PI), 1.5 * hi / (2.0 * PI)]
}

/// The frequency (Hz) of the mode of `s` that dominates the end of a run sampled every `dt`
/// seconds, from heave and pitch each divided by its scale (the trained amplitude): a
/// matrix-pencil fit ([`pencil::dominant_frequency`]) inside [`modal_band`], so that two
/// modes still present, a slow drift or a non-linear model's harmonics do not decide it.
pub(crate) fn mode_frequency(s: &Modal, dt: f64, heave: &[f64], pitch: &[f64]) -> Option<f64> {
    pencil::dominant_frequency(
        &[heave, pitch],
        dt,
        2.0 * PI / s.omega_a / dt,
        modal_band(s),
    )
}

/// Simulates the section at wind speed `u` from an initial displacement
/// ([`SimulationOptions::initial_fraction`], [`SimulationOptions::mode`]).
pub fn simulate(model: &SectionModel, s: &Modal, u: f64, opts: &SimulationOptions) -> Simulation {
    let dt = opts.dt.unwrap_or_else(|| default_dt(s));
    let steps = (opts.heave_periods * 2.0 * PI / s.omega_h / dt).ceil() as usize;
    let (h_max, a_max) = (model.heave.amplitude[1], model.pitch.amplitude[1]);
    let a_min = model.pitch.amplitude[0];
    let start = initial_state(model, opts);
    let (x0, v0, g) = (start.displacement, start.velocity, start.gains);
    // The run's checks are on the motion as the model reads it (gains applied).
    let scale = [h_max.max(1e-12) / g[0], a_max.max(1e-12) / g[1]];
    let mut it = Integrator::new(model, s, u, dt, &start, opts);
    let energy = |x, v| energy(s, scale, x, v);
    let transient = (3.0 * 2.0 * PI / s.omega_a / dt) as usize;
    let (mut peak_t, mut peak_ln) = (Vec::new(), Vec::new());
    let (mut e_prev2, mut e_prev) = (f64::NAN, energy(it.x, it.v));
    let mut history = [Vec::new(), Vec::new()];
    let mut unconverged = 0;
    let mut left_domain = false;
    let mut done = 0;
    let mut trained = TrainedCheck::new([h_max, a_max]);
    // A tracked motion is read at its trained amplitude whatever its own: it can neither
    // leave the trained amplitudes nor fall below them.
    let [free_h, free_a] = start.track.map(|t| t.is_none());
    for n in 1..=steps {
        if !it.step() {
            unconverged += 1;
        }
        let (x, v) = (it.x, it.v);
        if n > transient {
            history[0].push(x[0] / scale[0]);
            history[1].push(x[1] / scale[1]);
        }
        done = n;
        let e = energy(x, v);
        if n > transient + 1 && e_prev > e_prev2 && e_prev >= e {
            peak_t.push((n - 1) as f64 * dt);
            peak_ln.push(e_prev.ln());
        }
        (e_prev2, e_prev) = (e_prev, e);
        // Each motion as the model reads it (gains applied).
        if trained.left(
            [g[0] * x[0], g[1] * x[1]],
            [g[0] * v[0], g[1] * v[1]],
            [free_h, free_a],
        ) {
            left_domain = true;
            break;
        }
        if opts.early_stop && peak_t.len() >= 12 {
            let small =
                (g[1] * x[1]).abs() < 0.5 * a_min && e.sqrt() < 0.5 * a_min / a_max.max(1e-12);
            if free_a && small {
                break;
            }
            if peak_t.len() % 4 == 0 {
                let (b, se) = slope(&peak_t, &peak_ln);
                if b.abs() > 8.0 * se {
                    break;
                }
            }
        }
    }
    let growth_rate = if peak_t.len() >= 3 {
        0.5 * slope(&peak_t, &peak_ln).0
    } else if left_domain {
        // Grew out of the domain before the envelope could be fitted: the average rate.
        (energy(it.x, it.v) / energy(x0, v0)).ln() / (2.0 * done as f64 * dt)
    } else {
        0.0
    };
    // The history is each motion as read over its largest trained amplitude.
    let offset = history.each_ref().map(|h| match h.len() {
        0 => 0.0,
        n => h.iter().sum::<f64>() / n as f64,
    });
    Simulation {
        wind_speed: u,
        growth_rate,
        frequency: mode_frequency(s, dt, &history[0], &history[1]),
        left_domain,
        steps: done,
        unconverged_steps: unconverged,
        offset,
    }
}
