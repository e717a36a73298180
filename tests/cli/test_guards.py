#!/usr/bin/python3
"""The guards (cases/README.md, Guards) end to end, and the stability boundaries measured against theory.

Run by CTest (label `cli`) as: test_guards.py BIN_DIR TEST_NAME
  silent_failures   the two runs that used to finish silently (tests/data/unstable_*.json,
                    grain_through_rod.json) warn before the first step and stop with exit 1
  guard_setting     /solver/energy_guard: a number, false, "off"; a bad value is exit 2
  hertz_boundary    explicit DEM, pair and wall impact (cases/20-21): at the largest stable
                    dt, omega dt at the largest Hertz stiffness reached is within 10 % of
                    2 (sqrt(1 + xi^2) - xi), xi = 0 and 0.3
  spring_boundary   grain-rod penalty spring (cases/22): the measured limit within 10 % of
                    2 sqrt(m*/eps_n) / sqrt(2) (two springs)
  pass_through      grain-rod pass-through (cases/23): the measured speed within 10 % of
                    1/2 m* v^2 = 1/2 eps_n (R + r)^2, counted in /stats/pass_through
Coarse grids: seconds each. Needs Debian's python3-h5py (so /usr/bin/python3).
"""
import math
import os
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import runlib  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_common import expect, work_dir  # noqa: E402

BIN = os.path.abspath(sys.argv[1])
WORK = work_dir("guards_test_")


def run(case, overrides, program="giraffe", name="run"):
    return runlib.run_case(program, os.path.join(ROOT, case), overrides, os.path.join(WORK, name + ".h5"),
                           bin_dir=BIN)


def stops_with_warning(r, limit_name):
    lines = r.stderr.splitlines()
    first_warning = next((k for k, l in enumerate(lines) if "stability: WARNING" in l), None)
    stop = next((k for k, l in enumerate(lines) if "run stopped: energy blow-up" in l), None)
    expect(first_warning is not None and limit_name in lines[first_warning],
           "a warning naming the %s limit before the first step:\n%s" % (limit_name, r.stderr))
    expect(r.exit_status == 1 and stop is not None and stop > first_warning,
           "exit 1 with the energy guard's message, got %d:\n%s" % (r.exit_status, r.stderr))
    msg = lines[stop]
    for part in ("at step", "t = ", "x the energy scale", "likely cause", limit_name):
        expect(part in msg, "%r in the stop message: %s" % (part, msg))
    with h5py.File(r.result, "r") as f:
        expect(f.attrs["status"] in (b"stopped", "stopped") and len(f["time"]) >= 1,
               "frames kept, status stopped")


def test_silent_failures():
    for dt in (3e-5, 4e-5):
        r = run("tests/data/unstable_limestone_pair.json", {"/time/dt": dt}, "psy", "limestone")
        stops_with_warning(r, "Hertz stiffness")
    r = run("tests/data/grain_through_rod.json", {"/time/dt": 2e-5}, "giraffe", "rod")
    stops_with_warning(r, "grain-rod penalty spring")
    # At "dt": "auto" both run through without a warning.
    for case, program in (("tests/data/unstable_limestone_pair.json", "psy"),
                          ("tests/data/grain_through_rod.json", "giraffe")):
        r = run(case, {}, program, "auto")
        expect(r.exit_status == 0 and not [w for w in r.warnings if "stability" in w],
               "%s at auto: exit %d, %s" % (case, r.exit_status, r.warnings))


def test_guard_setting():
    case = "tests/data/unstable_limestone_pair.json"
    for off in (False, "off"):
        r = run(case, {"/time/dt": 3e-5, "/solver/energy_guard": off}, "psy", "off")
        expect(r.exit_status == 0 and "energy guard off" in r.stderr, "guard off: %s" % r.stderr)
    r = run(case, {"/time/dt": 3e-5, "/solver/energy_guard": 1e9}, "psy", "high")
    expect(r.exit_status == 0, "threshold 1e9 lets it run: %s" % r.stderr)
    r = run(case, {"/solver/energy_guard": "sometimes"}, "psy", "bad")
    expect(r.exit_status == 2 and "/solver/energy_guard" in r.stderr, "bad value: %s" % r.stderr)


def peak_overlap(path, wall):
    with h5py.File(path, "r") as f:
        n = len(f["time"])
        x = f["particles/position"][:n]
        r = f["particles/radius"][:]
    if wall:
        return float((r[0] - x[:, 0, 2]).max())
    return float((r[0] + r[1] - np.linalg.norm(x[:, 1] - x[:, 0], axis=1)).max())


