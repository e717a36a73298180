#!/usr/bin/env python3
"""Example 6.1: the grain's rebound against the rod's mesh, for each grain-rod geometry.

Runs cases/paper/6.1_elastic (or --case) with N quadratic elements for every N of --elements
and every geometry of --geometry ("surface", "node_spheres"), one thread each, and writes
mesh_rebound.csv into the case folder: geometry, elements, the grain's final velocity (y, z) and
speed, the number of grain-rod contact steps, CPU seconds, and the command of the row.

Usage: /usr/bin/python3 scripts/paper_6_1_mesh.py [--case DIR] [--elements 10,20,40,80]
           [--geometry surface,node_spheres]
"""
import argparse
import csv
import os
import subprocess
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=os.path.join(ROOT, "cases/paper/6.1_elastic"))
    ap.add_argument("--elements", default="10,20,40,80")
    ap.add_argument("--geometry", default="surface,node_spheres")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/bin/giraffe"))
    a = ap.parse_args()
    case = os.path.join(os.path.abspath(a.case), "case.json")
    work = tempfile.mkdtemp(prefix="mesh61_")
    rows = []
    for geometry in a.geometry.split(","):
        for n in (int(v) for v in a.elements.split(",")):
            sets = [f"/rods/0/elements={n}", f'/contact/grain_rod/geometry="{geometry}"']
            out = os.path.join(work, f"{geometry}_{n}.h5")
            cmd = [a.bin, case, "--threads", "1", "--quiet", "-o", out]
            for s in sets:
                cmd += ["--set", s]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            with h5py.File(out, "r") as f:
                v = f["particles/velocity"][-1][0]
                k = len(f["time"]) - 1
                cpu = float(f["stats/step_cpu_seconds"][k])
                contacts = int(f["stats/active_contacts"][k])
            shown = " ".join(f"--set '{s}'" for s in sets)
            rows.append({"geometry": geometry, "elements": n, "final_vy_m_per_s": f"{v[1]:.3f}",
                         "final_vz_m_per_s": f"{v[2]:.3f}", "rebound_speed_m_per_s": f"{np.linalg.norm(v):.3f}",
                         "grain_rod_contacts_summed_over_steps": contacts, "cpu_s": f"{cpu:.2f}",
                         "command": f"build/bin/giraffe {os.path.relpath(case, ROOT)} --threads 1 {shown}"})
            print(geometry, n, rows[-1]["rebound_speed_m_per_s"], flush=True)
    table = os.path.join(os.path.dirname(case), "mesh_rebound.csv")
    with open(table, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("wrote", table)


if __name__ == "__main__":
    main()
