#!/usr/bin/env python3
"""bench/numpy_pc.py: the 2-D Pc as a vectorised numpy script would compute it (Debian's
python3-numpy; numpy has no erf, so the erfc ufunc of python3-scipy's scipy.special): Foster's
integral along the major axis, x = R sin(theta), by one fixed 256-node Gauss-Legendre rule in
theta on [-pi/2, pi/2], every encounter and node in one array (no Python loop over encounters).
Called by apsis_bench_pc with the principal-axis encounters it times apsis on; writes each Pc and
the CPU time per evaluation (the best of repeated timed passes over the whole set).

Usage: /usr/bin/python3 bench/numpy_pc.py IN.json OUT.json
IN: {"cases": [{"xm":, "ym":, "sx":, "sy":, "r":}, ...]}  (metres; x the minor axis)
OUT: {"pc": [...], "seconds_per_eval": s, "nodes": 256}
"""
import json
import math
import sys
import time

import numpy as np
from scipy.special import erfc

NODES = 256


def pc_batch(xm, ym, sx, sy, r, t, w):
    """Pc of every encounter (1-D arrays, metres) by the Gauss-Legendre rule (t, w) on [-1, 1]."""
    theta = 0.5 * math.pi * t[None, :]
    c = r[:, None] * np.cos(theta)  # half chord across the minor axis [m]
    x = r[:, None] * np.sin(theta)  # position along the major axis [m]
    gauss = np.exp(-0.5 * ((x - ym[:, None]) / sy[:, None]) ** 2)
    # P(|Z - xm| < c) = (erfc(b) - erfc(a)) / 2, a >= b; flipped so that a > 0 and no digits cancel
    # in the tails (erfc(b) - erfc(a) with both arguments large and positive keeps its digits).
    # P(|Z - xm| < c) = (erfc(b) - erfc(a)) / 2 with a = (|xm| + c) k >= b = (|xm| - c) k: with
    # a + b >= 0 no digits cancel in the tails.
    k = 1.0 / (math.sqrt(2.0) * sx[:, None])
    a = (np.abs(xm)[:, None] + c) * k
    b = (np.abs(xm)[:, None] - c) * k
    chord = erfc(b) - erfc(a)
    f = c * gauss * chord
    norm = 0.5 / (sy * math.sqrt(2.0 * math.pi))  # the 1/2 of the chord and the x density's
    return np.minimum(1.0, norm * 0.5 * math.pi * (f @ w))


def main():
    cases = json.load(open(sys.argv[1]))["cases"]
    cols = {k: np.array([c[k] for c in cases], dtype=float) for k in ("xm", "ym", "sx", "sy", "r")}
    t, w = np.polynomial.legendre.leggauss(NODES)
    values = pc_batch(cols["xm"], cols["ym"], cols["sx"], cols["sy"], cols["r"], t, w)
    # CPU time, as apsis_bench_pc measures apsis (the machine is shared); the best pass.
    best = math.inf
    start_all = time.process_time()
    while time.process_time() - start_all < 1.0:
        start = time.process_time()
        pc_batch(cols["xm"], cols["ym"], cols["sx"], cols["sy"], cols["r"], t, w)
        best = min(best, time.process_time() - start)
    json.dump({"pc": values.tolist(), "seconds_per_eval": best / max(1, len(cases)),
               "nodes": NODES}, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
