//! The Newmark integrator of the 2-DOF section under a section model's forces, one step
//! at a time (the time domain's flutter runs, [`super::time_domain::simulate`], and the
//! response histories, [`super::response`]).
//!
//! Newmark average acceleration (gamma = 1/2, beta = 1/4: unconditionally stable, no
//! numerical damping, which matters when the answer is a damping sign). The aerodynamic
//! forces depend on the current acceleration, so within each step they are iterated to a
//! fixed point: the structural part is solved implicitly,
//! (m + c dt/2 + k dt^2/4) a_{n+1} = F(u_{n+1}, v_{n+1}, a_{n+1}) - c v* - k u*,
//! with the predictors u*, v*, and F re-evaluated until a_{n+1} stops changing (a
//! Newton-type iteration with a Broyden-updated 2 x 2 Jacobian, [`Integrator::step`]). The
//! air's added mass is a few percent of a deck's, so it contracts fast.
//!
//! Forces are the model's self-excited forces: its output at zero motion (a static
//! offset, e.g. a model's bias) is subtracted.

use super::start::Start;
use super::structure::Modal;
use super::time_domain::SimulationOptions;
use crate::aero::memory::{Lags, MAX_POLES, MAX_WIDTH};
use crate::aero::model::SectionModel;
use crate::aero::records::Motion;
use crate::elm::Scratch;

/// The self-excited forces of a section model at one wind speed, read at each motion's
/// gain ([`Start::gains`]), and the lag states of its inputs ([`crate::aero::memory`]) at
/// the last committed step.
struct Aero<'m> {
    model: &'m SectionModel,
    b: f64,
    u: f64,
    /// Reduced time per step, U dt / B.
    ds: f64,
    lift_scale: f64,
    moment_scale: f64,
    offset: [f64; 2],
    /// Per motion, the factor its inputs are read at (a superposed model's only).
    gains: [f64; 2],
    scratch: Scratch,
    /// Per motion, the non-dimensional state and its lag states at the committed step.
    committed: [([f64; 3], Lags); 2],
}

impl<'m> Aero<'m> {
    /// At the state `h`, `a` (m, rad and their rates) whose lag states are in the steady
    /// state of a harmonic motion at reduced frequency `kk` (0: held there at rest), each
    /// motion read at its gain.
    fn new(
        model: &'m SectionModel,
        (u, dt, kk): (f64, f64, f64),
        [h, a]: [[f64; 3]; 2],
        gains: [f64; 2],
    ) -> Self {
        let b = model.section.width;
        let mut aero = Self {
            model,
            b,
            u,
            ds: u * dt / b,
            lift_scale: model.section.lift_scale(u),
            moment_scale: model.section.moment_scale(u),
            offset: [0.0; 2],
            gains,
            scratch: Scratch::default(),
            committed: [([0.0; 3], [0.0; 2 * MAX_POLES]); 2],
        };
        let rest = [[0.0; MAX_WIDTH]; 2];
        aero.offset = aero.coefficients(&rest);
        aero.commit_steady(h, a, kk);
        aero
    }

    /// (C_L, C_M) of the inputs `x` of heave and pitch, each motion's network read at
    /// its gain g as C(g x) / g.
    fn coefficients(&mut self, x: &[[f64; MAX_WIDTH]; 2]) -> [f64; 2] {
        let w = self.model.memory.width();
        let (h, a) = (&x[0][..w], &x[1][..w]);
        let (l, m) = (self.model).coefficients_at_gains((h, a), self.gains, &mut self.scratch);
        [l, m]
    }

    /// The non-dimensional states of `h`, `a`.
    fn states(&self, h: [f64; 3], a: [f64; 3]) -> [[f64; 3]; 2] {
        let (b, u) = (self.b, self.u);
        [
            Motion::Heave.features(b, u, h[0], h[1], h[2]),
            Motion::Pitch.features(b, u, a[0], a[1], a[2]),
        ]
    }

    /// Sets the committed state to `h`, `a` with its lag states in the steady state at
    /// `kk`.
    fn commit_steady(&mut self, h: [f64; 3], a: [f64; 3], kk: f64) {
        let memory = &self.model.memory;
        self.committed = self.states(h, a).map(|s| (s, memory.steady(&s, kk)));
    }

