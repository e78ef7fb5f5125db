#!/usr/bin/env python3
"""numpy reference of the ELM fit, as a user of the paper's public reference code runs it.

Four separate component fits (C_Lh, C_Mh, C_La, C_Ma), each computing its own hidden
matrix H = sigmoid(X~ W + b) and solving for beta with either
  normal: solve(H^T H + lambda^2 I, H^T y)
  svd:    beta = V diag(s / (s^2 + lambda^2)) U^T y   (numpy.linalg.svd, thin)
X~ and y are z-scored. W and b are read from the same files the Rust bench wrote, so
predictions of the two implementations can be compared number for number.

Usage: elm_reference.py DATA_DIR --path normal|svd [--lam 1e-3]
Reads DATA_DIR/{heave,pitch}_{x,y,w,b}.npy, prints one JSON line:
  {"path", "seconds", "components": [{"name", "seconds", "fitted": [first 5 fitted values]}]}
"""
import argparse
import json
import time

import numpy as np


def sigmoid(z):
    return 0.5 * (1.0 + np.tanh(0.5 * z))  # overflow-free logistic


def zscore(a):
    mean, sd = a.mean(axis=0), a.std(axis=0)
    sd[sd <= 1e-12 * np.maximum(np.abs(mean), 1e-300)] = 1.0
    return (a - mean) / sd, mean, sd


def fit_component(x, y, w, b, lam, path):
    xs, _, _ = zscore(x)
    ys, ym, ysd = zscore(y.reshape(-1, 1))
    h = sigmoid(xs @ w + b)
    if path == "normal":
        g = h.T @ h
        g[np.diag_indices_from(g)] += lam * lam
        beta = np.linalg.solve(g, h.T @ ys)
    else:
        u, s, vt = np.linalg.svd(h, full_matrices=False)
        beta = vt.T @ ((s / (s * s + lam * lam))[:, None] * (u.T @ ys))
    fitted = (h[:5] @ beta).ravel() * ysd + ym
    return fitted


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("data")
    ap.add_argument("--path", choices=["normal", "svd"], required=True)
    ap.add_argument("--lam", type=float, default=1e-3)
    a = ap.parse_args()
    comps = []
    start = time.perf_counter()
    for motion in ["heave", "pitch"]:
        x = np.load(f"{a.data}/{motion}_x.npy")
        y = np.load(f"{a.data}/{motion}_y.npy")
        w = np.load(f"{a.data}/{motion}_w.npy")
        b = np.load(f"{a.data}/{motion}_b.npy")
        for j, target in enumerate(["cl", "cm"]):
            t0 = time.perf_counter()
            fitted = fit_component(x, y[:, j], w, b, a.lam, a.path)
            comps.append({"name": f"{target}_{motion[0]}", "seconds": time.perf_counter() - t0,
                          "fitted": fitted.tolist()})
    print(json.dumps({"path": a.path, "seconds": time.perf_counter() - start, "components": comps,
                      "numpy": np.__version__}))


if __name__ == "__main__":
    main()
