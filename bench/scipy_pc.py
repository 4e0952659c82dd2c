#!/usr/bin/env python3
"""bench/scipy_pc.py: the 2-D Pc as a user would script it with scipy (Debian's python3-scipy):
dblquad of the encounter-plane Gaussian over the hard-body disk. Called by apsis_bench_pc with the
same principal-axis encounters it times apsis on; writes each Pc and the time per evaluation.

Usage: /usr/bin/python3 bench/scipy_pc.py IN.json OUT.json
IN: {"cases": [{"xm":, "ym":, "sx":, "sy":, "r":}, ...]}  (metres)
OUT: {"pc": [...], "seconds_per_eval": s}
"""
import json
import math
import sys
import time

from scipy import integrate


def pc(xm, ym, sx, sy, r):
    norm = 1.0 / (2.0 * math.pi * sx * sy)

    def density(y, x):
        return norm * math.exp(-0.5 * (((x - xm) / sx) ** 2 + ((y - ym) / sy) ** 2))

    value, _ = integrate.dblquad(density, -r, r, lambda x: -math.sqrt(max(r * r - x * x, 0.0)),
                                 lambda x: math.sqrt(max(r * r - x * x, 0.0)),
                                 epsabs=0.0, epsrel=1e-10)
    return value


def main():
    cases = json.load(open(sys.argv[1]))["cases"]
    start = time.perf_counter()
    values = [pc(c["xm"], c["ym"], c["sx"], c["sy"], c["r"]) for c in cases]
    elapsed = time.perf_counter() - start
    json.dump({"pc": values, "seconds_per_eval": elapsed / max(1, len(cases))},
              open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
