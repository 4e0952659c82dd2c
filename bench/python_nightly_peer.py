#!/usr/bin/env python3
"""bench/python_nightly_peer.py: the nightly job's per-event work as a Python user would script
it, the peer apsis_bench_nightly times `apsis nightly` against: for each event folder of an inbox
(`apsis casi --series` lays one out per event), read its latest KVN CDM, compute Foster's 2-D Pc
with scipy (dblquad of the encounter-plane Gaussian over the hard-body disk, as bench/scipy_pc.py),
draw two matplotlib figures (the encounter plane with the 1/2/3-sigma ellipses and the hard-body
disk; the event's Pc history from every CDM of the folder) and write them as a two-page PDF with
matplotlib's PdfPages, for events whose Pc reaches the yellow threshold (as the nightly briefs
yellow and red events only). It does less than apsis per event (no realism test, no realistic box,
no trend, no manoeuvre trade space, one Pc method): the ratio is a floor of what apsis gains.

Needs Debian's python3-scipy and python3-matplotlib (`apt-get install python3-matplotlib`); the
benchmark reports the peer as skipped when they are missing.

Usage: /usr/bin/python3 bench/python_nightly_peer.py INBOX OUT [--yellow 1e-7]
Prints one JSON line: {"events": n, "briefs": k, "seconds": s}
"""
import glob
import json
import math
import os
import sys
import time

import numpy as np
from scipy import integrate

import matplotlib

matplotlib.use("Agg")  # headless: no display on a batch machine
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.patches import Circle, Ellipse  # noqa: E402


def read_kvn(path):
    """KVN CDM: header and relative metadata, then OBJECT1 and OBJECT2 segments (key = value [unit])."""
    header, objects = {}, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.strip()
            if line.startswith("COMMENT"):
                if "HBR" in line and "=" in line:
                    header["HBR"] = float(line.split("=")[1].split()[0])
                continue
            if "=" not in line:
                continue
            key, value = (s.strip() for s in line.split("=", 1))
            value = value.split("[")[0].strip()
            if key == "OBJECT":
                objects.append({})
                continue
            (objects[-1] if objects else header)[key] = value
    return header, objects


def state_and_covariance(obj):
    """Position [m], velocity [m/s] and the 3x3 position covariance in the inertial frame [m^2]."""
    r = np.array([float(obj[k]) for k in ("X", "Y", "Z")]) * 1e3
    v = np.array([float(obj[k]) for k in ("X_DOT", "Y_DOT", "Z_DOT")]) * 1e3
    c = {k: float(obj[k]) for k in ("CR_R", "CT_R", "CT_T", "CN_R", "CN_T", "CN_N")}
    rtn = np.array([[c["CR_R"], c["CT_R"], c["CN_R"]],
                    [c["CT_R"], c["CT_T"], c["CN_T"]],
                    [c["CN_R"], c["CN_T"], c["CN_N"]]])
    # RTN axes of the object: radial, along-track (completes the triad), orbit normal.
    radial = r / np.linalg.norm(r)
    normal = np.cross(r, v)
    normal /= np.linalg.norm(normal)
    along = np.cross(normal, radial)
    rot = np.column_stack([radial, along, normal])
    return r, v, rot @ rtn @ rot.T


def foster_pc(xm, ym, cov2, hbr):
    """Foster's 2-D Pc: the encounter-plane Gaussian integrated over the hard-body disk."""
    inv = np.linalg.inv(cov2)
    norm = 1.0 / (2.0 * math.pi * math.sqrt(np.linalg.det(cov2)))
    a, b, d = inv[0, 0], inv[0, 1], inv[1, 1]

    def density(y, x):
        dx, dy = x - xm, y - ym
        return norm * math.exp(-0.5 * (a * dx * dx + 2 * b * dx * dy + d * dy * dy))

    value, _ = integrate.dblquad(density, -hbr, hbr,
                                 lambda x: -math.sqrt(max(hbr * hbr - x * x, 0.0)),
                                 lambda x: math.sqrt(max(hbr * hbr - x * x, 0.0)),
                                 epsabs=0.0, epsrel=1e-8)
    return value


def encounter(path):
    """(miss vector in the encounter plane [m], its 2x2 covariance [m^2], HBR [m], CREATION_DATE, Pc)."""
    header, (o1, o2) = read_kvn(path)
    r1, v1, c1 = state_and_covariance(o1)
    r2, v2, c2 = state_and_covariance(o2)
    dr, dv = r2 - r1, v2 - v1
    # Encounter plane: normal to the relative velocity; x along the miss, y completes it.
    ez = dv / np.linalg.norm(dv)
    ex = dr - np.dot(dr, ez) * ez
    ex /= np.linalg.norm(ex)
    ey = np.cross(ez, ex)
    plane = np.vstack([ex, ey])
    miss = plane @ dr
    cov2 = plane @ (c1 + c2) @ plane.T
    hbr = header.get("HBR", 10.0)
    return miss, cov2, hbr, header["CREATION_DATE"], foster_pc(miss[0], miss[1], cov2, hbr)


def brief(pdf_path, event, miss, cov2, hbr, pc, history):
    with PdfPages(pdf_path) as pdf:
        fig, ax = plt.subplots(figsize=(8.27, 11.69 / 2))
        vals, vecs = np.linalg.eigh(cov2)
        angle = math.degrees(math.atan2(vecs[1, 1], vecs[0, 1]))
        for k in (1, 2, 3):
            ax.add_patch(Ellipse(miss, 2 * k * math.sqrt(vals[1]), 2 * k * math.sqrt(vals[0]),
                                 angle=angle, fill=False, lw=0.8))
        ax.add_patch(Circle((0, 0), hbr, color="red"))
        span = 3.5 * math.sqrt(vals[1]) + abs(miss).max()
        ax.set_xlim(-span, span)
        ax.set_ylim(-span, span)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{event}: encounter plane, Pc = {pc:.3e} (Foster)")
        pdf.savefig(fig)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(8.27, 11.69 / 2))
        ax.semilogy(range(len(history)), [max(p, 1e-30) for p in history], "o-")
        ax.set_xticks(range(len(history)))
        ax.set_xlabel("CDM")
        ax.set_ylabel("Pc")
        ax.set_title(f"{event}: Pc history")
        pdf.savefig(fig)
        plt.close(fig)


def main():
    inbox, out = sys.argv[1], sys.argv[2]
    yellow = float(sys.argv[sys.argv.index("--yellow") + 1]) if "--yellow" in sys.argv else 1e-7
    os.makedirs(out, exist_ok=True)
    start = time.perf_counter()
    events = briefs = 0
    for folder in sorted(glob.glob(os.path.join(inbox, "*", ""))):
        cdms = sorted(glob.glob(os.path.join(folder, "*.cdm")))
        if not cdms:
            continue
        events += 1
        # Every CDM of the event for its Pc history; the latest-created one decides.
        history = [encounter(p) for p in cdms]
        history.sort(key=lambda e: e[3])
        miss, cov2, hbr, _, pc = history[-1]
        if pc >= yellow:
            name = os.path.basename(os.path.dirname(folder))
            brief(os.path.join(out, name + ".pdf"), name, miss, cov2, hbr, pc,
                  [h[4] for h in history])
            briefs += 1
    print(json.dumps({"events": events, "briefs": briefs,
                      "seconds": time.perf_counter() - start}))


if __name__ == "__main__":
    main()
