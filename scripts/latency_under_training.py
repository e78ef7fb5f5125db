#!/usr/bin/env python3
"""Prediction latency while a large training runs (issues 5 and 6: p99 within 3x idle,
no errors).

Usage: latency_under_training.py URL [--clients 16] [--requests 1600]
Against a running server with the bundled model: measures predict p50/p99 (1000-sample
heave+pitch histories) idle, then starts an async training of 48,000 rows per motion with
1500 neurons (fixed, no selection) and measures again, counting only requests that
finished while the training was still running. Exits 1 when the target is missed.
Stdlib only; the client's threads share the machine with the server, as a gateway's
clients would not: the figures are conservative.
"""
import argparse
import json
import math
import statistics
import sys
import threading
import time
import urllib.request


def post(url, body, headers=None):
    req = urllib.request.Request(url, data=json.dumps(body).encode(), method="POST",
                                 headers={"content-type": "application/json", **(headers or {})})
    with urllib.request.urlopen(req, timeout=120) as r:
        return r.status, json.loads(r.read() or b"null")


def get(url):
    with urllib.request.urlopen(url, timeout=30) as r:
        return json.loads(r.read())


def measure(base, clients, requests, busy=None):
    n = 1000
    body = {"wind_speed": 40.0, "dt": 0.1,
            "heave": [0.5 * math.sin(0.2 * i) for i in range(n)],
            "pitch": [0.03 * math.sin(0.2 * i + 1) for i in range(n)]}
    lat, errors = [], [0]
    lock = threading.Lock()

    def worker():
        for _ in range(requests // clients):
            if busy is not None and not busy.is_set():
                return
            t = time.perf_counter()
            try:
                post(f"{base}/models/flat-plate/predict", body)
                if busy is None or busy.is_set():
                    with lock:
                        lat.append(time.perf_counter() - t)
            except Exception:
                with lock:
                    errors[0] += 1

    threads = [threading.Thread(target=worker) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    lat.sort()
    return statistics.median(lat), lat[int(0.99 * (len(lat) - 1))], errors[0], len(lat)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("--clients", type=int, default=16)
    ap.add_argument("--requests", type=int, default=1600)
    a = ap.parse_args()
    base = a.url.rstrip("/")
    idle = measure(base, a.clients, a.requests)
    print(f"{a.clients} clients, idle: p50 {idle[0]*1e3:.1f} ms, p99 {idle[1]*1e3:.1f} ms, "
          f"errors {idle[2]}, {idle[3]} requests")
    spec = {"reduced_velocities": [1.5 + 15.5 * i / 39 for i in range(40)],
            "heave_amplitudes": [0.31, 0.62, 0.93], "pitch_amplitudes": [0.0175, 0.035, 0.0524],
            "points_per_cycle": 100, "cycles": 4}
    _, body = post(f"{base}/reference/flat-plate/records", spec)
    body["training"] = {"neurons": 1500, "regularization": 1e-2}
    status, job = post(f"{base}/models/load-test/train", body, {"prefer": "respond-async"})
    assert status == 202, status
    running = threading.Event()

    def monitor():
        while True:
            state = get(f"{base}/jobs/{job['id']}")["status"]
            if state == "running":
                running.set()
            elif state != "queued":
                running.clear()
                return state
            time.sleep(0.2)

    result = {}
    watcher = threading.Thread(target=lambda: result.setdefault("state", monitor()))
    watcher.start()
    running.wait()
    start = time.perf_counter()
    busy = measure(base, a.clients, a.requests, running)
    span = time.perf_counter() - start
    ratio = busy[1] / idle[1]
    print(f"during training: p50 {busy[0]*1e3:.1f} ms, p99 {busy[1]*1e3:.1f} ms, "
          f"errors {busy[2]}, {busy[3]} requests in {span:.1f} s; p99 ratio {ratio:.2f} "
          "(target <= 3)")
    watcher.join()
    print(f"training {result['state']}")
    ok = ratio <= 3 and idle[2] == 0 and busy[2] == 0 and result["state"] == "succeeded"
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
