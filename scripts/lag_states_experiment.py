"""Experiment (not the service's code): do lag-state inputs, a memory of the motion, fix
a memoryless ELM's small-amplitude derivatives and the linear flutter onset?

Why: the service's networks see a motion and its two derivatives at one instant. Near
zero motion a smooth network is nearly linear, C = J0 x + J1 x' + J2 x'', so a harmonic
motion's derivatives there are A2* = J1 / K, A3* = J0 / K^2 - J2 for every K: the
frequency dependence of real aerodynamics (Theodorsen's C(k), the plate's Wagner lags)
cannot be represented at small amplitude, and the linear onset (issue 12) and the
smallest-amplitude transfer-function errors (issue 11) come from that compromise.
Lag states z' = beta (x - z) in reduced time s = U t / B, of the motion and of its first
derivative, give the network the memory that frequency dependence needs.

Records come from a running aeroelm server (POST /reference/{nonlinear,flat}-plate/records);
the onset of a model's derivatives from its POST /flutter on a derivative table. The ELM
is the service's: sigmoid, W, b ~ N(0, 1), standardised inputs and targets, a Tikhonov-
filtered SVD, (N_n, lambda) by 5-fold CV over the inner reduced velocities. The lag
states of a record are its periodic steady state (the reference records are whole
cycles): an FFT.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy
    cargo run --release -- serve --addr 127.0.0.1:18090 --models /tmp/m &
    curl -s -X POST localhost:18090/reference/nonlinear-plate/records \
        -H 'content-type: application/json' -d '{"coupled_phases": []}' > /tmp/nl.json
    LAG=0 /tmp/venv/bin/python scripts/lag_states_experiment.py /tmp/nl.json
    LAG=1 BETAS=0.15,0.45 /tmp/venv/bin/python scripts/lag_states_experiment.py /tmp/nl.json

Env: FORM (superposed, the default, or coupled: then give records with coupled ones,
e.g. -d '{}'), LAG (1: lag inputs), BETAS (their poles, on K = B omega / U), NEURONS, LAMBDAS (the
selection grid), SEED, LCO_SPEEDS (comma-separated: the limit cycles there, a_s 6
reference 2.72 deg / 1.04 m at 79.95 m/s = 1.03 x 77.62 and 4.56 deg / 1.86 m at 83.83), REF (nonlinear-plate or flat-plate: where the held-out record and
the oracle derivatives come from), NOISE (on the training forces, a fraction of each
record's RMS), SATURATION_DEG, HELD_DEG (9), SMALL_DEG (0.5), SERVER.
Results: BENCHMARKS.md, "Lag-state inputs".
"""
import json
import os
import sys
import urllib.request

import numpy as np

SERVER = os.environ.get("SERVER", "http://127.0.0.1:18090")
B, RHO = 31.0, 1.2
BETAS = [float(b) for b in os.environ.get("BETAS", "0.091,0.6").split(",")]
NEURONS = [int(n) for n in os.environ.get("NEURONS", "200,500,1000").split(",")]
LAMBDAS = [float(x) for x in os.environ.get("LAMBDAS", "1e-4,1e-3,1e-2,1e-1,1").split(",")]
SEED = int(os.environ.get("SEED", "1"))
NOISE = float(os.environ.get("NOISE", "0"))


def post(path, body):
    req = urllib.request.Request(SERVER + path, data=json.dumps(body).encode(),
                                 headers={"content-type": "application/json"})
    with urllib.request.urlopen(req) as r:
        return json.loads(r.read())


REF = os.environ.get("REF", "nonlinear-plate")


def ref_records(body):
    if REF == "nonlinear-plate":
        body = dict(body, coupled_phases=[])
        if os.environ.get("SATURATION_DEG"):
            body["saturation_angle"] = np.radians(float(os.environ["SATURATION_DEG"]))
    return post(f"/reference/{REF}/records", body)["records"]


def lowpass_periodic(x, dt, u, beta):
    """Periodic steady state of z' = beta (x - z) in reduced time s = U t / B."""
    n = len(x)
    k = 2 * np.pi * np.fft.fftfreq(n, dt) * B / u
    return np.real(np.fft.ifft(np.fft.fft(x) * beta / (1j * k + beta)))


