#!/usr/bin/env python3
"""Example 6.2 (beads through a field of rods): what the paper describes, measured.

Reports from a result file of cases/paper/6.2_grass (or any run with grains and clamped rods):
  * the first frame with grain-rod contact (paper: first hit at t = 0.00063 s; the exact step is
    in the run's "cost" attribute);
  * the largest rod tip deflection over time, and which rod;
  * when rods touch each other (rod-rod penalty energy > 0);
  * the beads' kinetic energy before and after, and their mean vertical velocity at the end
    (paper: beads diverted slightly upwards, leaving with reduced kinetic energy);
  * the energy balance of the run (max |total - total(0)| relative to the initial energy).
Optionally a PNG of these histories.

Usage: /usr/bin/python3 scripts/grass_report.py RESULT.h5 [--png grass.png]"""
import argparse

import h5py
import numpy as np


def load(path):
    with h5py.File(path, "r") as f:
        frames = len(f["time"])  # a killed run: read only the frames /time has
        d = {"t": f["time"][:frames]}
        d["xp"] = f["particles/position"][:frames]
        d["vp"] = f["particles/velocity"][:frames]
        d["r"] = f["particles/radius"][:]
        d["xr"] = f["rods/position"][:frames]
        d["elements"] = f["rods/elements"][:]
        for k in ("grain_rod_contact", "rod_contact", "grain_kinetic", "total"):
            d[k] = f["energy/" + k][:frames] if "energy/" + k in f else np.zeros(frames)
        text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
        d["status"] = text(f.attrs.get("status", ""))
        d["cost"] = text(f.attrs.get("cost", ""))
    return d


def rod_tips(elements, nodes):
    """Nodes that end a rod: they appear once as an element end (the rod's start or its tip)."""
    ends = np.concatenate([elements[:, 0], elements[:, -1]])
    count = np.bincount(ends, minlength=nodes)
    return np.flatnonzero(count == 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("--png")
    a = ap.parse_args()
    d = load(a.result)
    t = d["t"]
    print(f"# {a.result}: {len(t)} frames to t = {t[-1]:.6g} s, status {d['status']}")
    if d["cost"]:
        print(f"cost: {d['cost']}")

    hit = np.flatnonzero(d["grain_rod_contact"] > 0)
    if len(hit):
        k = hit[0]
        before = t[k - 1] if k > 0 else 0.0
        print(f"first grain-rod contact: between frames at t = {before:.6g} and {t[k]:.6g} s (paper: 0.00063 s; "
              "the step is in the cost line)")
    else:
        print("no grain-rod contact in the frames")

    # free ends: the tip of each clamped rod moves most; the clamped start does not move at all
    ends = rod_tips(d["elements"], d["xr"].shape[1])
    moved = np.linalg.norm(d["xr"][:, ends] - d["xr"][0, ends], axis=2)  # [F, ends]
    tips = ends[moved.max(axis=0) > 0] if moved.max() > 0 else ends
    deflection = np.linalg.norm(d["xr"][:, tips] - d["xr"][0, tips], axis=2)
    k, j = np.unravel_index(np.argmax(deflection), deflection.shape)
    print(f"largest tip deflection: {deflection[k, j]:.4g} m at t = {t[k]:.6g} s (node {tips[j]}); "
          f"rods whose tip moved > 1 mm: {(deflection.max(axis=0) > 1e-3).sum()} of {len(ends) // 2 or len(ends)}")

    touch = np.flatnonzero(d["rod_contact"] > 0)
    if len(touch):
        print(f"rods touch each other in {len(touch)} of {len(t)} frames, first at t = {t[touch[0]]:.6g} s, "
              f"largest rod-rod penalty energy {d['rod_contact'].max():.4g} J")
    else:
        print("rods never touch each other in the frames")

    ke0, ke1 = d["grain_kinetic"][0], d["grain_kinetic"][-1]
    vz = d["vp"][-1, :, 2].mean()
    vy0, vy1 = d["vp"][0, :, 1].mean(), d["vp"][-1, :, 1].mean()
    print(f"bead kinetic energy: {ke0:.5g} J -> {ke1:.5g} J ({ke1 / ke0:.3f} of the initial); "
          f"mean velocity y {vy0:.4g} -> {vy1:.4g} m/s, mean vertical velocity at the end {vz:.4g} m/s")
    e = d["total"]
    if e[0] != 0:
        print(f"energy balance: max |total - total(0)| / total(0) = {np.abs(e - e[0]).max() / abs(e[0]):.3g}")

    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
        ax[0].plot(t * 1e3, deflection.max(axis=1) * 1e3)
        ax[0].set_ylabel("largest tip deflection [mm]")
        ax[1].plot(t * 1e3, d["grain_kinetic"], label="beads")
        ax[1].set_ylabel("bead kinetic energy [J]")
        ax[2].plot(t * 1e3, d["rod_contact"], label="rod-rod")
        ax[2].plot(t * 1e3, d["grain_rod_contact"], label="grain-rod")
        ax[2].set_ylabel("penalty energy [J]")
        ax[2].set_xlabel("t [ms]")
        ax[2].legend()
        for x in ax:
            x.axvline(0.63, color="grey", lw=0.5)  # the paper's first hit
            x.grid(alpha=0.3)
        fig.suptitle("6.2: beads through a field of rods")
        fig.tight_layout()
        fig.savefig(a.png, dpi=120)
        print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