    /// The committed state and lag states advanced over a step to `h`, `a`.
    fn advanced(&self, h: [f64; 3], a: [f64; 3]) -> [([f64; 3], Lags); 2] {
        let memory = &self.model.memory;
        let states = self.states(h, a);
        [0, 1].map(|k| {
            let (prev, z) = &self.committed[k];
            (states[k], memory.advance(z, prev, &states[k], self.ds))
        })
    }

    /// Makes the end of a step to `h`, `a` the committed state.
    fn commit(&mut self, h: [f64; 3], a: [f64; 3]) {
        self.committed = self.advanced(h, a);
    }

    /// Lift (N/m) and moment (N m/m) of `at`'s states and lag states.
    fn forces_of(&mut self, at: &[([f64; 3], Lags); 2]) -> (f64, f64) {
        let memory = &self.model.memory;
        let mut x = [[0.0; MAX_WIDTH]; 2];
        for (row, (state, z)) in x.iter_mut().zip(at) {
            memory.inputs(state, z, row);
        }
        let c = self.coefficients(&x);
        (
            (c[0] - self.offset[0]) * self.lift_scale,
            (c[1] - self.offset[1]) * self.moment_scale,
        )
    }

    /// Lift and moment at the end of a step from the committed state to `h`, `a`.
    fn forces(&mut self, h: [f64; 3], a: [f64; 3]) -> (f64, f64) {
        let at = self.advanced(h, a);
        self.forces_of(&at)
    }
}
/// The Newmark integrator of the section under the model's forces, one step at a time:
/// the state (displacement, velocity, acceleration of heave and pitch) after each step.
pub struct Integrator<'m> {
    aero: Aero<'m>,
    dt: f64,
    /// Per DOF: mass, damping, stiffness.
    dofs: [(f64, f64, f64); 2],
    eff: [f64; 2],
    /// B = diag(eff) - dF/da_{n+1}, the Jacobian of a step's residual in its end
    /// acceleration (Broyden-updated, see [`Integrator::step`]).
    jacobian: [[f64; 2]; 2],
    /// B^-1.
    inverse: [[f64; 2]; 2],
    scale: [f64; 2],
    tolerance: f64,
    max_iterations: usize,
    /// Heave, pitch displacement.
    pub x: [f64; 2],
    /// Velocities.
    pub v: [f64; 2],
    /// Accelerations.
    pub a: [f64; 2],
    /// The accelerations one to four steps back, latest first (the first guess's
    /// extrapolation).
    a_prev: [[f64; 2]; 4],
    /// Per motion, the amplitude it is read at throughout ([`Start::track`]).
    track: [Option<f64>; 2],
    /// The circular frequency a tracked motion's amplitude is measured at: the mode's,
    /// else the structure's pitch frequency.
    track_omega: f64,
    /// Evaluations of the model's forces so far (the cost of a run: each is one pass
    /// through the model's networks).
    pub evaluations: usize,
}

impl<'m> Integrator<'m> {
    /// At `start` (its displacements, velocities and the gains each motion is read at;
    /// the trained amplitudes scale the iteration's tolerance).
    pub fn new(
        model: &'m SectionModel,
        s: &Modal,
        u: f64,
        dt: f64,
        start: &Start,
        opts: &SimulationOptions,
    ) -> Self {
        // A run in a mode starts in that harmonic motion: its acceleration -omega^2 x
        // (the first force evaluation's, before the equilibrium below sets it) and the
        // lag states' steady state; otherwise the section was held at its initial
        // displacement (omega 0: acceleration zero, lag states at the displacement).
        let omega = opts.mode.map_or(0.0, |m| m.omega);
        let kk = omega * model.section.width / u;
        let (x, v) = (start.displacement, start.velocity);
        let states = [0, 1].map(|i| [x[i], v[i], -omega * omega * x[i]]);
        let mut aero = Aero::new(model, (u, dt, kk), states, start.gains);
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
        let a = {
            let committed = aero.committed;
            let (l, m) = aero.forces_of(&committed);
            [
                (l - dofs[0].1 * v[0] - dofs[0].2 * x[0]) / dofs[0].0,
                (m - dofs[1].1 * v[1] - dofs[1].2 * x[1]) / dofs[1].0,
            ]
        };
        let scale = [s.omega_h * s.omega_h * hs, s.omega_a * s.omega_a * as_];
        // The initial Jacobian of the step map a_{n+1} -> F(u*, v*, a_{n+1}), by central
        // differences at the initial state. It removes the linear part of the aerodynamic
        // coupling from the iteration; the steps keep it current ([`Integrator::step`]).
        let up = [0, 1].map(|i| x[i] + dt * v[i] + dt * dt / 4.0 * a[i]);
        let vp = [0, 1].map(|i| v[i] + dt / 2.0 * a[i]);
        // The offset at rest and the initial acceleration, then two per column.
        let mut evaluations = 2;
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            evaluations += 2;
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
        let jacobian = [[eff[0] - j[0][0], -j[0][1]], [-j[1][0], eff[1] - j[1][1]]];
        // The air's added mass is a few percent of the structure's: B is near diag(eff).
        let inverse =
            self::inverse(&jacobian).unwrap_or([[1.0 / eff[0], 0.0], [0.0, 1.0 / eff[1]]]);
        Self {
            aero,
            dt,
            dofs,
            eff,
            jacobian,
            inverse,
            scale,
            tolerance: opts.tolerance,
            max_iterations: opts.max_iterations,
            x,
            v,
            a,
            a_prev: [a; 4],
            track: start.track,
            track_omega: if omega > 0.0 { omega } else { s.omega_a },
            evaluations,
        }
    }