def features(motion, u, x, v, a, dt, lag):
    """Non-dimensional inputs of one motion, and its lag states when `lag`."""
    if motion == "heave":
        cols = [x / B, v / u, a * B / u**2]
    else:
        cols = [x, v * B / u, a * B**2 / u**2]
    if lag:
        cols += [lowpass_periodic(c, dt, u, b) for c in cols[:2] for b in BETAS]
    return np.stack(cols, axis=1)


def coefficients(r):
    u = r["wind_speed"]
    q = 0.5 * RHO * u * u
    return np.stack([np.array(r["lift"]) / (q * B), np.array(r["moment"]) / (q * B * B)], 1)


def width(lag):
    """Inputs per motion."""
    return 3 + (2 * len(BETAS) if lag else 0)


def motions(r):
    """A record's (heave, pitch) motions, each (x, x', x''), zero for a motion it lacks."""
    zero = (np.zeros(len(r["lift"])),) * 3
    if r["motion"] == "coupled":
        return tuple(tuple(np.array(r[k + s]) for s in ("", "_velocity", "_acceleration"))
                     for k in ("heave", "pitch"))
    own = tuple(np.array(r[k]) for k in ("displacement", "velocity", "acceleration"))
    return (own, zero) if r["motion"] == "heave" else (zero, own)


def dataset_coupled(records, lag):
    """Every record's rows on both motions' inputs (the coupled form's)."""
    rng = np.random.default_rng(SEED + 1000)
    xs, ys, groups = [], [], []
    for r in records:
        u, dt = r["wind_speed"], r["dt"]
        (hx, hv, ha), (px, pv, pa) = motions(r)
        xs.append(np.hstack([features("heave", u, hx, hv, ha, dt, lag),
                             features("pitch", u, px, pv, pa, dt, lag)]))
        y = coefficients(r)
        ys.append(y + NOISE * np.sqrt(np.mean(y**2, 0)) * rng.standard_normal(y.shape))
        groups += [round(u / (r["frequency"] * B), 6)] * len(r["lift"])
    return np.concatenate(xs), np.concatenate(ys), np.array(groups)


def train_forces(records, lag, form):
    """The model as force(heave inputs, pitch inputs) -> (C_L, C_M) rows, and its
    selection: superposed (a network per motion on its own records, forces added) or
    coupled (one network on both motions' inputs, every record)."""
    if form == "coupled":
        x, y, g = dataset_coupled(records, lag)
        n, lam = select(x, y, g)
        net = Elm(x, y, n, lam, SEED)
        return (lambda xh, xp: net(np.hstack([xh, xp]))), {"coupled": (n, lam)}
    nets, chosen = {}, {}
    for motion in ["heave", "pitch"]:
        x, y, g = dataset(records, motion, lag)
        chosen[motion] = select(x, y, g)
        nets[motion] = Elm(x, y, *chosen[motion], SEED)
    return (lambda xh, xp: nets["heave"](xh) + nets["pitch"](xp)), chosen


def dataset(records, motion, lag):
    """One motion's rows: inputs, (C_L, C_M) with NOISE (a fraction of each record's
    force RMS) added, and each row's reduced velocity (its CV group)."""
    rng = np.random.default_rng(SEED + 1000)
    xs, ys, groups = [], [], []
    for r in records:
        if r["motion"] != motion:
            continue
        u, dt = r["wind_speed"], r["dt"]
        xs.append(features(motion, u, np.array(r["displacement"]), np.array(r["velocity"]),
                           np.array(r["acceleration"]), dt, lag))
        y = coefficients(r)
        ys.append(y + NOISE * np.sqrt(np.mean(y**2, 0)) * rng.standard_normal(y.shape))
        vr = u / (r["frequency"] * B)
        groups += [round(vr, 6)] * len(r["displacement"])
    return np.concatenate(xs), np.concatenate(ys), np.array(groups)


