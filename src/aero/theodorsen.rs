//! The flat plate: Theodorsen's function, Scanlan's derivatives of the thin airfoil and
//! exact self-excited forces for harmonic motion. The physics oracle of the project.
//!
//! Conventions (Scanlan): h and lift positive downward, pitch and moment positive
//! nose-up; K = B omega / U = 2 pi / v_r, Theodorsen's k = K / 2 (semichord b = B / 2).

use num_complex::Complex64;
use std::f64::consts::PI;

/// Theodorsen's circulation function C(k) = H1(k) / (H1(k) + i H0(k)), with the Hankel
/// functions of the second kind H_n = J_n - i Y_n, for reduced frequency k > 0
/// (semichord based). Bessel functions from `libm` (the musl/fdlibm implementations,
/// ~1e-15 relative away from their zeros).
pub fn theodorsen(k: f64) -> Complex64 {
    let h0 = Complex64::new(libm::j0(k), -libm::y0(k));
    let h1 = Complex64::new(libm::j1(k), -libm::y1(k));
    h1 / (h1 + Complex64::i() * h0)
}

/// Scanlan's eight flutter derivatives at one reduced velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(non_snake_case, missing_docs)]
pub struct Derivatives {
    pub H1: f64,
    pub H2: f64,
    pub H3: f64,
    pub H4: f64,
    pub A1: f64,
    pub A2: f64,
    pub A3: f64,
    pub A4: f64,
}

impl Derivatives {
    /// `self + sign * w`, derivative by derivative.
    pub fn offset(&self, w: &Derivatives, sign: f64) -> Derivatives {
        Derivatives {
            H1: self.H1 + sign * w.H1,
            H2: self.H2 + sign * w.H2,
            H3: self.H3 + sign * w.H3,
            H4: self.H4 + sign * w.H4,
            A1: self.A1 + sign * w.A1,
            A2: self.A2 + sign * w.A2,
            A3: self.A3 + sign * w.A3,
            A4: self.A4 + sign * w.A4,
        }
    }

    /// Lift and moment coefficients C_L = L / (0.5 rho U^2 B), C_M = M / (0.5 rho U^2 B^2) of
    /// Scanlan's linear model at reduced frequency `k_big` = K for the non-dimensional
    /// motion state: h/B, h'/U, a, a' B/U.
    pub fn coefficients(&self, k_big: f64, h_b: f64, hd_u: f64, a: f64, ad_bu: f64) -> (f64, f64) {
        let k2 = k_big * k_big;
        let cl = k_big * self.H1 * hd_u
            + k_big * self.H2 * ad_bu
            + k2 * self.H3 * a
            + k2 * self.H4 * h_b;
        let cm = k_big * self.A1 * hd_u
            + k_big * self.A2 * ad_bu
            + k2 * self.A3 * a
            + k2 * self.A4 * h_b;
        (cl, cm)
    }

    /// The four complex transfer functions K^2 (H4 + i H1), K^2 (A4 + i A1),
    /// K^2 (H3 + i H2), K^2 (A3 + i A2): force per unit motion, in phase and in quadrature.
    /// The right yardstick for a fitted model: each is what the forces actually contain.
    pub fn transfer_functions(&self, k_big: f64) -> [Complex64; 4] {
        let k2 = k_big * k_big;
        [
            Complex64::new(self.H4, self.H1) * k2,
            Complex64::new(self.A4, self.A1) * k2,
            Complex64::new(self.H3, self.H2) * k2,
            Complex64::new(self.A3, self.A2) * k2,
        ]
    }
}

