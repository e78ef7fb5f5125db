//! Time-domain simulation of the 2-DOF section with ELM forces (the paper's method).
//!
//! Newmark average acceleration (gamma = 1/2, beta = 1/4: unconditionally stable, no
//! numerical damping, which matters when the answer is a damping sign). The aerodynamic
//! forces depend on the current acceleration, so within each step they are iterated to a
//! fixed point: the structural part is solved implicitly,
//! (m + c dt/2 + k dt^2/4) a_{n+1} = F(u_{n+1}, v_{n+1}, a_{n+1}) - c v* - k u*,
//! with the predictors u*, v*, and F re-evaluated until a_{n+1} stops changing (a chord
//! iteration, see below). The air's added mass is a few percent of a deck's, so it
//! contracts fast.
//!
//! Forces are the model's self-excited forces: its output at zero motion (a static
//! offset, e.g. a model's bias) is subtracted.
//!
//! Growth rate: the least-squares slope of ln E over the local maxima of the normalised
//! structural energy E = (h/h_s)^2 + (h'/(w_h h_s))^2 + (a/a_s)^2 + (a'/(w_a a_s))^2 after
//! the transient, halved (E ~ amplitude^2). A run stops early when the motion leaves the
//! trained amplitudes (above: unstable; below half the smallest: stable), or when the
//! slope's sign is certain (|sigma| > 8 standard errors over at least 12 maxima).

use super::pencil;
use super::structure::Modal;
use crate::aero::model::SectionModel;
use crate::aero::records::Motion;
use crate::elm::Scratch;
use std::f64::consts::PI;

/// Options of one simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Time step (s); default 1/100 of the pitch period.
    pub dt: Option<f64>,
    /// Simulated duration in heave periods (upper bound; runs usually stop earlier).
    pub heave_periods: f64,
    /// Initial pitch displacement as a fraction of the largest trained pitch amplitude.
    /// (Starting at the middle of the trained amplitudes instead was tried in the sampling
    /// study: no better on records of several amplitudes, and records of one amplitude
    /// stayed unreliable either way, so the search warns about those.)
    pub initial_fraction: f64,
    /// Iteration tolerance on the accelerations, relative to (|a| + omega^2 x amplitude).
    /// Default 1e-6: growth rates agree to 5 significant digits between 1e-9 and 1e-5.
    pub tolerance: f64,
    /// Fixed-point iterations at most per step.
    pub max_iterations: usize,
    /// Allow early decisions (off: always simulate the whole duration).
    pub early_stop: bool,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            dt: None,
            heave_periods: 40.0,
            initial_fraction: 0.5,
            tolerance: 1e-6,
            max_iterations: 30,
            early_stop: true,
        }
    }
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
}

impl Simulation {
    /// Decaying response.
    pub fn stable(&self) -> bool {
        self.growth_rate < 0.0 && !self.left_domain
    }
}

/// The self-excited forces of a section model at one wind speed.
struct Aero<'m> {
    model: &'m SectionModel,
    b: f64,
    u: f64,
    lift_scale: f64,
    moment_scale: f64,
    offset: [f64; 2],
    scratch: Scratch,
}

impl<'m> Aero<'m> {
    fn new(model: &'m SectionModel, u: f64) -> Self {
        let mut a = Self {
            model,
            b: model.section.width,
            u,
            lift_scale: model.section.lift_scale(u),
            moment_scale: model.section.moment_scale(u),
            offset: [0.0; 2],
            scratch: Scratch::default(),
        };
        a.offset = a.coefficients([0.0; 3], [0.0; 3]);
        a
    }

    fn coefficients(&mut self, h: [f64; 3], a: [f64; 3]) -> [f64; 2] {
        let fh = Motion::Heave.features(self.b, self.u, h[0], h[1], h[2]);
        let fa = Motion::Pitch.features(self.b, self.u, a[0], a[1], a[2]);
        let (l, m) = self.model.coefficients(&fh, &fa, &mut self.scratch);
        [l, m]
    }