class Elm:
    def __init__(self, x, y, n, lam, seed):
        rng = np.random.default_rng(seed)
        self.mx, self.sx = x.mean(0), x.std(0)
        self.my, self.sy = y.mean(0), y.std(0)
        self.w = rng.standard_normal((x.shape[1], n))
        self.b = rng.standard_normal(n)
        h = self.hidden(x)
        uu, s, vt = np.linalg.svd(h, full_matrices=False)
        f = s / (s * s + lam)
        self.beta = vt.T @ (f[:, None] * (uu.T @ ((y - self.my) / self.sy)))

    def hidden(self, x):
        return 1.0 / (1.0 + np.exp(-(((x - self.mx) / self.sx) @ self.w + self.b)))

    def __call__(self, x):
        return self.hidden(x) @ self.beta * self.sy + self.my


def select(x, y, g):
    """(N_n, lambda) by 5-fold CV over the reduced-velocity groups (the lowest and the
    highest never held out: they would be extrapolation)."""
    vrs = np.unique(g)
    inner = vrs[1:-1]
    folds = [inner[k::5] for k in range(5)]
    best = None
    for n in NEURONS:
        for lam in LAMBDAS:
            err = 0.0
            for held in folds:
                test = np.isin(g, held)
                m = Elm(x[~test], y[~test], n, lam, SEED)
                err += np.mean(((m(x[test]) - y[test]) / y.std(0)) ** 2)
            if best is None or err < best[0]:
                best = (err, n, lam)
    return best[1], best[2]


def harmonic_inputs(motion, vr, amp, u, lag, n=64):
    """One cycle of a harmonic motion at v_r and its lag states (steady state)."""
    f = u / (vr * B)
    w = 2 * np.pi * f
    t = np.arange(n) / (n * f)
    x, v, a = amp * np.cos(w * t), -amp * w * np.sin(w * t), -amp * w * w * np.cos(w * t)
    return features(motion, u, x, v, a, 1.0 / (n * f), lag), (x, v, w)


def scanlan(motion, vr, amp, u, force, lag):
    """Least-squares Scanlan derivatives of a model's forces for harmonic motion of one
    motion (the other at rest): heave (H1, H4, A1, A4), pitch (H2, H3, A2, A3)."""
    z, (x, v, w) = harmonic_inputs(motion, vr, amp, u, lag)
    rest = np.zeros_like(z)
    c = force(z, rest) if motion == "heave" else force(rest, z)
    k = 2 * np.pi / vr
    if motion == "heave":
        basis = np.stack([k * v / u, k * k * x / B], 1)
    else:
        basis = np.stack([k * v * B / u, k * k * x], 1)
    basis = np.column_stack([basis, np.ones(len(x))])
    cl = np.linalg.lstsq(basis, c[:, 0], rcond=None)[0][:2]
    cm = np.linalg.lstsq(basis, c[:, 1], rcond=None)[0][:2]
    return cl, cm


def table(force, grid, amps, u=40.0):
    rows = {k: [] for k in ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]}
    for vr in grid:
        (h1, h4), (a1, a4) = scanlan("heave", vr, amps[0], u, force, LAG)
        (h2, h3), (a2, a3) = scanlan("pitch", vr, amps[1], u, force, LAG)
        for k, val in zip(rows, [h1, h2, h3, h4, a1, a2, a3, a4]):
            rows[k].append(float(val))
    rows["reduced_velocity"] = list(grid)
    return rows


def onset(rows):
    body = {"section": {"width": B, "air_density": RHO}, "derivatives": rows,
            "structure": {"mass": 22740.0, "inertia": 2.47e6, "heave_frequency": 0.1,
                          "pitch_frequency": 0.278, "damping_ratio": 0.005}}
    r = post("/flutter", body)
    return r.get("critical_wind_speed"), r.get("flutter_frequency")


def nrmse(a, b):
    return np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b ** 2))