def hertz_scan(case, xi_ptr, xi, wall):
    """omega dt at the largest Hertz stiffness reached, for the largest dt below the first
    blow-up (dt / t_c from 0.30 by 0.02), and the damped bound."""
    probe = run(case, {}, "psy", "probe")
    t_c = probe.limit("hertz_contact_time")["limit"]
    with h5py.File(probe.result, "r") as f:
        import json
        c = json.loads(f.attrs["case"])
    mat = list(c["materials"].values())[0]
    r0 = c["particles"]["list"][0]["radius"]
    m = mat["density"] * 4 / 3 * math.pi * r0 ** 3
    if wall:
        E, r_eff, m_eff = mat["E"] / (1 - mat["nu"] ** 2), r0, m
    else:
        E, r_eff, m_eff = mat["E"] / (2 * (1 - mat["nu"] ** 2)), r0 / 2, m / 2
    last_ok = None
    for k in range(18):
        dt = (0.30 + 0.02 * k) * t_c
        r = run(case, {xi_ptr: xi, "/time/dt": dt, "/time/output_interval": dt}, "psy", "scan")
        if runlib.outcome(r)[0] != "ok":
            break
        last_ok = (dt, peak_overlap(r.result, wall))
    expect(last_ok is not None and k > 0, "%s xi %g: a stable run and a blow-up in the scan" % (case, xi))
    dt, delta = last_ok
    omega = math.sqrt(2 * math.sqrt(r_eff) * E * math.sqrt(delta) / m_eff)
    return omega * dt, 2 * (math.sqrt(1 + xi * xi) - xi), dt / t_c


def test_hertz_boundary():
    for case, ptr, wall in (("cases/20_stability_hertz_pair/case.json", "/contact/grain_grain/damping_ratio", False),
                            ("cases/21_stability_hertz_wall/case.json", "/contact/grain_wall/damping_ratio", True)):
        for xi in (0.0, 0.3):
            measured, bound, ratio = hertz_scan(case, ptr, xi, wall)
            print("%s xi %.1f: largest stable dt = %.2f t_c, omega dt at the largest stiffness "
                  "reached %.3f, theory %.3f (%+.1f %%)" % (os.path.basename(os.path.dirname(case)),
                                                            xi, ratio, measured, bound,
                                                            100 * (measured / bound - 1)))
            expect(abs(measured / bound - 1) < 0.10, "within 10 %")


def boundary(case, ptr, values, overrides, name):
    """The midpoint between the last ok value and the first that is not, and that outcome."""
    last_ok = None
    for v in values:
        r = run(case, {**overrides, ptr: v}, "giraffe", name)
        cls = runlib.outcome(r)[0]
        if cls != "ok":
            expect(last_ok is not None, "%s: the first value %g already fails (%s)" % (case, v, cls))
            return 0.5 * (last_ok + v), cls, r
        last_ok = v
    raise AssertionError("%s: no failure up to %g" % (case, values[-1]))


def test_spring_boundary():
    case = "cases/22_stability_penalty_spring/case.json"
    for eps in (1e4, 1e6):
        probe = run(case, {"/contact/grain_rod/penalty": eps}, "giraffe", "probe")
        theory = probe.limit("grain_rod_spring")["limit"] / math.sqrt(2)  # two springs
        dts = [theory * (0.80 + 0.04 * k) for k in range(11)]
        dt, cls, _ = boundary(case, "/time/dt", dts, {"/contact/grain_rod/penalty": eps}, "spring")
        print("eps_n %g: measured limit %.4g s (%s above), theory 2 sqrt(m*/eps_n)/sqrt(2) = %.4g s "
              "(%+.1f %%)" % (eps, dt, cls, theory, 100 * (dt / theory - 1)))
        expect(cls == "energy blow-up" and abs(dt / theory - 1) < 0.10, "within 10 %")


def test_pass_through():
    case = "cases/23_stability_pass_through/case.json"
    for eps in (1e4, 1e6):
        probe = run(case, {"/contact/grain_rod/penalty": eps}, "giraffe", "probe")
        theory = probe.limit("pass_through")["limit"]
        speeds = [-theory * (0.80 + 0.05 * k) for k in range(9)]
        v, cls, r = boundary(case, "/particles/list/0/velocity/1", speeds,
                             {"/contact/grain_rod/penalty": eps}, "pass")
        print("eps_n %g: measured pass-through speed %.4g m/s, theory (R + r) sqrt(eps_n/m*) = "
              "%.4g m/s (%+.1f %%)" % (eps, -v, theory, 100 * (-v / theory - 1)))
        expect(cls == "pass-through" and abs(-v / theory - 1) < 0.10, "within 10 %")
        expect(r.stat("pass_through") >= 1 and any("pass-through" in w for w in r.warnings),
               "counted in /stats and warned: %s" % r.warnings)


if __name__ == "__main__":
    globals()["test_" + sys.argv[2]]()
    print("ok:", sys.argv[2])
