//! A non-linear reference section: the flat plate in the time domain with Wagner's
//! function in Jones' two-lag approximation (as [`super::wagner`]), whose circulatory
//! input, the 3/4-chord downwash Q = h' + U a + (B/4) a', first passes a saturation
//! Q_s = U a_s tanh(Q / (U a_s)). With a_s -> infinity it is the linear plate (Theodorsen
//! within Jones' accuracy, ~2 %); with a finite a_s the circulatory forces saturate with
//! the effective angle, so flutter grows into a limit cycle.
//!
//! Lag form (b = B/2, beta_i = beta_s,i U / b): x_i' = Q_s - beta_i x_i and
//! Q_eff = (1 - A_1 - A_2) Q_s + sum A_i beta_i x_i, which equals Jones' Duhamel integral
//! from rest (x = 0 is a section at rest before t = 0, Q_eff(0) = Q_s(0) / 2). Forces
//! (Scanlan: lift down, moment nose-up):
//! lift = -pi rho b^2 (h'' + U a') - 2 pi rho U b Q_eff,
//! moment = -pi rho b^2 (U b / 2 a' + b^2 / 8 a'') + pi rho U b^2 Q_eff.

mod records;

pub use records::NonlinearPlateRecords;

use super::records::Section;
use crate::dynamics::structure::Modal;
use std::f64::consts::PI;

const A: [f64; 2] = [0.165, 0.335];
/// Jones' exponents per semichord of travel.
const BETA_S: [f64; 2] = [0.0455, 0.3];

/// The section: its geometry and air, and the saturation angle a_s (rad; `None`: linear).
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearPlate {
    /// B and rho.
    pub section: Section,
    /// a_s (rad), or none for the linear plate.
    pub saturation: Option<f64>,
}

/// One motion sample: displacement, velocity, acceleration of heave (m) and pitch (rad).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Kinematics {
    /// h, h', h''.
    pub heave: [f64; 3],
    /// a, a', a''.
    pub pitch: [f64; 3],
}

/// A free response of the section on its 2-DOF structure.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeResponse {
    /// Time (s) of each sample.
    pub time: Vec<f64>,
    /// h (m).
    pub heave: Vec<f64>,
    /// a (rad).
    pub pitch: Vec<f64>,
    /// Lift (N/m).
    pub lift: Vec<f64>,
    /// Moment (N m/m).
    pub moment: Vec<f64>,
}

impl NonlinearPlate {
    fn b(&self) -> f64 {
        self.section.width / 2.0
    }

    pub(crate) fn beta(&self, u: f64) -> [f64; 2] {
        BETA_S.map(|s| s * u / self.b())
    }

    /// The saturated circulatory input.
    fn saturated(&self, u: f64, q: f64) -> f64 {
        match self.saturation {
            Some(a_s) => u * a_s * (q / (u * a_s)).tanh(),
            None => q,
        }
    }

    fn downwash(&self, u: f64, k: &Kinematics) -> f64 {
        k.heave[1] + u * k.pitch[0] + 0.5 * self.b() * k.pitch[1]
    }

    /// The lag states' rates for the motion `k`.
    fn lag_rates(&self, u: f64, k: &Kinematics, x: [f64; 2]) -> [f64; 2] {
        let qs = self.saturated(u, self.downwash(u, k));
        let beta = self.beta(u);
        [qs - beta[0] * x[0], qs - beta[1] * x[1]]
    }

    fn effective(&self, u: f64, k: &Kinematics, x: [f64; 2]) -> f64 {
        let qs = self.saturated(u, self.downwash(u, k));
        let beta = self.beta(u);
        (1.0 - A[0] - A[1]) * qs + A[0] * beta[0] * x[0] + A[1] * beta[1] * x[1]
    }

    /// Lift (N/m, down) and moment (N m/m, nose-up) for the motion and lag states.
    pub fn forces(&self, u: f64, k: &Kinematics, x: [f64; 2]) -> (f64, f64) {
        let (rho, b) = (self.section.air_density, self.b());
        let pi = PI;
        let q = self.effective(u, k, x);
        let lift = -pi * rho * b * b * (k.heave[2] + u * k.pitch[1]) - 2.0 * pi * rho * u * b * q;
        let moment = -pi * rho * b * b * (u * b / 2.0 * k.pitch[1] + b * b / 8.0 * k.pitch[2])
            + pi * rho * u * b * b * q;
        (lift, moment)
    }

    /// Lag states after a prescribed motion from rest: `motion(t)` integrated by RK4 at
    /// steps of at most `dt`, from 0 to `t_end`.
    pub fn lags_after(
        &self,
        u: f64,
        motion: impl Fn(f64) -> Kinematics,
        t_end: f64,
        dt: f64,
    ) -> [f64; 2] {
        let n = (t_end / dt).ceil().max(1.0) as usize;
        let h = t_end / n as f64;
        let mut x = [0.0; 2];
        for i in 0..n {
            let t = i as f64 * h;
            x = rk4(t, x, h, |t, x| self.lag_rates(u, &motion(t), x));
        }
        x
    }

