#!/usr/bin/env python3
"""Paper Fig. 12 for example 6.1 (damped): time histories of the particle's coordinates (top),
its velocities (middle) and the reaction at the rod's clamped base (bottom, y-component and the
others), written as one PNG.

Usage: /usr/bin/python3 scripts/plot_paper_6_1.py RESULT.h5 [-o fig12.png]
(run the case first: giraffe -o RESULT.h5 cases/paper/6.1_damped/case.json)"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("-o", "--output", default="paper_6_1_fig12.png")
    a = ap.parse_args()
    with h5py.File(a.result, "r") as f:
        t = f["time"][:]
        n = len(t)  # complete frames (a killed run may hold one more in the other series)
        x = f["particles/position"][:n, 0, :]
        v = f["particles/velocity"][:n, 0, :]
        reaction = f["supports/reaction"][:n, 0, :]
        case_file = f.attrs.get("case_file", "")
        case_file = case_file.decode() if isinstance(case_file, bytes) else str(case_file)
    fig, ax = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    for k, name in enumerate("xyz"):
        ax[0].plot(t, x[:, k], label=name)
        ax[1].plot(t, v[:, k], label=f"v{name}")
    ax[2].plot(t, reaction[:, 1], label="F_y (base)")
    ax[2].plot(t, reaction[:, 0], "--", lw=0.8, label="F_x")
    ax[2].plot(t, reaction[:, 2], ":", lw=0.8, label="F_z")
    ax[0].set_ylabel("particle position [m]")
    ax[1].set_ylabel("particle velocity [m/s]")
    ax[2].set_ylabel("base reaction [N]")
    ax[2].set_xlabel("t [s]")
    for axis in ax:
        axis.grid(True, lw=0.3)
        axis.legend(loc="best", fontsize=8)
    fig.suptitle("%s (as the paper's Fig. 12)" % (case_file or a.result))
    fig.tight_layout()
    fig.savefig(a.output, dpi=150)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
