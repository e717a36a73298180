#!/usr/bin/env python3
"""Cost of a window of a coupled run from its /stats/* series (CouplingStats, cumulative).

Prints steps/s over the window, wall and CPU seconds per step (whole step, psy, grain-rod broad
phase, rod solves and their assembly and LU parts) and counts per step (Newton iterations,
factorisations, candidate and active grain-rod pairs). On a shared machine compare CPU seconds.

Usage: /usr/bin/python3 scripts/stats_window.py RESULT.h5 T0 T1 [--dt DT]
(DT: the host step; default the case's numeric /time/dt as stored in the result file)"""
import argparse
import json

import h5py
import numpy as np

SECONDS = ["step_seconds", "step_cpu_seconds", "dem_seconds", "broad_phase_seconds",
           "rod_seconds", "rod_assembly_seconds", "rod_linear_seconds"]
COUNTS = ["rod_solves", "newton_iterations", "factorizations", "candidate_pairs",
          "active_contacts", "missed_contact_risk"]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("result")
    p.add_argument("t0", type=float)
    p.add_argument("t1", type=float)
    p.add_argument("--dt", type=float, help="host step [s] (default: the case's /time/dt)")
    a = p.parse_args()
    with h5py.File(a.result, "r") as f:
        frames = len(f["time"])  # a running or killed run may hold more in other series
        t = f["time"][:frames]
        i0, i1 = int(np.argmin(abs(t - a.t0))), int(np.argmin(abs(t - a.t1)))
        d = {k: float(f["stats/" + k][i1] - f["stats/" + k][i0]) for k in SECONDS + COUNTS}
        dt = a.dt if a.dt else float(json.loads(f.attrs["case"])["time"]["dt"])
        steps = round((t[i1] - t[i0]) / dt)
    print(f"window {t[i0]:.3f}-{t[i1]:.3f} s: {steps:.0f} steps, "
          f"{steps / d['step_seconds']:.2f} steps/s wall, {steps / d['step_cpu_seconds']:.2f} per CPU second")
    for k in SECONDS:
        print(f"  {k:22s} {d[k]:9.2f} s  {1e3 * d[k] / steps:8.2f} ms/step")
    for k in COUNTS[1:]:
        print(f"  {k:22s} {d[k]:11.0f}  {d[k] / steps:9.2f} /step")


if __name__ == "__main__":
    main()
