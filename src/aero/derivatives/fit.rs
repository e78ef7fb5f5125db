//! The least-squares fit of Scanlan's linear model to the forces of one harmonic
//! motion.

use crate::aero::memory::{MAX_WIDTH, Memory};
use crate::aero::records::Motion;
use faer::Mat;
use std::f64::consts::PI;

/// Samples of the synthetic harmonic motion: one cycle. Its inputs are periodic (the
/// lag states in their steady state, [`Memory::harmonic_inputs`]), so more cycles repeat
/// the same points and the same least-squares fit, to rounding; four did until
/// 2026-12-21, four times the work of every extraction.
const POINTS_PER_CYCLE: usize = 64;

/// Four derivatives of motion `m` at `v_r` from `forces` (C_L, C_M of the motion's
/// inputs: its non-dimensional state and, with `memory`, the lag states' steady state)
/// for harmonic motion of amplitude `amp` at wind speed `u`: (velocity, displacement)
/// coefficients of C_L, then of C_M, i.e. (H1, H4, A1, A4) for heave and (H2, H3, A2,
/// A3) for pitch; and the two fits' R^2.
pub(crate) fn harmonic_fit(
    forces: &mut dyn FnMut(&[f64]) -> (f64, f64),
    memory: &Memory,
    m: Motion,
    b: f64,
    u: f64,
    v_r: f64,
    amp: f64,
) -> ([f64; 4], [f64; 2]) {
    let kk = 2.0 * PI / v_r;
    let w = kk * u / b;
    let n = POINTS_PER_CYCLE;
    let dt = 2.0 * PI / (w * POINTS_PER_CYCLE as f64);
    let mut features = Vec::with_capacity(n);
    let (mut cl, mut cm) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut x = [0.0; MAX_WIDTH];
    let x = &mut x[..memory.width()];
    for i in 0..n {
        let (s, c) = (w * i as f64 * dt).sin_cos();
        let f = m.features(b, u, amp * s, amp * w * c, -amp * w * w * s);
        memory.harmonic_inputs(&f, kk, x);
        let (l, mo) = forces(x);
        features.push(f);
        cl.push(l);
        cm.push(mo);
    }
    scanlan_fit(&features, &cl, &cm, kk)
}

/// Least-squares fit of Scanlan's model to forces `cl`, `cm` at non-dimensional states
/// `features` (one motion) at K = `kk`: the four coefficients as in [`harmonic_fit`]
/// and the two R^2. The regressors are K x (velocity feature) and K^2 x (displacement
/// feature), with a constant that absorbs a static offset.
pub(crate) fn scanlan_fit(
    features: &[[f64; 3]],
    cl: &[f64],
    cm: &[f64],
    kk: f64,
) -> ([f64; 4], [f64; 2]) {
    let r_vel: Vec<f64> = features.iter().map(|f| kk * f[1]).collect();
    let r_disp: Vec<f64> = features.iter().map(|f| kk * kk * f[0]).collect();
    let (l1, l2, rl) = fit2(cl, &r_vel, &r_disp);
    let (m1, m2, rm) = fit2(cm, &r_vel, &r_disp);
    ([l1, l2, m1, m2], [rl, rm])
}

/// Least squares y ~ c0 + c1 r1 + c2 r2; returns (c1, c2, R^2). The constant absorbs a
/// static offset of the model, which is not part of the self-excited force.
fn fit2(y: &[f64], r1: &[f64], r2: &[f64]) -> (f64, f64, f64) {
    let n = y.len();
    let a = Mat::from_fn(n, 3, |i, j| [1.0, r1[i], r2[i]][j]);
    let b = Mat::from_fn(n, 1, |i, _| y[i]);
    let qr = a.qr();
    let x = faer::linalg::solvers::SolveLstsq::solve_lstsq(&qr, &b);
    let mean = y.iter().sum::<f64>() / n as f64;
    let sst: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let sse: f64 = (0..n)
        .map(|i| (y[i] - x[(0, 0)] - x[(1, 0)] * r1[i] - x[(2, 0)] * r2[i]).powi(2))
        .sum();
    let r2v = if sst > 0.0 { 1.0 - sse / sst } else { 0.0 };
    (x[(1, 0)], x[(2, 0)], r2v)
}