    /// Lift (N/m) and moment (N m/m).
    fn forces(&mut self, h: [f64; 3], a: [f64; 3]) -> (f64, f64) {
        let c = self.coefficients(h, a);
        (
            (c[0] - self.offset[0]) * self.lift_scale,
            (c[1] - self.offset[1]) * self.moment_scale,
        )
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

/// The Newmark integrator of the section under the model's forces, one step at a time:
/// the state (displacement, velocity, acceleration of heave and pitch) after each step.
pub struct Integrator<'m> {
    aero: Aero<'m>,
    dt: f64,
    /// Per DOF: mass, damping, stiffness.
    dofs: [(f64, f64, f64); 2],
    eff: [f64; 2],
    /// (diag(eff) - J)^{-1} of the chord method.
    jacobian: [[f64; 2]; 2],
    scale: [f64; 2],
    tolerance: f64,
    max_iterations: usize,
    /// Heave, pitch displacement.
    pub x: [f64; 2],
    /// Velocities.
    pub v: [f64; 2],
    /// Accelerations.
    pub a: [f64; 2],
    /// The acceleration one step back (the first guess's extrapolation).
    a_prev: [f64; 2],
}

impl<'m> Integrator<'m> {
    /// At rest at the displacements `initial` [h, a] (the trained amplitudes scale the
    /// iteration's tolerance).
    pub fn new(
        model: &'m SectionModel,
        s: &Modal,
        u: f64,
        dt: f64,
        initial: [f64; 2],
        opts: &SimulationOptions,
    ) -> Self {
        let mut aero = Aero::new(model, u);
        let (hs, as_) = (
            model.heave.amplitude[1].max(1e-12),
            model.pitch.amplitude[1].max(1e-12),
        );
        let dofs = [
            (
                s.mass,
                2.0 * s.mass * s.zeta_h * s.omega_h,
                s.mass * s.omega_h * s.omega_h,
            ),
            (
                s.inertia,
                2.0 * s.inertia * s.zeta_a * s.omega_a,
                s.inertia * s.omega_a * s.omega_a,
            ),
        ];
        let eff = dofs.map(|(m, c, k)| m + c * dt / 2.0 + k * dt * dt / 4.0);
        let x = initial;
        let v = [0.0; 2];
        let a = {
            let (l, m) = aero.forces([x[0], 0.0, 0.0], [x[1], 0.0, 0.0]);
            [
                (l - dofs[0].2 * x[0]) / dofs[0].0,
                (m - dofs[1].2 * x[1]) / dofs[1].0,
            ]
        };
        let scale = [s.omega_h * s.omega_h * hs, s.omega_a * s.omega_a * as_];
        // The chord method: Newton's iteration with the 2 x 2 Jacobian of the step map
        // a_{n+1} -> F(u*, v*, a_{n+1}) frozen at the initial state. It removes the linear
        // part of the aerodynamic coupling from the iteration; with the extrapolated first
        // guess it takes 1-4 evaluations per step at the default tolerance (more as the
        // motion grows; BENCHMARKS.md, "Flutter").
        let up = [0, 1].map(|i| x[i] + dt * v[i] + dt * dt / 4.0 * a[i]);
        let vp = [0, 1].map(|i| v[i] + dt / 2.0 * a[i]);
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let d = 1e-4 * scale[k];
            let (mut ap, mut am) = (a, a);
            ap[k] += d;
            am[k] -= d;
            let (fp, fm) = (
                step_forces(&mut aero, dt, up, vp, ap),
                step_forces(&mut aero, dt, up, vp, am),
            );
            for i in 0..2 {
                j[i][k] = (fp[i] - fm[i]) / (2.0 * d);
            }
        }
        let m = [[eff[0] - j[0][0], -j[0][1]], [-j[1][0], eff[1] - j[1][1]]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let jacobian = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        Self {
            aero,
            dt,
            dofs,
            eff,
            jacobian,
            scale,
            tolerance: opts.tolerance,
            max_iterations: opts.max_iterations,
            x,
            v,
            a,
            a_prev: a,
        }
    }