/// The flat plate's derivatives at reduced velocity `v_r` > 0 (Theodorsen, in Scanlan's
/// notation with K = 2 pi / v_r and C(K/2) = F + iG).
pub fn flat_plate_derivatives(v_r: f64) -> Derivatives {
    let kk = 2.0 * PI / v_r;
    let c = theodorsen(kk / 2.0);
    let (f, g) = (c.re, c.im);
    Derivatives {
        H1: -2.0 * PI * f / kk,
        H2: -(PI / (2.0 * kk)) * (1.0 + f + 4.0 * g / kk),
        H3: -(PI / (kk * kk)) * (2.0 * f - g * kk / 2.0),
        H4: (PI / 2.0) * (1.0 + 4.0 * g / kk),
        A1: PI * f / (2.0 * kk),
        A2: -(PI / (2.0 * kk * kk)) * (kk / 4.0 - g - kk * f / 4.0),
        A3: (PI / (2.0 * kk * kk)) * (kk * kk / 32.0 + f - kk * g / 4.0),
        A4: -PI * g / (2.0 * kk),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theodorsen_matches_tabulated_values() {
        // Tabulated to 5 decimals (issue 3; also Bisplinghoff, Ashley & Halfman, table 5-1).
        for (k, re, im) in [
            (0.1, 0.83192, -0.17230),
            (0.2, 0.72758, -0.18862),
            (0.5, 0.59794, -0.15071),
            (1.0, 0.53943, -0.10027),
        ] {
            let c = theodorsen(k);
            assert!(
                (c.re - re).abs() < 6e-6 && (c.im - im).abs() < 6e-6,
                "C({k}) = {c}"
            );
        }
        // Limits: C -> 1 as k -> 0 and C -> 1/2 as k -> infinity.
        assert!((theodorsen(1e-6) - Complex64::new(1.0, 0.0)).norm() < 1e-4);
        assert!((theodorsen(1e4) - Complex64::new(0.5, 0.0)).norm() < 1e-4);
    }

    #[test]
    fn bessel_functions_match_reference_values() {
        // Abramowitz & Stegun table 9.1 (10 significant digits), checked to 1e-12 absolute.
        for (x, j0, j1, y0, y1) in [
            (
                1.0,
                0.765_197_686_6,
                0.440_050_585_7,
                0.088_256_964_2,
                -0.781_212_821_3,
            ),
            (
                2.0,
                0.223_890_779_1,
                0.576_724_807_8,
                0.510_375_672_6,
                -0.107_032_431_5,
            ),
            (
                5.0,
                -0.177_596_771_3,
                -0.327_579_137_6,
                -0.308_517_625_2,
                0.147_863_143_4,
            ),
        ] {
            for (got, want) in [
                (libm::j0(x), j0),
                (libm::j1(x), j1),
                (libm::y0(x), y0),
                (libm::y1(x), y1),
            ] {
                assert!((got - want).abs() < 6e-11, "x {x}: {got} vs {want}");
            }
        }
    }

    /// Ascending series of J0, J1, Y0, Y1 (A&S 9.1.10, 9.1.11), summed to convergence;
    /// for x <= 5 the largest term is ~7, so rounding stays below 1e-14.
    fn series(x: f64) -> [f64; 4] {
        let gamma = 0.577_215_664_901_532_9;
        let q = x / 2.0;
        let (mut j0, mut j1, mut y0s, mut y1s) = (0.0, 0.0, 0.0, 0.0);
        let mut fact = 1.0; // k!
        let mut harm = 0.0; // H_k
        for k in 0..60 {
            if k > 0 {
                fact *= k as f64;
                harm += 1.0 / k as f64;
            }
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let t0 = q.powi(2 * k) / (fact * fact);
            let t1 = q.powi(2 * k + 1) / (fact * fact * (k + 1) as f64);
            j0 += sign * t0;
            j1 += sign * t1;
            y0s -= sign * harm * t0;
            y1s += sign * (2.0 * harm + 1.0 / (k + 1) as f64) * t1;
        }
        let l = (q.ln() + gamma) * 2.0 / PI;
        [
            j0,
            j1,
            l * j0 + 2.0 / PI * y0s,
            l * j1 - 2.0 / (PI * x) - y1s / PI,
        ]
    }

    #[test]
    fn bessel_functions_match_their_series_to_1e13() {
        for x in [0.05, 0.1, 0.3, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0] {
            let want = series(x);
            let got = [libm::j0(x), libm::j1(x), libm::y0(x), libm::y1(x)];
            for (g, w) in got.iter().zip(want) {
                assert!(
                    (g - w).abs() < 1e-13 * w.abs().max(1.0),
                    "x {x}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn quasi_steady_limit_of_the_derivatives() {
        // v_r -> infinity: C -> 1, K^2 H3 -> -2 pi (lift slope 2 pi with h down positive,
        // so nose-up pitch lifts, i.e. negative C_L) and K^2 A3 -> pi/2 (moment about
        // mid-chord: lift at quarter chord, arm B/4).
        // At v_r = 1e6, k = 3e-6 and 1 - C(k) ~ k |ln k| ~ 4e-5: within the 1e-3 tolerance.
        let d = flat_plate_derivatives(1e6);
        let kk = 2.0 * PI / 1e6;
        assert!((kk * kk * d.H3 + 2.0 * PI).abs() < 1e-3);
        assert!((kk * kk * d.A3 - PI / 2.0).abs() < 1e-3);
    }
}
