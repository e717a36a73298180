#!/usr/bin/env python3
"""Where a linear rod stops being good enough: the 10_elastica cantilever (L = 1, EI = 1) under
tip forces P L^2/EI = 0.01 .. 3, solved "linear" and "exact"; the relative error of the linear tip
displacement against the exact tip rotation (the measure /rods/*/linear_limit bounds).

Usage: /usr/bin/python3 scripts/linear_limit_chart.py [--bin build/bin] [--out cases/10_elastica]
Writes OUT/linear_limit.csv and OUT/linear_limit.png (cases/README.md "Per-rod model")."""
import argparse
import csv
import os
import subprocess
import tempfile

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIMIT = 0.05  # giraffe::kDefaultLinearLimit
LOADS = [0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0]


def tip(binary, load, model, work):
    out = os.path.join(work, f"{model}_{load}.h5")
    subprocess.run([os.path.join(binary, "giraffe"), "--quiet", "--threads", "1",
                    "--set", f"/loads/0/force=[0,{load},0]", "--set", f'/rods/0/model="{model}"',
                    "--set", "/solver/increments=" + str(max(5, int(10 * load))),
                    "-o", out, os.path.join(ROOT, "cases/10_elastica/case.json")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        return np.array(f["rods/position"][-1, -1]), np.array(f["rods/rotation"][-1, -1])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default=os.path.join(ROOT, "build/bin"))
    p.add_argument("--out", default=os.path.join(ROOT, "cases/10_elastica"))
    a = p.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for load in LOADS:
            xl, _ = tip(a.bin, load, "linear", work)
            xe, re = tip(a.bin, load, "exact", work)
            u = np.linalg.norm(xe - np.array([1.0, 0.0, 0.0]))
            rows.append({"load": load, "exact_tip_rotation": float(np.linalg.norm(re)),
                         "exact_tip_displacement": float(u),
                         "linear_relative_error": float(np.linalg.norm(xl - xe) / u)})
    with open(os.path.join(a.out, "linear_limit.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rot = [r["exact_tip_rotation"] for r in rows]
    err = [r["linear_relative_error"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.loglog(rot, err, "o-", label="linear against exact, tip displacement")
    ax.axvline(LIMIT, color="gray", ls="--", label=f"default linear_limit {LIMIT} rad")
    at = float(np.interp(np.log(LIMIT), np.log(rot), np.log(err)))
    ax.axhline(np.exp(at), color="gray", ls=":", label=f"error at the limit: {np.exp(at):.2g}")
    ax.set_xlabel("largest rotation of the exact rod [rad]")
    ax.set_ylabel("relative error of the linear rod [-]")
    ax.set_title("cases/10_elastica: P L^2/EI = 0.01 .. 3")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "linear_limit.png"), dpi=120)
    for r in rows:
        print(f"P L^2/EI {r['load']:5g}: rotation {r['exact_tip_rotation']:.4g} rad, linear error {r['linear_relative_error']:.3g}")


if __name__ == "__main__":
    main()