    /// One step; false when the fixed point did not converge within the iterations.
    pub fn step(&mut self) -> bool {
        let (x, v, a, dt) = (self.x, self.v, self.a, self.dt);
        let up = [0, 1].map(|i| x[i] + dt * v[i] + dt * dt / 4.0 * a[i]);
        let vp = [0, 1].map(|i| v[i] + dt / 2.0 * a[i]);
        // Linear extrapolation of the acceleration as the first guess. (A quadratic one
        // saves 23-30 % of the force evaluations near U_cr but, at the default tolerance,
        // flipped a growth rate's sign on a sampling-study model: BENCHMARKS.md, "Flutter".)
        let mut an = [0, 1].map(|i| 2.0 * a[i] - self.a_prev[i]);
        let mut converged = false;
        for _ in 0..self.max_iterations {
            let f = step_forces(&mut self.aero, dt, up, vp, an);
            let r = [0, 1].map(|i| {
                self.eff[i] * an[i] + self.dofs[i].1 * vp[i] + self.dofs[i].2 * up[i] - f[i]
            });
            let j = &self.jacobian;
            let delta = [0, 1].map(|i| j[i][0] * r[0] + j[i][1] * r[1]);
            let change = (0..2)
                .map(|i| delta[i].abs() / (an[i].abs() + self.scale[i]))
                .fold(0.0, f64::max);
            an = [0, 1].map(|i| an[i] - delta[i]);
            if change <= self.tolerance {
                converged = true;
                break;
            }
        }
        self.a_prev = a;
        self.x = [0, 1].map(|i| up[i] + dt * dt / 4.0 * an[i]);
        self.v = [0, 1].map(|i| vp[i] + dt / 2.0 * an[i]);
        self.a = an;
        converged
    }

    /// Lift (N/m) and moment (N m/m) at the current state.
    pub fn forces(&mut self) -> (f64, f64) {
        let (x, v, a) = (self.x, self.v, self.a);
        self.aero.forces([x[0], v[0], a[0]], [x[1], v[1], a[1]])
    }
}

/// The forces at the end of a step whose predictors are `up`, `vp`, for the end
/// acceleration `an`.
fn step_forces(aero: &mut Aero<'_>, dt: f64, up: [f64; 2], vp: [f64; 2], an: [f64; 2]) -> [f64; 2] {
    let un = [0, 1].map(|i| up[i] + dt * dt / 4.0 * an[i]);
    let vn = [0, 1].map(|i| vp[i] + dt / 2.0 * an[i]);
    let (l, m) = aero.forces([un[0], vn[0], an[0]], [un[1], vn[1], an[1]]);
    [l, m]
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

/// Simulates the section at wind speed `u` from an initial pitch displacement.
pub fn simulate(model: &SectionModel, s: &Modal, u: f64, opts: &SimulationOptions) -> Simulation {
    let dt = opts.dt.unwrap_or(2.0 * PI / s.omega_a / 100.0);
    let steps = (opts.heave_periods * 2.0 * PI / s.omega_h / dt).ceil() as usize;
    let (h_max, a_max) = (model.heave.amplitude[1], model.pitch.amplitude[1]);
    let a_min = model.pitch.amplitude[0];
    let scale = [h_max.max(1e-12), a_max.max(1e-12)];
    let a0 = opts.initial_fraction * a_max;
    let mut it = Integrator::new(model, s, u, dt, [0.0, a0], opts);
    let energy = |x, v| energy(s, scale, x, v);
    let transient = (3.0 * 2.0 * PI / s.omega_a / dt) as usize;
    let (mut peak_t, mut peak_ln) = (Vec::new(), Vec::new());
    let (mut e_prev2, mut e_prev) = (f64::NAN, energy(it.x, it.v));
    let mut history = [Vec::new(), Vec::new()];
    let mut unconverged = 0;
    let mut left_domain = false;
    let mut done = 0;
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
        if x[0].abs() > 1.05 * h_max || x[1].abs() > 1.05 * a_max {
            left_domain = true;
            break;
        }
        if opts.early_stop && peak_t.len() >= 12 {
            if x[1].abs() < 0.5 * a_min && e.sqrt() < 0.5 * a_min / scale[1] {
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
        (energy(it.x, it.v) / energy([0.0, a0], [0.0; 2])).ln() / (2.0 * done as f64 * dt)
    } else {
        0.0
    };
    Simulation {
        wind_speed: u,
        growth_rate,
        frequency: mode_frequency(s, dt, &history[0], &history[1]),
        left_domain,
        steps: done,
        unconverged_steps: unconverged,
    }
}
