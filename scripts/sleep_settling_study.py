#!/usr/bin/env python3
"""Sleeping grains on the settling column (cases/02), sleep on ("auto") against off, one thread:

1. the settled bed at 0.8 s, from the same start: centre of mass and bed top (95th percentile
   of z + r), beside the spread of three packings (seeds 1, 2, 3, sleep off);
2. the settled bed of seed 1 (sleep off) continued from its 0.8 s checkpoint for another 0.8 s
   with sleep off and on, alternated, three rounds: CPU seconds (the program's user + system
   time, os.wait4; psy writes no /stats), medians;
3. a grain dropped onto the settled bed: the case with one more grain (listed first, released
   at 1.6 m, landing after 1.25 s) run with sleep off to 1.1 s, then continued to 1.6 s with
   sleep off and on from that same checkpoint. The bed's response from 5 ms before the landing
   to 0.2 s after it (the landing: the grain has lost half its fall speed): the peak
   displacement of a bed grain and the energy dissipated, each less that of the reference: the
   same runs with the grain released at 3 m (it lands after 1.6 s). The off bed creeps and
   compacts, and the potential energy it releases so is dissipated too.

    /usr/bin/python3 scripts/sleep_settling_study.py [OUT_DIR] [--drop-only]
    (writes cases/02_settling_column/sleep_study.csv; --drop-only: part 3 again, the other rows kept)

Every row of the CSV holds the command that produced it. Runs go two at a time (their CPU times
are their own).
"""
import csv as csv_module
import os
import re
import shutil
import sys
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

import runlib

CASE_DIR = os.path.join(runlib.ROOT, "cases", "02_settling_column")
CASE = os.path.join(CASE_DIR, "case.json")
ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
DROP_ONLY = "--drop-only" in sys.argv  # part 3 only; the CSV keeps the other rows
OUT = ARGS[0] if ARGS else "/tmp/sleep_study"
os.makedirs(OUT, exist_ok=True)
PSY = os.environ.get("PSY", os.path.join(runlib.BIN, "psy"))  # a copy, to rebuild meanwhile
ON, OFF = '"auto"', "false"


def rel(path):
    return os.path.relpath(path, runlib.ROOT) if path.startswith(runlib.ROOT) else os.path.basename(path)


def fresh(name, sets):
    out = os.path.join(OUT, name + ".h5")
    if os.path.exists(out):
        os.remove(out)
    return [PSY, CASE, "-o", out, "--threads", "1", "--quiet"] + runlib.set_args(sets), out


def restart(name, source, sets):
    out = os.path.join(OUT, name + ".h5")
    return ["cp", source, out, "&&", PSY, "--restart", out, "--threads", "1", "--quiet"] + runlib.set_args(sets), out


def execute(job):
    args, out = job
    if "&&" in args:  # the copy of the checkpoint it continues, then the run
        shutil.copy(args[1], args[2])
        args = args[args.index("&&") + 1:]
    code, text, cpu, wall, peak = runlib.run_command(args)
    if code != 0:
        raise SystemExit(" ".join(args) + "\n" + text)
    command = " ".join("build/bin/psy" if a == PSY else rel(a) if os.path.exists(a) else
                       "'%s'" % a if " " in a or '"' in a else a for a in job[0])
    return out, cpu, command


def run_all(jobs):
    with ThreadPoolExecutor(2) as pool:
        return list(pool.map(execute, jobs))


def bed(path, skip=0):
    with h5py.File(path, "r") as f:
        x = f["particles/position"][-1][skip:]
        r = f["particles/radius"][skip:]
    m = r ** 3
    return float((m * x[:, 2]).sum() / m.sum()), float(np.percentile(x[:, 2] + r, 95))


def cost_line(path):
    with h5py.File(path, "r") as f:
        c = f.attrs.get("cost", "")
    c = c.decode() if isinstance(c, bytes) else str(c)
    return c[c.find("sleeping"):]


def asleep_share(path):
    found = re.search(r"asleep \(([0-9.]+) %", cost_line(path))
    return float(found.group(1)) if found else 0.0


rows = []  # (run, quantity, value, command)
CSV = os.path.join(CASE_DIR, "sleep_study.csv")


def part(number):
    return not DROP_ONLY or number == 3


# 1. the bed, and the spread of three packings
names, jobs = [], []
if not part(1):
    with open(CSV) as f:
        rows = [(r["run"], r["quantity"], float(r["value"]), r["command"]) for r in csv_module.DictReader(f)
                if not r["run"].startswith("drop")]
