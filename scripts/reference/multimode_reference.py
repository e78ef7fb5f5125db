"""Reference multimode p-k flutter solver in numpy (benches/multimode.rs runs it beside the
Rust solver): the same equations, written the plain way -- a full eigendecomposition per
p-k iteration, mass-weighted MAC tracking from still air, 1 m/s scan, bisection on the
damping's zero. Derivatives interpolated linearly (the IABSE tables are on a 0.1 grid).

Usage: python3 multimode_reference.py CASE.json -> prints U_cr, f_cr, mode, and timings.
"""
import json
import sys
import time

import numpy as np

NAMES = ["H1", "H2", "H3", "H4", "H5", "H6", "A1", "A2", "A3", "A4", "A5", "A6",
         "P1", "P2", "P3", "P4", "P5", "P6"]


def load(path):
    c = json.load(open(path))
    B, rho = c["section"]["width"], c["section"]["air_density"]
    d = c["derivatives"]
    vr = np.array(d["reduced_velocity"])
    cols = {k: np.array(d.get(k, np.zeros_like(vr))) for k in NAMES}
    x = np.array(c["modal"]["nodes"])
    modes = c["modal"]["modes"]
    n = len(modes)
    phi = np.zeros((3, n, len(x)))
    for i, m in enumerate(modes):
        for a, key in enumerate(["lateral", "vertical", "torsion"]):
            phi[a, i] = m.get(key, np.zeros_like(x))
    # Trapezoid integrals of shape products, I[a, b] is n x n.
    w = np.zeros_like(x)
    w[:-1] += 0.5 * np.diff(x)
    w[1:] += 0.5 * np.diff(x)
    I = np.einsum("ain,bjn,n->abij", phi, phi, w)
    om = np.array([2 * np.pi * m["frequency"] for m in modes])
    zeta = np.array([m["damping_ratio"] for m in modes])
    mass = np.array([m["generalized_mass"] for m in modes])
    return dict(B=B, rho=rho, vr=vr, cols=cols, I=I, om=om, zeta=zeta, mass=mass, n=n,
                speeds=c["diagram"]["wind_speeds"])


def state(s, U, w):
    n, B = s["n"], s["B"]
    G = np.zeros((n, n), complex)
    if U > 0 and w > 0:
        v = 2 * np.pi * U / (w * B)
        d = {k: np.interp(v, s["vr"], s["cols"][k]) for k in NAMES}
        A = np.array([
            [d["P4"] + 1j * d["P1"], d["P6"] + 1j * d["P5"], B * (d["P3"] + 1j * d["P2"])],
            [d["H6"] + 1j * d["H5"], d["H4"] + 1j * d["H1"], B * (d["H3"] + 1j * d["H2"])],
            [B * (d["A6"] + 1j * d["A5"]), B * (d["A4"] + 1j * d["A1"]), B * B * (d["A3"] + 1j * d["A2"])],
        ])
        G = 0.5 * s["rho"] * B * B * w * w * np.einsum("ab,abij->ij", A, s["I"])
    K = np.diag(s["om"] ** 2 * s["mass"]) - G.real
    C = np.diag(2 * s["zeta"] * s["om"] * s["mass"]) - (G.imag / w if w > 0 else 0)
    Minv = 1 / s["mass"][:, None]
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv * K, -Minv * C]])


def mac(a, b, m):
    return abs(np.sum(a.conj() * b * m)) ** 2 / (np.sum(abs(a) ** 2 * m) * np.sum(abs(b) ** 2 * m))


def follow(s, U, lam, shape):
    w = lam.imag
    for _ in range(60):
        ev, vec = np.linalg.eig(state(s, U, w))
        best = None
        for k in np.where(ev.imag > 0)[0]:
            v = vec[: s["n"], k]
            m = mac(v, shape, s["mass"])
            if best is None or m > best[0]:
                best = (m, ev[k], v / np.linalg.norm(v))
        if best is None or best[0] < 0.8:
            return None
        done = abs(best[1].imag - w) <= 1e-10 * w
        w = best[1].imag
        lam, shape = best[1], best[2]
        if done:
            break
    return lam, shape


def advance(s, tracked, u0, u1):
    out = []
    for t in tracked:
        if t is None:
            out.append(None)
            continue
        u, step = u0, u1 - u0
        while u < u1 and t is not None:
            nxt = follow(s, min(u + step, u1), *t)
            if nxt is None and step > 1 / 64:
                step /= 2
                continue
            t, u = nxt, min(u + step, u1)
        out.append(t)
    return out


def still(s):
    return [(complex(-z * w, w * np.sqrt(1 - z * z)), np.eye(s["n"])[i].astype(complex))
            for i, (w, z) in enumerate(zip(s["om"], s["zeta"]))]


def zr(t):
    return -t[0].real / abs(t[0])


def flutter(s, u_max=200.0, tol=0.005):
    tr, u = still(s), 0.0
    while u < u_max:
        new = advance(s, tr, u, u + 1)
        for i, (a, b) in enumerate(zip(tr, new)):
            if a is not None and b is not None and zr(a) >= 0 > zr(b):
                lo, hi, at = u, u + 1, a
                while hi - lo > tol:
                    mid = 0.5 * (lo + hi)
                    t = advance(s, [at], lo, mid)[0]
                    if zr(t) >= 0:
                        lo, at = mid, t
                    else:
                        hi = mid
                return 0.5 * (lo + hi), at[0].imag / (2 * np.pi), i
        tr, u = new, u + 1
    return None


def diagram(s, speeds):
    tr, u, out = still(s), 0.0, []
    for target in speeds:
        while u < target:
            nxt = min(u + 1, target)
            tr, u = advance(s, tr, u, nxt), nxt
        out.append([(t[0].imag / (2 * np.pi), zr(t)) if t else None for t in tr])
    return out


if __name__ == "__main__":
    s = load(sys.argv[1])
    t = time.perf_counter()
    u, f, mode = flutter(s)
    t_flutter = time.perf_counter() - t
    t = time.perf_counter()
    diagram(s, list(range(1, 61)))
    t_diagram = time.perf_counter() - t
    print(json.dumps(dict(critical_wind_speed=u, flutter_frequency=f, critical_mode=mode,
                          flutter_seconds=t_flutter, diagram_60_seconds=t_diagram)))
