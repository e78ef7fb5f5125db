//! Time-domain flat-plate forces for arbitrary motion: Theodorsen's thin-airfoil
//! theory with Wagner's indicial function in Jones' two-term approximation,
//! the reference for non-harmonic motion.
//!
//! Jones (1940), NACA Report 681, with s = U t / b (semichords):
//! phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}; in tau = U t / B = s / 2:
//! phi(tau) = 1 - 0.165 e^{-0.091 tau} - 0.335 e^{-0.6 tau}.
//!
//! With b = B / 2, rotation about mid-chord, h down, a nose-up, and the 3/4-chord
//! downwash w = h' + U a + (b / 2) a':
//! lift (up)    = pi rho b^2 (h'' + U a') + 2 pi rho U b w_eff,
//! moment (nose-up) = -pi rho b^2 (U b / 2 a' + b^2 / 8 a'') + pi rho U b^2 w_eff,
//! w_eff(t) = integral phi(t - s) dw(s) (Duhamel, at rest before t = 0). Scanlan's lift is
//! positive downward, so `lift` below is minus the upward lift.
//! The lag states z_i of w_eff = w - 0.165 z_1 - 0.335 z_2 obey z_i' = w' - beta_i z_i and
//! are advanced exactly for piecewise-linear w.

use super::records::Section;

const A: [f64; 2] = [0.165, 0.335];
/// Exponents per semichord of travel.
const BETA_S: [f64; 2] = [0.0455, 0.3];

/// Lift (N/m, Scanlan: positive down) and moment (N m/m, nose-up) histories for the motion
/// h, h', h'' (m) and a, a', a'' (rad) sampled at dt, starting from rest.
#[allow(clippy::too_many_arguments)]
pub fn wagner_forces(
    section: &Section,
    u: f64,
    dt: f64,
    h: (&[f64], &[f64], &[f64]),
    a: (&[f64], &[f64], &[f64]),
) -> (Vec<f64>, Vec<f64>) {
    let (_, hd, hdd) = h;
    let (al, ad, add) = a;
    let n = hd.len();
    let rho = section.air_density;
    let b = section.width / 2.0;
    let pi = std::f64::consts::PI;
    let w: Vec<f64> = (0..n)
        .map(|i| hd[i] + u * al[i] + 0.5 * b * ad[i])
        .collect();
    let mut z = [0.0f64; 2];
    let beta = BETA_S.map(|s| s * u / b);
    let decay = beta.map(|bt| (-bt * dt).exp());
    let gain = beta.map(|bt| (1.0 - (-bt * dt).exp()) / bt);
    let (mut lift, mut moment) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        if i > 0 {
            let wdot = (w[i] - w[i - 1]) / dt;
            for k in 0..2 {
                z[k] = decay[k] * z[k] + gain[k] * wdot;
            }
        } else {
            // A jump from rest to w[0] at t = 0 enters both lags fully (phi(0) = 0.5).
            z = [w[0], w[0]];
        }
        let w_eff = w[i] - A[0] * z[0] - A[1] * z[1];
        let lift_up = pi * rho * b * b * (hdd[i] + u * ad[i]) + 2.0 * pi * rho * u * b * w_eff;
        let m = -pi * rho * b * b * (u * b / 2.0 * ad[i] + b * b / 8.0 * add[i])
            + pi * rho * u * b * b * w_eff;
        lift.push(-lift_up);
        moment.push(m);
    }
    (lift, moment)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::theodorsen::flat_plate_derivatives;
    use std::f64::consts::PI;

    /// After the start-up transient, harmonic motion gives Theodorsen's forces up to the
    /// accuracy of Jones' approximation (~1-2% in the circulatory part).
    #[test]
    fn harmonic_steady_state_matches_theodorsen() {
        let s = Section {
            width: 31.0,
            air_density: 1.2,
            description: None,
        };
        let u = 40.0;
        for v_r in [3.0, 8.0, 14.0] {
            let f = u / (v_r * s.width);
            let w = 2.0 * PI * f;
            let kk = w * s.width / u;
            let dt = 1.0 / (f * 200.0);
            let n = 200 * 40;
            let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
            let (h0, a0) = (0.5, 0.02);
            let hs: Vec<f64> = t.iter().map(|t| h0 * (w * t).sin()).collect();
            let hd: Vec<f64> = t.iter().map(|t| h0 * w * (w * t).cos()).collect();
            let hdd: Vec<f64> = hs.iter().map(|x| -w * w * x).collect();
            let al: Vec<f64> = t.iter().map(|t| a0 * (w * t + 1.0).sin()).collect();
            let ad: Vec<f64> = t.iter().map(|t| a0 * w * (w * t + 1.0).cos()).collect();
            let add: Vec<f64> = al.iter().map(|x| -w * w * x).collect();
            let (l, m) = wagner_forces(&s, u, dt, (&hs, &hd, &hdd), (&al, &ad, &add));
            let d = flat_plate_derivatives(v_r);
            let (mut el, mut em, mut nl, mut nm) = (0.0, 0.0, 0.0, 0.0);
            for i in n / 2..n {
                let (cl, cm) =
                    d.coefficients(kk, hs[i] / s.width, hd[i] / u, al[i], ad[i] * s.width / u);
                let (lt, mt) = (cl * s.lift_scale(u), cm * s.moment_scale(u));
                el += (l[i] - lt).powi(2);
                em += (m[i] - mt).powi(2);
                nl += lt * lt;
                nm += mt * mt;
            }
            let (rl, rm) = ((el / nl).sqrt(), (em / nm).sqrt());
            // Jones' approximation is within ~2% of |C(k)|-weighted Theodorsen forces.
            assert!(
                rl < 0.03 && rm < 0.03,
                "v_r {v_r}: lift {rl:.4}, moment {rm:.4}"
            );
        }
    }
}