    /// One step; false when the fixed point did not converge within the iterations.
    ///
    /// Each iteration moves the end acceleration by delta = -B^-1 r, r the step's residual
    /// and B the 2 x 2 Jacobian of r (see [`Integrator::new`]), kept current by Broyden's
    /// update from every pair of iterates: with the Jacobian frozen at the initial state a
    /// step near onset took 2.9-3.1 evaluations on the non-linear plate, and a decaying
    /// run's growth rate stopped 5e-4 (relative) short of the fixed point's. The
    /// step stops when a correction is below the tolerance, or, from the second
    /// iteration, when the error left after it, estimated as theta / (1 - theta) |delta|
    /// with theta the ratio of the last two corrections, is (the usual stopping rule of
    /// Newton-type iterations in implicit integrators, e.g. Hairer & Wanner, IV.8): two
    /// evaluations per step where the previous rule took three or four, and growth rates
    /// nearer the fixed point's (BENCHMARKS.md, "Response iteration"). With the quartic
    /// first guess most steps stop on the first correction, which is already below the
    /// tolerance; Broyden's update then waits for a step that iterates.
    pub fn step(&mut self) -> bool {
        let (x, v, a, dt) = (self.x, self.v, self.a, self.dt);
        let up = [0, 1].map(|i| x[i] + dt * v[i] + dt * dt / 4.0 * a[i]);
        let vp = [0, 1].map(|i| v[i] + dt / 2.0 * a[i]);
        // The first guess: the acceleration extrapolated by the quartic through the last
        // five steps (fourth differences zero). A linear guess is off by about (omega
        // dt)^2 of the motion, 1e-4-1e-3 of the accelerations' scale at dt = T_a / 100,
        // so every step of a cycling motion took a second evaluation; each order gains
        // about a decade, and the quartic's first correction, 1e-7-1e-6, is below the
        // default tolerance, so most steps stop after one (BENCHMARKS.md, "The step's
        // first guess"). The stopping rule is the same for every guess, so a worse one
        // (a coarse dt, the first steps, whose history is the start's acceleration)
        // costs evaluations, not accuracy.
        let p = self.a_prev;
        let mut an =
            [0, 1].map(|i| 5.0 * a[i] - 10.0 * p[0][i] + 10.0 * p[1][i] - 5.0 * p[2][i] + p[3][i]);
        let mut converged = false;
        // The previous iterate, its residual and its correction's size.
        let mut last: Option<([f64; 2], [f64; 2], f64)> = None;
        for _ in 0..self.max_iterations {
            let f = step_forces(&mut self.aero, dt, up, vp, an);
            self.evaluations += 1;
            let r = [0, 1].map(|i| {
                self.eff[i] * an[i] + self.dofs[i].1 * vp[i] + self.dofs[i].2 * up[i] - f[i]
            });
            if let Some((ap, rp, _)) = last {
                self.broyden([an[0] - ap[0], an[1] - ap[1]], [r[0] - rp[0], r[1] - rp[1]]);
            }
            let b = &self.inverse;
            let delta = [0, 1].map(|i| b[i][0] * r[0] + b[i][1] * r[1]);
            let change = self.relative(delta, an);
            let left = last.map_or(f64::INFINITY, |(_, _, previous)| {
                let theta = change / previous;
                if theta < 1.0 {
                    theta / (1.0 - theta) * change
                } else {
                    f64::INFINITY
                }
            });
            last = Some((an, r, change));
            an = [0, 1].map(|i| an[i] - delta[i]);
            if change <= self.tolerance || left <= self.tolerance {
                converged = true;
                break;
            }
        }
        self.a_prev = [a, p[0], p[1], p[2]];
        self.x = [0, 1].map(|i| up[i] + dt * dt / 4.0 * an[i]);
        self.v = [0, 1].map(|i| vp[i] + dt / 2.0 * an[i]);
        self.a = an;
        let state = |i: usize| [self.x[i], self.v[i], self.a[i]];
        self.aero.commit(state(0), state(1));
        // A tracked motion's amplitude is its phase-plane radius at the run's frequency.
        for (k, at) in self.track.into_iter().enumerate() {
            let Some(at) = at else { continue };
            let amplitude = self.x[k].hypot(self.v[k] / self.track_omega);
            if amplitude > 0.0 {
                self.aero.gains[k] = at / amplitude;
            }
        }
        converged
    }