def limit_cycle(force, u, lag, duration=1500.0, a0=np.radians(3.0)):
    """The model coupled to the reference structure (zeta 0.5 %) at wind speed
    u: Newmark's average acceleration with the step's acceleration iterated to a fixed
    point (as scripts/reference/flutter_reference.py), the lag states advanced exactly
    for a motion linear over the step. Returns the pitch (rad) and heave (m) amplitudes
    of the last fifth, and those of the fifth before it (convergence)."""
    m_, i_, zeta = 22740.0, 2.47e6, 0.005
    wh, wa = 2 * np.pi * 0.1, 2 * np.pi * 0.278
    mass = np.array([m_, i_])
    damp = 2 * zeta * mass * np.array([wh, wa])
    stiff = mass * np.array([wh, wa]) ** 2
    q = 0.5 * RHO * u * u
    dt = 1.0 / 0.278 / 100
    steps = int(duration / dt)
    # Lag states per motion: [x, x'] nondimensional, each at every pole.
    g = np.array(BETAS) * u * dt / B
    e = np.exp(-g)
    w1, w2 = 1 - e, 1 - (1 - e) / g

    def nondim(x, v, a):
        return [np.array([x[0] / B, v[0] / u, a[0] * B / u**2]),
                np.array([x[1], v[1] * B / u, a[1] * B**2 / u**2])]

    def advance(z, prev, new):
        # z' = beta (x - z), exact for x linear over the step: the convolution of
        # beta e^{-beta (h - t)} with x_n + (x_{n+1} - x_n) t / h.
        return [e * z[k] + w1 * prev[k] + w2 * (new[k] - prev[k]) for k in range(2)]

    def inputs(nd, z):
        out = []
        for m in range(2):
            cols = list(nd[m])
            if lag:
                cols += list(z[m][0]) + list(z[m][1])
            out.append(np.array(cols)[None, :])
        return out

    zero = [np.zeros(3), np.zeros(3)]
    zz = [[np.zeros(len(BETAS)), np.zeros(len(BETAS))] for _ in range(2)]
    c0 = force(*inputs(zero, zz))[0]

    def loads(nd, z):
        c = force(*inputs(nd, z))[0] - c0
        return np.array([c[0] * q * B, c[1] * q * B * B])

    x, v = np.array([0.0, a0]), np.zeros(2)
    nd = nondim(x, v, np.zeros(2))
    # Lag states at rest: the run starts from a displacement switched on at t = 0.
    z = [[np.zeros(len(BETAS)), np.zeros(len(BETAS))] for _ in range(2)]
    acc = (loads(nd, z) - stiff * x) / mass
    eff = mass + dt / 2 * damp + dt * dt / 4 * stiff
    hist = np.zeros((steps, 2))
    for n in range(steps):
        up, vp = x + dt * v + dt * dt / 4 * acc, v + dt / 2 * acc
        prev = nondim(x, v, acc)
        an = acc.copy()
        for _ in range(30):
            un, vn = up + dt * dt / 4 * an, vp + dt / 2 * an
            ndn = nondim(un, vn, an)
            zn = [advance(z[m], prev[m][:2], ndn[m][:2]) for m in range(2)]
            new = (loads(ndn, zn) - damp * vp - stiff * up) / eff
            done = np.max(np.abs(new - an) / (np.abs(new) + stiff / mass * 1e-3)) <= 1e-7
            an = new
            if done:
                break
        x, v, acc, z = up + dt * dt / 4 * an, vp + dt / 2 * an, an, zn
        hist[n] = x
        if abs(x[1]) > np.radians(20) or abs(x[0]) > B:
            return float("nan"), float("nan"), float("nan"), float("nan")
    f = steps // 5
    last, before = hist[-f:], hist[-2 * f:-f]
    return (np.abs(last[:, 1]).max(), np.abs(last[:, 0]).max(),
            np.abs(before[:, 1]).max(), np.abs(before[:, 0]).max())


LAG = os.environ.get("LAG", "0") == "1"
FORM = os.environ.get("FORM", "superposed")

