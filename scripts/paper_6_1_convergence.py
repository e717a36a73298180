#!/usr/bin/env python3
"""Example 6.1 (elastic): energy conservation and convergence in the time step.

Runs the case at dt, dt/4 and dt/16 with `giraffe --set /time/dt=...` and prints, per run, the
largest drift of the total energy |E(t) - E(0)| / E(0), the largest coupling error (work of the
grain-rod forces on grains and rods plus their potential, /energy/coupling_error) and the largest
difference of the particle's position and velocity histories from the finest run, sampled at
the common output frames (every 1e-5 s), with the observed order of convergence.

Usage: scripts/paper_6_1_convergence.py [--giraffe BIN] [--case CASE] [--out DIR]
Run with /usr/bin/python3 (Debian python3-h5py, python3-numpy)."""
import argparse
import math
import pathlib
import subprocess
import sys
import time

import h5py
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent


def run(giraffe, case, dt, out):
    t0 = time.perf_counter()
    subprocess.run([str(giraffe), "--quiet", "--set", f"/time/dt={dt:.10g}", "-o", str(out), str(case)],
                   check=True)
    return time.perf_counter() - t0


def load(path):
    with h5py.File(path, "r") as f:
        n = len(f["time"])  # complete frames only (a killed run may hold one more elsewhere)
        return {"t": f["time"][:n], "x": f["particles/position"][:n, 0, :],
                "v": f["particles/velocity"][:n, 0, :], "E": f["energy/total"][:n],
                "coupling": f["energy/coupling_error"][:n], "K": f["energy/kinetic"][:n]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--giraffe", default=str(ROOT / "build" / "bin" / "giraffe"))
    ap.add_argument("--case", default=str(ROOT / "cases" / "paper" / "6.1_elastic" / "case.json"))
    ap.add_argument("--out", default="out/paper_6_1_convergence")
    ap.add_argument("--dt", type=float, default=1e-6)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    dts = [a.dt, a.dt / 4, a.dt / 16]
    runs = []
    for dt in dts:
        path = out / f"dt_{dt:.4g}.h5"
        wall = run(a.giraffe, a.case, dt, path)
        runs.append((dt, wall, load(path)))
    ref = runs[-1][2]
    print(f"{'dt [s]':>10} {'wall [s]':>9} {'max|E-E0|/E0':>13} {'max|coupl|/E0':>14} "
          f"{'|x-x_ref|max [m]':>17} {'|v-v_ref|max [m/s]':>19} {'order x':>8} {'order v':>8}")
    prev = None
    for dt, wall, r in runs:
        e0 = r["E"][0]
        n = min(len(r["t"]), len(ref["t"]))
        if not np.allclose(r["t"][:n], ref["t"][:n], atol=1e-9):
            sys.exit("output frames of the runs do not coincide")
        ex = np.abs(r["x"][:n] - ref["x"][:n]).max()
        ev = np.abs(r["v"][:n] - ref["v"][:n]).max()
        ox = ov = ""
        if prev is not None and ex > 0 and prev[0] > 0 and r is not ref:
            ox = f"{math.log(prev[0] / ex, 4):.2f}"
            ov = f"{math.log(prev[1] / ev, 4):.2f}"
        print(f"{dt:10.4g} {wall:9.2f} {np.abs(r['E'] - e0).max() / e0:13.3e} "
              f"{np.abs(r['coupling']).max() / e0:14.3e} {ex:17.3e} {ev:19.3e} {ox:>8} {ov:>8}")
        prev = (ex, ev)
    print("(differences against the dt/16 run; the order column compares dt with dt/4, "
          "i.e. it is the observed order p of error ~ dt^p, biased low for the last pair)")


if __name__ == "__main__":
    main()
