#!/usr/bin/env python3
"""The sieve's retained fraction against the screen's mesh, for each grain-rod geometry.

Runs the case (default cases/paper/6.3_sieve_gravity_sample2) with N quadratic elements per rod
for every N of --elements, the welds moved to the crossing nodes of that mesh (N a multiple of
the 20 gaps: one, two, three... elements per 0.077 m gap), for every grain-rod geometry of
--geometry ("surface": the tube around each element's centreline; "node_spheres": Sect. 4's
spheres on the nodes) and every packing seed of --seeds. One thread per run, --jobs runs at a
time. Writes into the case folder:
  mesh_study.csv  one row per run: geometry, elements per rod, seed, eps_n, CPU seconds of the
                  steps, grain-rod contacts per step, retained fraction at 5 s, 10 s and the
                  end, and the command that reproduces the row;
  mesh_study.png  retained fraction at 5 s and 10 s against elements per rod, one line per
                  geometry through the seeds' mean, each seed a point.
Rows already in mesh_study.csv for the same run are kept (their run is not repeated), so the
study can be extended one mesh at a time. Not a CI gate: each run takes minutes.

Usage: /usr/bin/python3 scripts/sieve_mesh_study.py [--case DIR] [--end T]
           [--geometry surface,node_spheres] [--elements 20,40,60] [--seeds 1,2,3]
           [--penalty P] [--jobs 2] [--results DIR]
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sieve_retained import retained  # noqa: E402

import h5py  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIELDS = ["geometry", "elements_per_rod", "seed", "penalty_n_per_m", "end_s", "cpu_s",
          "grain_rod_contacts_per_step", "retained_5s_percent", "retained_10s_percent",
          "retained_end_percent", "command"]


def remeshed(case, elements, geometry, seed, penalty):
    """The case with `elements` per rod, its welds on the same crossings, the geometry and seed."""
    old = {r["name"]: r["elements"] for r in case["rods"]}
    for r in case["rods"]:
        r["elements"] = elements
    for joint in case.get("joints", []):
        for member in joint["weld"]:
            scaled = member["node"] * elements
            if scaled % old[member["rod"]]:
                sys.exit(f"{elements} elements per rod: weld node {member['node']} of rod "
                         f"{member['rod']} is not a node of that mesh")
            member["node"] = scaled // old[member["rod"]]
    law = case.setdefault("contact", {}).setdefault("grain_rod", {})
    law["geometry"] = geometry
    if penalty is not None:
        law["penalty"] = penalty
    case["particles"]["generate"]["seed"] = seed
    return case


def at(t, frac, when):
    return 100 * frac[np.searchsorted(t, when - 1e-9)] if t[-1] >= when - 1e-9 else float("nan")


def run(spec, a, base, results):
    geometry, elements, seed = spec
    name = f"{geometry}_e{elements}_s{seed}"
    case = remeshed(json.loads(json.dumps(base)), elements, geometry, seed, a.penalty)
    case_file = os.path.join(results, name + ".json")
    with open(case_file, "w") as f:
        json.dump(case, f, indent=1)
    result = os.path.join(results, name + ".h5")
    if not os.path.exists(result):
        cmd = [a.bin, case_file, "--threads", "1", "--quiet", "-o", result]
        if a.end is not None:
            cmd += ["--set", f"/time/end={a.end}"]
        with open(os.path.join(results, name + ".log"), "w") as log:
            subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=False)
    t, frac, _ = retained(result)
    with h5py.File(result, "r") as f:
        k = len(f["time"]) - 1
        cpu = float(f["stats/step_cpu_seconds"][k])
        contacts = float(f["stats/active_contacts"][k]) / max(1, int(f.attrs["steps"]))
    command = (f"scripts/sieve_mesh_study.py --case {os.path.relpath(a.case, ROOT)} --geometry {geometry} "
               f"--elements {elements} --seeds {seed}" + (f" --end {a.end:g}" if a.end is not None else "")
               + (f" --penalty {a.penalty:g}" if a.penalty is not None else ""))
    return {"geometry": geometry, "elements_per_rod": elements, "seed": seed,
            "penalty_n_per_m": f"{case['contact']['grain_rod'].get('penalty', 'auto')}",
            "end_s": f"{t[-1]:.3g}", "cpu_s": f"{cpu:.1f}", "grain_rod_contacts_per_step": f"{contacts:.0f}",
            "retained_5s_percent": f"{at(t, frac, 5.0):.2f}", "retained_10s_percent": f"{at(t, frac, 10.0):.2f}",
            "retained_end_percent": f"{100 * frac[-1]:.2f}", "command": command}


def chart(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    styles = {"surface": ("tab:blue", "o"), "node_spheres": ("tab:red", "s")}
    for ax, column, when in zip(axes, ["retained_5s_percent", "retained_10s_percent"], ["5 s", "10 s"]):
        for geometry in sorted({r["geometry"] for r in rows}):
            color, marker = styles.get(geometry, ("k", "x"))
            mine = [r for r in rows if r["geometry"] == geometry and r[column] != "nan"]
            meshes = sorted({int(r["elements_per_rod"]) for r in mine})
            if not meshes:
                continue
            values = [[float(r[column]) for r in mine if int(r["elements_per_rod"]) == n] for n in meshes]
            for n, v in zip(meshes, values):
                ax.plot([n] * len(v), v, marker, color=color, alpha=0.5)
            ax.plot(meshes, [np.mean(v) for v in values], "-", marker=marker, color=color,
                    label=f"{geometry} (mean of {max(len(v) for v in values)} packings)")
        ax.set_xlabel("quadratic elements per rod")
        ax.set_title(f"retained at {when}")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("grains retained on the screen [%]")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=os.path.join(ROOT, "cases/paper/6.3_sieve_gravity_sample2"))
    ap.add_argument("--end", type=float)
    ap.add_argument("--geometry", default="surface,node_spheres")
    ap.add_argument("--elements", default="20,40,60")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--penalty", type=float)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--results", help="folder for the cases and result files (default: a temporary one)")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/bin/giraffe"))
    a = ap.parse_args()
    a.case = os.path.abspath(a.case)
    results = a.results or tempfile.mkdtemp(prefix="sieve_mesh_")
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(a.case, "case.json")) as f:
        base = json.load(f)
    specs = [(g, int(n), int(s)) for g in a.geometry.split(",") for n in a.elements.split(",")
             for s in a.seeds.split(",")]
    table = os.path.join(a.case, "mesh_study.csv")
    rows = []
    if os.path.exists(table):
        with open(table) as f:
            rows = list(csv.DictReader(f))
    key = lambda r: (r["geometry"], int(r["elements_per_rod"]), int(r["seed"]), r["penalty_n_per_m"], r["end_s"])
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for row in pool.map(lambda s: run(s, a, base, results), specs):
            rows = [r for r in rows if key(r) != key(row)] + [row]
            print(",".join(str(row[k]) for k in FIELDS[:-1]), flush=True)
    rows.sort(key=lambda r: (r["geometry"], int(r["elements_per_rod"]), int(r["seed"])))
    with open(table, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    penalty = str(a.penalty if a.penalty is not None else base["contact"]["grain_rod"].get("penalty", "auto"))
    chart([r for r in rows if r["penalty_n_per_m"] == penalty], os.path.join(a.case, "mesh_study.png"))
    print(f"wrote {table} and mesh_study.png (runs in {results})")


if __name__ == "__main__":
    main()
