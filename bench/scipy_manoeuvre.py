#!/usr/bin/env python3
"""bench/scipy_manoeuvre.py: the manoeuvre trade space as a user would script it with numpy and
scipy (Debian's python3-numpy, python3-scipy): the Clohessy-Wiltshire displacement of each burn
(spec 5.2), the new miss on the encounter plane, and the 2-D Pc by scipy's dblquad at every node
of the realistic box, its maximum the node's Pc'_box. Called by apsis_bench_manoeuvre on a
subset of its grid's nodes; writes each node's Pc' and Pc'_box and the time per node.

Usage: /usr/bin/python3 bench/scipy_manoeuvre.py IN.json OUT.json
IN: {"n": mean motion [rad/s], "miss": [2] [m], "ap": [[2x2]], "as": [[2x2]] [m^2], "r": HBR [m],
     "plane_rtn": [[2x3]] (plane axes in the primary's RTN at TCA), "direction": [3] (RTN unit),
     "nodes": [[lead_s, dv_mps], ...], "box": [[kp, ks], ...]}
OUT: {"pc": [...], "pc_box": [...], "seconds_per_node": s}
"""
import json
import math
import sys
import time

import numpy as np
from scipy import integrate


def pc_2d(b, a, r):
    w, v = np.linalg.eigh(a)
    m = v.T @ b
    sx, sy = math.sqrt(w[0]), math.sqrt(w[1])
    norm = 1.0 / (2.0 * math.pi * sx * sy)

    def density(y, x):
        return norm * math.exp(-0.5 * (((x - m[0]) / sx) ** 2 + ((y - m[1]) / sy) ** 2))

    value, _ = integrate.dblquad(density, -r, r, lambda x: -math.sqrt(max(r * r - x * x, 0.0)),
                                 lambda x: math.sqrt(max(r * r - x * x, 0.0)),
                                 epsabs=0.0, epsrel=1e-10)
    return value


def cw_displacement(n, tau, dv):
    s, c = math.sin(n * tau), math.cos(n * tau)
    return np.array([dv[0] / n * s + 2 * dv[1] / n * (1 - c),
                     2 * dv[0] / n * (c - 1) + dv[1] * (4 * s / n - 3 * tau),
                     dv[2] / n * s])


def main():
    spec = json.load(open(sys.argv[1]))
    n = spec["n"]
    b = np.array(spec["miss"])
    ap, as_ = np.array(spec["ap"]), np.array(spec["as"])
    plane = np.array(spec["plane_rtn"])
    u = np.array(spec["direction"])
    out = {"pc": [], "pc_box": []}
    t0 = time.perf_counter()
    for lead, dv in spec["nodes"]:
        b1 = b - plane @ cw_displacement(n, lead, dv * u)
        out["pc"].append(pc_2d(b1, ap + as_, spec["r"]))
        out["pc_box"].append(max(pc_2d(b1, kp * kp * ap + ks * ks * as_, spec["r"])
                                 for kp, ks in spec["box"]))
    out["seconds_per_node"] = (time.perf_counter() - t0) / len(spec["nodes"])
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
