#!/usr/bin/python3
"""Hertz impact work-precision chart, psy against LIGGGHTS (cases/04_hertz_impact).

  scripts/chart_hertz_impact.py [--repeat 3] [--out cases/04_hertz_impact] [--bin build/bin]

Two identical elastic spheres meet head-on (Chung & Ooi 2011, test 1 style). dt sweeps from
t_c/5 to t_c/500; both codes write every step, and the same post-processing measures the
contact time (zero crossings of the overlap, interpolated linearly between steps), the peak
overlap (parabola through the largest overlap and its neighbours) and the rebound speed (at
the end, after separation). Errors are relative to Hertz (Johnson 1985):
  delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
  t_c = 2 delta_max / v * Int_0^1 (1 - x^(5/2))^(-1/2) dx = 2.9432 delta_max / v,
  rebound speed = incoming speed (elastic).
Cost: CPU seconds (user + sys) of each process, the median of --repeat runs; serial.
LIGGGHTS (Debian `liggghts`, Hertz without damping: coefficientRestitution 1, no friction)
gets its input written here. Writes OUT/hertz_impact.csv and OUT/hertz_impact.png.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runlib  # noqa: E402

CASE = os.path.join(runlib.ROOT, "cases", "04_hertz_impact", "case.json")
FRACTIONS = [5, 10, 20, 50, 100, 200, 500]

LIGGGHTS_INPUT = """\
# Elastic head-on impact of two spheres (written by scripts/chart_hertz_impact.py)
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
hard_particles  yes
region          box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
create_box      1 box
neighbor        0.002 bin
neigh_modify    delay 0
fix             m1 all property/global youngsModulus peratomtype {E}
fix             m2 all property/global poissonsRatio peratomtype {nu}
fix             m3 all property/global coefficientRestitution peratomtypepair 1 1.0
fix             m4 all property/global coefficientFriction peratomtypepair 1 0.0
pair_style      gran model hertz tangential history
pair_coeff      * *
create_atoms    1 single {x0} 0 0 units box
create_atoms    1 single {x1} 0 0 units box
set             atom 1 diameter {d} density {rho} vx {v0}
set             atom 2 diameter {d} density {rho} vx {v1}
timestep        {dt}
fix             integ all nve/sphere
dump            d all custom 1 {dump} id x vx
dump_modify     d sort id format "%d %.16e %.16e"
thermo_modify   lost error
run             {steps}
"""


def hertz(case):
    """Closed-form contact time, peak overlap and rebound (relative) speed of the case."""
    mat = next(iter(case["materials"].values()))
    a, b = case["particles"]["list"]
    r, E, nu, rho = a["radius"], mat["E"], mat["nu"], mat["density"]
    m_star = rho * 4.0 / 3.0 * math.pi * r ** 3 / 2.0
    r_star, e_star = r / 2.0, E / (2.0 * (1.0 - nu ** 2))
    v = abs(a["velocity"][0] - b["velocity"][0])
    delta = (15.0 * m_star * v ** 2 / (16.0 * e_star * math.sqrt(r_star))) ** 0.4
    integral = math.gamma(1.4) * math.gamma(0.5) / math.gamma(0.9)  # Int_0^1 (1 - x^2.5)^-1/2
    return {"contact_time": 2.0 * integral * delta / v, "peak_overlap": delta, "rebound_speed": v}


def measure(times, x0, x1, v0, v1, radius):
    """Contact time, peak overlap and final relative speed from per-step histories."""
    overlap = 2.0 * radius - (x1 - x0)
    inside = np.nonzero(overlap > 0)[0]
    if len(inside) == 0 or inside[0] == 0 or inside[-1] == len(times) - 1:
        return None

    def crossing(i, j):  # overlap changes sign between frames i and j
        return times[i] + (times[j] - times[i]) * overlap[i] / (overlap[i] - overlap[j])

    start = crossing(inside[0] - 1, inside[0])
    end = crossing(inside[-1], inside[-1] + 1)
    k = int(np.argmax(overlap))
    peak = overlap[k]
    if 0 < k < len(times) - 1:
        ym, y0, yp = overlap[k - 1], overlap[k], overlap[k + 1]
        h0, h1 = times[k] - times[k - 1], times[k + 1] - times[k]
        if abs(h0 - h1) < 1e-6 * h0 and (ym - 2 * y0 + yp) < 0:
            peak = y0 - (yp - ym) ** 2 / (8.0 * (yp - 2 * y0 + ym))
    return {"contact_time": end - start, "peak_overlap": peak, "rebound_speed": abs(v1[-1] - v0[-1])}


def psy_run(case, dt, steps, work, repeat, bin_dir):
    out = os.path.join(work, "psy.h5")
    overrides = {"/time/dt": repr(dt), "/time/output_interval": repr(dt), "/time/end": repr(steps * dt)}
    outcomes = [runlib.run_case("psy", CASE, overrides, out, bin_dir) for _ in range(repeat)]
    if outcomes[0].exit_status != 0:
        return outcomes, None
    with h5py.File(out, "r") as f:
        n = f["time"].shape[0]
        t, x, v = f["time"][:], f["particles/position"][:n, :, 0], f["particles/velocity"][:n, :, 0]
    return outcomes, measure(t, x[:, 0], x[:, 1], v[:, 0], v[:, 1], case["particles"]["list"][0]["radius"])


def liggghts_run(case, dt, steps, work, repeat, _):
    mat = next(iter(case["materials"].values()))
    a, b = case["particles"]["list"]
    dump = os.path.join(work, "lig.dump")
    path = os.path.join(work, "impact.in")
    with open(path, "w") as f:
        f.write(LIGGGHTS_INPUT.format(E=mat["E"], nu=mat["nu"], rho=mat["density"], d=2 * a["radius"],
                                      x0=a["position"][0], x1=b["position"][0], v0=a["velocity"][0],
                                      v1=b["velocity"][0], dt=repr(dt), steps=steps, dump=dump))
    runs = [runlib.run_command(["liggghts", "-in", path, "-log", "none", "-screen", "none", "-nocite"],
                               cwd=work) for _ in range(repeat)]
    if runs[0][0] != 0:
        return runs, None
    frames = []
    with open(dump) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            rows = [lines[k + 9 + i].split() for i in range(2)]
            frames.append((step * dt, float(rows[0][1]), float(rows[1][1]), float(rows[0][2]), float(rows[1][2])))
            k += 11
        else:
            k += 1
    t, x0, x1, v0, v1 = (np.array(c) for c in zip(*frames))
    return runs, measure(t, x0, x1, v0, v1, a["radius"])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--out", default=os.path.dirname(CASE))
    p.add_argument("--bin", help="folder of psy (default build/bin)")
    args = p.parse_args()
    with open(CASE) as f:
        case = json.load(f)
    exact = hertz(case)
    print("hertz: t_c = %.6g s, peak overlap %.6g m, rebound speed %.6g m/s" % (
        exact["contact_time"], exact["peak_overlap"], exact["rebound_speed"]))
    work = tempfile.mkdtemp(prefix="hertz_chart_")
    rows = []
    for n in FRACTIONS:
        dt = exact["contact_time"] / n
        steps = int(math.ceil(1.6 * exact["contact_time"] / dt)) + 2
        for code, runner in (("psy", psy_run), ("LIGGGHTS", liggghts_run)):
            runs, got = runner(case, dt, steps, work, args.repeat, args.bin)
            if code == "psy":
                cpu, wall, peak, status = ([getattr(o, c) for o in runs] for c in ("cpu_s", "wall_s", "peak_mb", "exit_status"))
            else:
                status, _, cpu, wall, peak = (list(c) for c in zip(*runs))
            row = {"code": code, "dt_fraction": n, "dt": dt, "steps": steps,
                   "cpu_s": statistics.median(cpu), "wall_s": statistics.median(wall),
                   "peak_mb": statistics.median(peak), "exit_status": status[0]}
            for q in exact:
                value = got[q] if got else float("nan")
                row[q] = value
                row["error:" + q] = abs(value - exact[q]) / exact[q]
            rows.append(row)
            print("hertz: %-8s dt = t_c/%-4d cpu %.3g s, errors %s" % (
                code, n, row["cpu_s"], " ".join("%s %.3g" % (q, row["error:" + q]) for q in exact)), flush=True)
    with open(os.path.join(args.out, "hertz_impact.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in r.items()})
    plot(rows, exact, os.path.join(args.out, "hertz_impact.png"))


def plot(rows, exact, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    for ax, q in zip(axes, exact):
        for code, style in (("psy", "o-"), ("LIGGGHTS", "s--")):
            mine = [r for r in rows if r["code"] == code and r["error:" + q] > 0]
            ax.loglog([r["cpu_s"] for r in mine], [r["error:" + q] for r in mine], style, label=code)
            for r in mine:
                ax.annotate("t_c/%d" % r["dt_fraction"], (r["cpu_s"], r["error:" + q]), fontsize=6,
                            textcoords="offset points", xytext=(3, 3))
        ax.set_xlabel("CPU time [s] (whole process, writing every step)")
        ax.set_ylabel("relative error of the " + q.replace("_", " "))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("Elastic Hertz impact of two limestone spheres at 10 m/s, dt = t_c/5 .. t_c/500")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
