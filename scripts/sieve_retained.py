#!/usr/bin/env python3
"""Example 6.3: fraction of the grains retained on the screen over time.

A grain counts as retained while its centre is above the screen's lowest node at that frame
minus one grain radius (it has not passed through). Prints a table (every --every seconds) and
the final value, optionally writes a PNG of the curve(s). Several result files (e.g. shaken and
gravity-only) go on one plot.

Usage: /usr/bin/python3 scripts/sieve_retained.py RESULT.h5 [RESULT2.h5 ...] [--png out.png]
       [--label NAME ...] (one per result: the legend, default the paths)
       [--csv out.csv] (the retained fraction of each result every --every seconds)"""
import argparse

import h5py
import numpy as np


def retained(path):
    with h5py.File(path, "r") as f:
        # A killed run may hold one frame more in some series than in /time: read only the
        # frames /time has.
        frames = len(f["time"])
        t = f["time"][:frames]
        z = f["particles/position"][:frames, :, 2]
        r = f["particles/radius"][:]
        n = len(r)
        screen = f["rods/position"][:frames, :, 2].min(axis=1)  # lowest screen node per frame
    frac = ((z - screen[:, None]) > -r[None, :]).mean(axis=1)
    return t, frac, n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+")
    ap.add_argument("--every", type=float, default=0.5)
    ap.add_argument("--png")
    ap.add_argument("--label", action="append", default=[])
    ap.add_argument("--csv")
    a = ap.parse_args()
    if a.label and len(a.label) != len(a.results):
        ap.error("give one --label per result file")
    curves = []
    for path in a.results:
        t, frac, n = retained(path)
        curves.append((path, t, frac))
        print(f"# {path}")
        print(f"{'t [s]':>8} {'retained':>9}")
        next_t = 0.0
        for ti, fi in zip(t, frac):
            if ti >= next_t - 1e-9:
                print(f"{ti:8.3f} {100 * fi:8.2f}%")
                next_t += a.every
        print(f"final: t = {t[-1]:.3f} s, retained {100 * frac[-1]:.2f} % of {n} grains")
    labels = a.label or a.results
    if a.csv:
        with open(a.csv, "w") as out:
            out.write("result,t_s,retained_percent\n")
            for label, (path, t, frac) in zip(labels, curves):
                next_t = 0.0
                for ti, fi in zip(t, frac):
                    if ti >= next_t - 1e-9:
                        out.write(f"{label},{ti:.3f},{100 * fi:.2f}\n")
                        next_t += a.every
        print("wrote", a.csv)
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        for label, (path, t, frac) in zip(labels, curves):
            ax.plot(t, 100 * frac, label=label)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("retained on the screen [%]")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.png, dpi=150)
        print("wrote", a.png)


if __name__ == "__main__":
    main()