if part(1):
    for seed in (1, 2, 3):
        for sleep in (ON, OFF):
            names.append((seed, sleep))
            jobs.append(fresh("bed_seed%d_%s" % (seed, "on" if sleep == ON else "off"),
                              {"/solver/sleep": sleep, "/particles/generate/seed": seed}))
    beds = {}
    for (seed, sleep), (path, cpu, command) in zip(names, run_all(jobs)):
        beds[(seed, sleep)] = (path, bed(path))
        name = os.path.basename(path)[:-3]
        rows += [(name, "cpu_s", cpu, command), (name, "centre_of_mass_m", bed(path)[0], command),
                 (name, "bed_top_m", bed(path)[1], command), (name, "grain_steps_asleep_pct", asleep_share(path), command)]
        print(name, "cpu %.2f s, com %.6f m, top %.6f m;" % ((cpu,) + bed(path)), cost_line(path), flush=True)
    com_off = [beds[(s, OFF)][1][0] for s in (1, 2, 3)]
    top_off = [beds[(s, OFF)][1][1] for s in (1, 2, 3)]
    for seed in (1, 2, 3):
        (c_on, t_on), (c_off, t_off) = beds[(seed, ON)][1], beds[(seed, OFF)][1]
        print("seed %d: centre of mass on/off %+.3f %%, bed top %+.3f %%" %
              (seed, 100 * (c_on / c_off - 1), 100 * (t_on / t_off - 1)))
        rows += [("bed_seed%d" % seed, "centre_of_mass_on_off_pct", 100 * (c_on / c_off - 1), "from the rows above"),
                 ("bed_seed%d" % seed, "bed_top_on_off_pct", 100 * (t_on / t_off - 1), "from the rows above")]
    spread = (100 * (max(com_off) - min(com_off)) / np.mean(com_off), 100 * (max(top_off) - min(top_off)) / np.mean(top_off))
    print("spread of three packings (off): centre of mass %.3f %%, bed top %.3f %%" % spread)
    rows += [("packings_off", "centre_of_mass_spread_pct", spread[0], "seeds 1-3, from the rows above"),
             ("packings_off", "bed_top_spread_pct", spread[1], "seeds 1-3, from the rows above")]

    # 2. continuation for 0.8 s from the same settled bed, alternated, three rounds
    settled = beds[(1, OFF)][0]
    jobs, names = [], []
    for k in range(3):
        for sleep in (ON, OFF):
            names.append(sleep)
            jobs.append(restart("continue_%s_%d" % ("on" if sleep == ON else "off", k), settled,
                                {"/time/end": 1.6, "/solver/sleep": sleep}))
    cont = {ON: [], OFF: []}
    for sleep, (path, cpu, command) in zip(names, run_all(jobs)):
        cont[sleep].append(cpu)
        name = os.path.basename(path)[:-3]
        rows += [(name, "cpu_s", cpu, command), (name, "grain_steps_asleep_pct", asleep_share(path), command)]
        print(name, "cpu %.2f s;" % cpu, cost_line(path), flush=True)
    ratio = np.median(cont[ON]) / np.median(cont[OFF])
    print("continuation 0.8 s: median CPU on %.2f s, off %.2f s: ratio %.3f" %
          (np.median(cont[ON]), np.median(cont[OFF]), ratio))
    rows.append(("continue", "cpu_on_off_ratio", ratio, "medians of the rows above"))

# 3. a grain dropped onto the settled bed, on and off from the same checkpoint; the reference:
# the same grain released at 3 m (it lands after 1.6 s), the same step (Eq. 37's estimate
# depends on the height of the fall)
bases = run_all([fresh(name, {"/solver/sleep": OFF, "/time/end": 1.1, "/time/dt": 7.2e-6,
                              "/particles/list": [{"position": [0.05, 0.05, z], "radius": 0.004}]})
                 for name, z in (("drop_base", 1.6), ("drop_reference_base", 3.0))])
for (path, cpu, command) in bases:
    rows.append((os.path.basename(path)[:-3], "cpu_s", cpu, command))
jobs = [restart("%s_%s" % (kind, "on" if s == ON else "off"), base[0],
                {"/time/end": 1.6, "/solver/sleep": s, "/time/output_interval": 0.002})
        for kind, base in (("drop", bases[0]), ("drop_reference", bases[1])) for s in (ON, OFF)]
done = run_all(jobs)
resp = {}
for k, sleep in enumerate((ON, OFF)):
    (path, cpu, command), (ref, ref_cpu, ref_command) = done[k], done[2 + k]
    with h5py.File(path, "r") as f, h5py.File(ref, "r") as g:
        times = f["time"][:]
        vz = f["particles/velocity"][:, 0, 2]
        kf = int(np.searchsorted(times, 1.1))
        land = float(times[kf + np.argmax(vz[kf:] > 0.5 * vz[kf])])  # lost half its fall speed
        k0 = int(np.searchsorted(times, land - 0.005))
        k1 = int(np.searchsorted(times, land + 0.2))
        x = f["particles/position"][k0:k1 + 1, 1:, :]
        y = g["particles/position"][k0:k1 + 1, 1:, :]
        d = f["energy/dissipated"][:] - g["energy/dissipated"][:]  # the response's share
    # the displacement the response adds to the bed's own creep (the reference's)
    peak = float(np.max(np.linalg.norm((x - x[0]) - (y - y[0]), axis=2)))
    energy = float(d[k1] - d[k0])
    resp[sleep] = (peak, energy)
    name = os.path.basename(path)[:-3]
    both = command + " ; " + ref_command
    rows += [(name, "landing_s", land, command), (name, "peak_displacement_m", peak, command),
             (name, "dissipated_by_response_J", energy, both), (name, "cpu_s", cpu, command),
             (os.path.basename(ref)[:-3], "cpu_s", ref_cpu, ref_command)]
    print(name, "cpu %.2f s, lands %.3f s, peak %.4g m, dissipated %.4g J more than the reference;" %
          (cpu, land, peak, energy), cost_line(path), flush=True)
dp, de = 100 * (resp[ON][0] / resp[OFF][0] - 1), 100 * (resp[ON][1] / resp[OFF][1] - 1)
print("drop: peak displacement on/off %+.2f %%, energy dissipated on/off %+.2f %%" % (dp, de))
rows += [("drop", "peak_on_off_pct", dp, "from the rows above"), ("drop", "dissipated_on_off_pct", de, "from the rows above")]

with open(CSV, "w", newline="") as f:
    out = csv_module.writer(f)
    out.writerow(["run", "quantity", "value", "command"])
    for r in rows:
        out.writerow([r[0], r[1], "%.6g" % r[2], r[3]])
print("wrote", rel(CSV))