    /// Advances the lag states by `h` along a prescribed motion.
    pub fn advance_lags(
        &self,
        u: f64,
        motion: impl Fn(f64) -> Kinematics,
        t: f64,
        x: [f64; 2],
        h: f64,
    ) -> [f64; 2] {
        rk4(t, x, h, |t, x| self.lag_rates(u, &motion(t), x))
    }

    /// The rates of the coupled state [h, a, h', a', x_1, x_2] on the structure `s`
    /// (the air's added mass moved to the left-hand side).
    fn coupled_rates(&self, s: &Modal, u: f64, y: [f64; 6]) -> [f64; 6] {
        let (rho, b) = (self.section.air_density, self.b());
        let pi = PI;
        let k = Kinematics {
            heave: [y[0], y[2], 0.0],
            pitch: [y[1], y[3], 0.0],
        };
        let x = [y[4], y[5]];
        let q = self.effective(u, &k, x);
        let mh = s.mass + pi * rho * b * b;
        let ma = s.inertia + pi * rho * b.powi(4) / 8.0;
        let hdd = (-2.0 * s.mass * s.zeta_h * s.omega_h * y[2]
            - s.mass * s.omega_h * s.omega_h * y[0]
            - pi * rho * b * b * u * y[3]
            - 2.0 * pi * rho * u * b * q)
            / mh;
        let add = (-2.0 * s.inertia * s.zeta_a * s.omega_a * y[3]
            - s.inertia * s.omega_a * s.omega_a * y[1]
            - pi * rho * b.powi(3) * u / 2.0 * y[3]
            + pi * rho * u * b * b * q)
            / ma;
        let r = self.lag_rates(u, &k, x);
        [y[2], y[3], hdd, add, r[0], r[1]]
    }

    /// The section's own coupled 2-DOF response at wind speed `u` from the displacements
    /// `initial` [h, a] at rest (RK4, step `dt`), every `every`-th step kept.
    pub fn respond(
        &self,
        s: &Modal,
        u: f64,
        initial: [f64; 2],
        duration: f64,
        dt: f64,
        every: usize,
    ) -> FreeResponse {
        let steps = (duration / dt).ceil() as usize;
        let every = every.max(1);
        let mut y = [initial[0], initial[1], 0.0, 0.0, 0.0, 0.0];
        let mut out = FreeResponse {
            time: Vec::with_capacity(steps / every + 1),
            heave: Vec::new(),
            pitch: Vec::new(),
            lift: Vec::new(),
            moment: Vec::new(),
        };
        for n in 0..=steps {
            if n % every == 0 {
                let r = self.coupled_rates(s, u, y);
                let k = Kinematics {
                    heave: [y[0], y[2], r[2]],
                    pitch: [y[1], y[3], r[3]],
                };
                let (l, m) = self.forces(u, &k, [y[4], y[5]]);
                out.time.push(n as f64 * dt);
                out.heave.push(y[0]);
                out.pitch.push(y[1]);
                out.lift.push(l);
                out.moment.push(m);
            }
            if n < steps {
                y = rk4(n as f64 * dt, y, dt, |_, y| self.coupled_rates(s, u, y));
            }
        }
        out
    }

    /// Largest real part (1/s) of the linearised coupled system's eigenvalues at `u`:
    /// positive above the linear flutter onset. The system is linear at the origin, so
    /// its matrix is the rates of the unit states.
    pub fn linear_growth_rate(&self, s: &Modal, u: f64) -> f64 {
        let linear = Self {
            saturation: None,
            ..self.clone()
        };
        let m = faer::Mat::<f64>::from_fn(6, 6, |i, j| {
            let mut e = [0.0; 6];
            e[j] = 1.0;
            linear.coupled_rates(s, u, e)[i]
        });
        let eig = m
            .eigenvalues()
            .expect("a 6 x 6 eigenvalue problem converges");
        eig.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
    }

    /// The linear flutter onset (m/s) in `[lo, hi]` by bisection on the growth rate, to
    /// `tol`; none when the bracket does not change sign.
    pub fn linear_onset(&self, s: &Modal, lo: f64, hi: f64, tol: f64) -> Option<f64> {
        let g = |u: f64| self.linear_growth_rate(s, u);
        let (mut a, mut b) = (lo, hi);
        if g(a) >= 0.0 || g(b) <= 0.0 {
            return None;
        }
        while b - a > tol {
            let c = 0.5 * (a + b);
            if g(c) > 0.0 { b = c } else { a = c }
        }
        Some(0.5 * (a + b))
    }
}

/// One classical Runge-Kutta step of y' = f(t, y).
fn rk4<const N: usize>(
    t: f64,
    y: [f64; N],
    h: f64,
    f: impl Fn(f64, [f64; N]) -> [f64; N],
) -> [f64; N] {
    let add = |y: [f64; N], k: [f64; N], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
    let k1 = f(t, y);
    let k2 = f(t + h / 2.0, add(y, k1, h / 2.0));
    let k3 = f(t + h / 2.0, add(y, k2, h / 2.0));
    let k4 = f(t + h, add(y, k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}
