#!/usr/bin/env python3
"""numpy reference of ONE time-domain flutter simulation, the scheme of the Rust solver.

2-DOF section (heave h, pitch a), Newmark average acceleration, ELM forces iterated to a
fixed point within each step (plain fixed-point iteration, as a user of the paper's
method would write it), 40 heave periods, 100 steps per pitch period, starting from half
the largest trained pitch amplitude.

Usage: flutter_reference.py DATA_DIR --wind-speed U
Reads DATA_DIR/model_{heave,pitch}_{w,b,beta,xs,ys}.npy (written by the Rust bench) and
DATA_DIR/structure.json; prints one JSON line {"seconds", "steps", "evaluations",
"growth_rate"}.
"""
import argparse
import json
import time

import numpy as np


class Elm:
    def __init__(self, d, motion):
        self.w = np.load(f"{d}/model_{motion}_w.npy")        # 3 x n
        self.b = np.load(f"{d}/model_{motion}_b.npy").ravel()
        self.beta = np.load(f"{d}/model_{motion}_beta.npy")  # n x 2
        xs = np.load(f"{d}/model_{motion}_xs.npy")           # 2 x 3: mean, scale
        ys = np.load(f"{d}/model_{motion}_ys.npy")           # 2 x 2
        self.xm, self.xsd, self.ym, self.ysd = xs[0], xs[1], ys[0], ys[1]

    def __call__(self, f):
        z = ((f - self.xm) / self.xsd) @ self.w + self.b
        h = 1.0 / (1.0 + np.exp(-z))
        return (h @ self.beta) * self.ysd + self.ym


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("data")
    ap.add_argument("--wind-speed", type=float, required=True)
    a = ap.parse_args()
    st = json.load(open(f"{a.data}/structure.json"))
    heave, pitch = Elm(a.data, "heave"), Elm(a.data, "pitch")
    B, rho, U = st["width"], st["air_density"], a.wind_speed
    q = 0.5 * rho * U * U
    wh, wa = 2 * np.pi * st["heave_frequency"], 2 * np.pi * st["pitch_frequency"]
    m, I, z = st["mass"], st["inertia"], st["damping_ratio"]
    M = np.array([m, I])
    C = np.array([2 * m * z * wh, 2 * I * z * wa])
    K = np.array([m * wh * wh, I * wa * wa])
    dt = 2 * np.pi / wa / 100.0
    steps = int(np.ceil(40 * 2 * np.pi / wh / dt))
    eff = M + C * dt / 2 + K * dt * dt / 4

    def forces(x, v, acc):
        fh = np.array([x[0] / B, v[0] / U, acc[0] * B / U ** 2])
        fa = np.array([x[1], v[1] * B / U, acc[1] * B * B / U ** 2])
        c = heave(fh) + pitch(fa)
        return c

    c0 = forces(np.zeros(2), np.zeros(2), np.zeros(2))
    scale_l, scale_m = q * B, q * B * B

    def loads(x, v, acc):
        c = forces(x, v, acc) - c0
        return np.array([c[0] * scale_l, c[1] * scale_m])

    x = np.array([0.0, st["initial_pitch"]])
    v = np.zeros(2)
    acc = (loads(x, v, np.zeros(2)) - K * x) / M
    ref = np.array([wh * wh * st["heave_amplitude_max"], wa * wa * st["pitch_amplitude_max"]])
    evals, peaks_t, peaks_e = 0, [], []
    e_prev2 = e_prev = np.nan
    t0 = time.perf_counter()
    for n in range(1, steps + 1):
        up = x + dt * v + dt * dt / 4 * acc
        vp = v + dt / 2 * acc
        an = acc.copy()
        for _ in range(30):
            evals += 1
            un, vn = up + dt * dt / 4 * an, vp + dt / 2 * an
            new = (loads(un, vn, an) - C * vp - K * up) / eff
            done = np.max(np.abs(new - an) / (np.abs(new) + ref)) <= 1e-6
            an = new
            if done:
                break
        x, v, acc = up + dt * dt / 4 * an, vp + dt / 2 * an, an
        e = (x[0] / st["heave_amplitude_max"]) ** 2 + (x[1] / st["pitch_amplitude_max"]) ** 2
        if e_prev > e_prev2 and e_prev >= e:
            peaks_t.append((n - 1) * dt)
            peaks_e.append(np.log(e_prev))
        e_prev2, e_prev = e_prev, e
    secs = time.perf_counter() - t0
    k = len(peaks_t) // 4
    rate = 0.5 * np.polyfit(peaks_t[k:], peaks_e[k:], 1)[0] if len(peaks_t) > 8 else float("nan")
    print(json.dumps({"seconds": secs, "steps": steps, "evaluations": evals, "growth_rate": rate}))


if __name__ == "__main__":
    main()