if __name__ == "__main__":
    train = json.load(open(sys.argv[1]))["records"]
    speeds = [float(u) for u in os.environ.get("LCO_SPEEDS", "").split(",") if u]
    force, chosen = train_forces(train, LAG, FORM)
    print(f"{FORM}, lag {LAG} betas {BETAS}: selection {chosen}")
    # Held-out 9-degree pitch record at v_r 9.
    held = ref_records({"reduced_velocities": [9.0], "heave_amplitudes": [0.5],
                        "pitch_amplitudes": [np.radians(float(os.environ.get("HELD_DEG", "9")))],
                        "points_per_cycle": 64, "cycles": 2})[1]
    z = features("pitch", held["wind_speed"], np.array(held["displacement"]),
                 np.array(held["velocity"]), np.array(held["acceleration"]), held["dt"], LAG)
    c, ref = force(np.zeros_like(z), z), coefficients(held)
    print(f"held-out {os.environ.get('HELD_DEG', '9')} deg pitch record, v_r 9: NRMSE C_L {100 * nrmse(c[:, 0], ref[:, 0]):.2f} %, "
          f"C_M {100 * nrmse(c[:, 1], ref[:, 1]):.2f} %")
    # Small-amplitude derivatives against the plate's own, and their onset.
    grid = list(np.linspace(2.5, 15.5, 27))
    a0 = np.radians(float(os.environ.get("SMALL_DEG", "0.5")))
    h0 = np.tan(a0) * 15.5 * B / (2 * np.pi)
    plate_recs = ref_records({"reduced_velocities": grid, "heave_amplitudes": [h0],
                              "pitch_amplitudes": [a0], "points_per_cycle": 64, "cycles": 2})
    plate = {k: [] for k in ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]}
    for r in plate_recs:
        vr = r["wind_speed"] / (r["frequency"] * B)
        k = 2 * np.pi / vr
        x, v, u = np.array(r["displacement"]), np.array(r["velocity"]), r["wind_speed"]
        if r["motion"] == "heave":
            basis, names = np.stack([k * v / u, k * k * x / B], 1), ("H1", "H4", "A1", "A4")
        else:
            basis, names = np.stack([k * v * B / u, k * k * x], 1), ("H2", "H3", "A2", "A3")
        basis = np.column_stack([basis, np.ones(len(x))])
        c = coefficients(r)
        cl = np.linalg.lstsq(basis, c[:, 0], rcond=None)[0][:2]
        cm = np.linalg.lstsq(basis, c[:, 1], rcond=None)[0][:2]
        for nm, val in zip(names, [cl[0], cl[1], cm[0], cm[1]]):
            plate[nm].append(float(val))
    plate["reduced_velocity"] = grid
    mine = table(force, grid, (h0, a0))
    i13 = int(np.argmin(np.abs(np.array(grid) - 13.0)))
    errs = {k: 100 * (mine[k][i13] / plate[k][i13] - 1) for k in plate if k != "reduced_velocity"}
    print(f"at v_r 13 and {os.environ.get('SMALL_DEG', '0.5')} deg, model / plate - 1 (%):",
          " ".join(f"{k} {v:+.1f}" for k, v in errs.items()))
    med = {k: float(np.median(np.abs(np.array(mine[k]) - np.array(plate[k])) /
                              np.maximum(np.abs(np.array(plate[k])), 1e-9)))
           for k in errs}
    print("median relative error over v_r 2.5-15.5 (%):",
          " ".join(f"{k} {100 * v:.1f}" for k, v in med.items()))
    up, fp = onset(plate)
    um, fm = onset(mine)
    if up is None or um is None:
        print(f"onset (m/s) of the plate's own derivatives {up}, of the model's {um}"
              " (None: no flutter in the route's default range)")
    else:
        print(f"onset of the plate's own derivatives {up:.2f} m/s {fp:.4f} Hz; of the model's "
              f"{um:.2f} m/s ({100 * (um / up - 1):+.2f} %) {fm:.4f} Hz")
    # Limit cycles of the model coupled to the reference structure (LCO_SPEEDS).
    for u in speeds:
        a, h, a_prev, h_prev = limit_cycle(force, u, LAG)
        print(f"limit cycle at {u} m/s: pitch {np.degrees(a):.3f} deg, heave {h:.3f} m "
              f"(the fifth before: {np.degrees(a_prev):.3f} deg, {h_prev:.3f} m)")