    /// The largest component of `d` relative to |a| + the DOF's acceleration scale.
    fn relative(&self, d: [f64; 2], a: [f64; 2]) -> f64 {
        (0..2)
            .map(|i| d[i].abs() / (a[i].abs() + self.scale[i]))
            .fold(0.0, f64::max)
    }

    /// Broyden's ("good") rank-one update of the residual's Jacobian B from a step `s`
    /// between iterates and the change `y` of the residual, B += (y - B s) s^T / s^T s,
    /// and of its inverse. Steps below 1e-10 of the accelerations' scale are skipped:
    /// their residual change is mostly rounding.
    fn broyden(&mut self, s: [f64; 2], y: [f64; 2]) {
        let ss = s[0] * s[0] + s[1] * s[1];
        if self.relative(s, self.a) <= 1e-10 || ss == 0.0 {
            return;
        }
        let b = &mut self.jacobian;
        let bs = [0, 1].map(|i| b[i][0] * s[0] + b[i][1] * s[1]);
        for (i, row) in b.iter_mut().enumerate() {
            for (k, bik) in row.iter_mut().enumerate() {
                *bik += (y[i] - bs[i]) * s[k] / ss;
            }
        }
        if let Some(inv) = inverse(b) {
            self.inverse = inv;
        }
    }

    /// Lift (N/m) and moment (N m/m) at the current state: the forces the last step
    /// balanced, m a + c v + k x per DOF (Newmark's equation of motion at the end of the
    /// step, which holds to the iteration's tolerance), so reading them costs no
    /// evaluation of the model. (Evaluating the model again at the state was a quarter of
    /// a response's cost with every step kept; the two agree to the tolerance, 4e-6 of the
    /// largest force on the bundled model, `tests/it/flutter_bundled.rs`.)
    pub fn forces(&self) -> (f64, f64) {
        let f = |i: usize| {
            let (m, c, k) = self.dofs[i];
            m * self.a[i] + c * self.v[i] + k * self.x[i]
        };
        (f(0), f(1))
    }
}

/// The inverse of a 2 x 2 matrix, none when it is singular.
fn inverse(m: &[[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    (det != 0.0 && det.is_finite()).then(|| {
        [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ]
    })
}

/// The forces at the end of a step whose predictors are `up`, `vp`, for the end
/// acceleration `an`.
fn step_forces(aero: &mut Aero<'_>, dt: f64, up: [f64; 2], vp: [f64; 2], an: [f64; 2]) -> [f64; 2] {
    let un = [0, 1].map(|i| up[i] + dt * dt / 4.0 * an[i]);
    let vn = [0, 1].map(|i| vp[i] + dt / 2.0 * an[i]);
    let (l, m) = aero.forces([un[0], vn[0], an[0]], [un[1], vn[1], an[1]]);
    [l, m]
}
