#!/usr/bin/python3
"""scripts/study.py end to end: a dt sweep of the elastic Hertz impact (cases/04_hertz_impact).

Run by CTest (label `cli`) as: test_study.py BIN_DIR. Checks one CSV row per run with its
costs, the fitted order of velocity-Verlet (2) from the convergence of the grain's velocity
history and of the energy drift, the Richardson order printed, and that runs which stop
(exit 1, a contact too stiff for the step) or blow up are rows, marked, with their message;
then a closed-form reference (the elastic rebound speed) for an @end quantity.
"""
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_common import expect, work_dir  # noqa: E402

BIN = os.path.abspath(sys.argv[1])
OUT = work_dir("study_test_")


dts = ["4e-6", "2e-6", "1e-6", "5e-7", "2.5e-7"]
p = subprocess.run(
    ["/usr/bin/python3", os.path.join(ROOT, "scripts", "study.py"),
     os.path.join(ROOT, "cases", "04_hertz_impact", "case.json"), "--bin", BIN,
     "--set", "/time/output_interval=4e-6", "--sweep", "/time/dt=" + ",".join(dts),
     "--family", "verlet", "--family", "stiff", "/materials/limestone/E=2e16",
     "--quantity", "particles/velocity:0", "--quantity", "energy/total",
     "--reference", "richardson", "--out", OUT],
    capture_output=True, text=True, timeout=120)
expect(p.returncode == 0, "study.py failed:\n" + p.stdout + p.stderr)
rows = list(csv.DictReader(open(os.path.join(OUT, "study.csv"))))
expect(len(rows) == 2 * len(dts), "%d rows" % len(rows))
expect([r["/time/dt"] for r in rows] == dts + dts, "swept values in order")
for r in rows:
    expect(float(r["cpu_s"]) > 0 and float(r["wall_s"]) > 0 and float(r["peak_mb"]) > 0, "costs")
verlet = [r for r in rows if r["family"] == "verlet"]
expect(all(r["outcome"] == "completed" and r["exit_status"] == "0" for r in verlet), "verlet runs complete")
expect([int(r["steps"]) for r in verlet] == [25, 50, 100, 200, 400], "steps attribute")

order = re.search(r"richardson particles/velocity:0: observed order ([0-9.]+)", p.stdout)
expect(order and abs(float(order.group(1)) - 2) < 0.1, "Richardson order: " + p.stdout)
for q in ("particles/velocity:0", "energy/total"):
    slope = re.search(r"%s, family verlet: fitted slope ([0-9.]+)" % q, p.stdout)
    expect(slope and abs(float(slope.group(1)) - 2) < 0.2, "fitted slope of %s: %s" % (q, p.stdout))

stiff = [r for r in rows if r["family"] == "stiff"]
stopped = [r for r in stiff if r["outcome"] == "stopped"]
expect(len(stopped) >= 1, "a stiff run stops: %s" % [r["outcome"] for r in stiff])
for r in stopped:
    # the energy guard (or, without it, psy's runaway check) stops the run with its reason
    expect(r["exit_status"] == "1" and ("energy blow-up" in r["stop_message"] or "diverged" in r["stop_message"]),
           "stop message: %s" % r)
expect(all(r["outcome"] in ("stopped", "blow-up") for r in stiff), "stiff runs are marked")
for name in ("work_precision.png", "convergence.png"):
    expect(os.path.getsize(os.path.join(OUT, name)) > 1000, name)

# A closed-form reference: grain 0 leaves at -5 m/s (elastic). @end compares the last frame.
p = subprocess.run(
    ["/usr/bin/python3", os.path.join(ROOT, "scripts", "study.py"),
     os.path.join(ROOT, "cases", "04_hertz_impact", "case.json"), "--bin", BIN,
     "--set", "/time/output_interval=4e-6", "--sweep", "/time/dt=4e-6,2e-6,1e-6",
     "--quantity", "particles/velocity:0@end", "--reference", "[-5, 0, 0]", "--out", OUT + "/value"],
    capture_output=True, text=True, timeout=60)
expect(p.returncode == 0, "study.py failed:\n" + p.stdout + p.stderr)
rows = list(csv.DictReader(open(os.path.join(OUT, "value", "study.csv"))))
errors = [float(r["error:particles/velocity:0@end"]) for r in rows]
expect(len(rows) == 3 and all(0 < e < 1e-3 for e in errors), "rebound errors %s" % errors)
print("ok: study")
