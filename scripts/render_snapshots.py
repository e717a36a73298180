#!/usr/bin/env python3
"""Snapshots of grains and rods at chosen times (like the paper's Figs. 11, 14, 15, 17-20),
one PNG per time: grains as discs scaled to their radius (orthographic projection), rods as
polylines through their nodes (quadratic elements drawn through the mid-node).

Usage: /usr/bin/python3 scripts/render_snapshots.py RESULT.h5 --times 0.001 0.002 \
           [--view side|front|top|iso] [--out DIR]"""
import argparse
import pathlib

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402

VIEWS = {  # (horizontal axis, vertical axis, depth axis) of the projection
    "side": ((0, 1, 0), (0, 0, 1)),       # looks along x: y right, z up
    "front": ((1, 0, 0), (0, 0, 1)),      # looks along y: x right, z up
    "top": ((1, 0, 0), (0, 1, 0)),        # looks down z
    "iso": ((0.7071, -0.7071, 0), (-0.4082, -0.4082, 0.8165)),
}


def project(p, view):
    u, w = (np.asarray(a, float) for a in VIEWS[view])
    u = u / np.linalg.norm(u)
    w = w / np.linalg.norm(w)
    return np.stack([p @ u, p @ w], axis=-1), p @ np.cross(u, w)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("--times", type=float, nargs="+", required=True)
    ap.add_argument("--view", choices=sorted(VIEWS), default="iso")
    ap.add_argument("--out", default="snapshots")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    with h5py.File(a.result, "r") as f:
        t = f["time"][:]
        has_p = "particles/position" in f
        has_r = "rods/position" in f
        radius = f["particles/radius"][:] if has_p else None
        elements = f["rods/elements"][:].astype(int) if has_r else None
        for want in a.times:
            k = int(np.argmin(np.abs(t - want)))
            fig, ax = plt.subplots(figsize=(6, 6))
            if has_r:
                x, _ = project(f["rods/position"][k], a.view)
                ax.add_collection(LineCollection([x[e] for e in elements], colors="tab:green", linewidths=1.5))
                ax.update_datalim(x)
            if has_p:
                xp, depth = project(f["particles/position"][k], a.view)
                order = np.argsort(depth)
                d = 2 * radius[order]
                ax.add_collection(EllipseCollection(d, d, 0, units="xy", offsets=xp[order],
                                                    transOffset=ax.transData, facecolors="tab:gray",
                                                    edgecolors="k", linewidths=0.3))
                ax.update_datalim(xp - radius.max())
                ax.update_datalim(xp + radius.max())
            ax.autoscale_view()
            ax.set_aspect("equal")
            ax.set_title(f"t = {t[k]:.6g} s ({a.view} view)")
            name = out / f"snapshot_{t[k]:.6f}.png"
            fig.savefig(name, dpi=150)
            plt.close(fig)
            print("wrote", name)


if __name__ == "__main__":
    main()
