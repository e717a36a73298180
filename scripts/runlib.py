"""Runs the executables with --set overrides and reads back what a run says about itself.

Shared by the scripts that drive many runs (scripts/stability_map.py, the boundary tests in
tests/cli/test_stability_boundaries.py); Debian's python3 with h5py (/usr/bin/python3).

    r = run_case("case.json", {"/time/dt": 2e-5}, "out.h5")
    r.status, r.stop_message, r.path, r.limit("hertz_stiffness"), r.stat("pass_through")
    outcome(r)  # "ok", "energy blow-up", "stopped", "pass-through", "missed contact"

The run's own report is the source of every theoretical value: the step limits printed before
the first step are stored as the root attribute "step_limits" (psy/io/step_report.hpp), the
pass-through and deep-first-contact counts as /stats series (coupling/contact_watch.hpp), the
energy guard's stop as the "run stopped: energy blow-up ..." line on stderr (exit status 1).
"""
import json
import os
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin")

OUTCOMES = ["ok", "energy blow-up", "stopped", "pass-through", "missed contact"]


@dataclass
class RunResult:
    status: int                   # exit status (0 completed, 1 stopped, 2 bad input, 3 output)
    stop_message: str             # the "run stopped: ..." or "error: ..." text, "" when completed
    path: str                     # the result file
    stderr: str                   # stdout and stderr together
    warnings: list = field(default_factory=list)  # lines with "WARNING" or "warning:"
    cpu_seconds: float = 0.0      # user + sys of the child
    wall_seconds: float = 0.0
    limits: dict = field(default_factory=dict)    # step_limits attribute by key
    stats: dict = field(default_factory=dict)     # last value of every /stats series
    energy_total: np.ndarray = None               # /energy/total over the frames
    attrs: dict = field(default_factory=dict)

    def limit(self, key):
        """The step limit `key` (dict: limit, unit, value, ratio, stability, name) or None."""
        return self.limits.get(key)

    def stat(self, name, default=0.0):
        return self.stats.get(name, default)

    def energy_error(self):
        """max |E - E0| / E0 over the frames of /energy/total (E0 its first value), or None."""
        e = self.energy_total
        if e is None or len(e) < 2 or not e[0] > 0:
            return None
        return float(np.max(np.abs(e - e[0])) / e[0])


def set_args(overrides):
    """--set arguments for a dict {pointer: value} or a list of "PTR=VALUE" strings."""
    items = overrides.items() if isinstance(overrides, dict) else (o.split("=", 1) for o in overrides)
    args = []
    for ptr, value in items:
        text = value if isinstance(value, str) else json.dumps(value)
        args += ["--set", f"{ptr}={text}"]
    return args


def run_case(case, overrides, out, program="giraffe", extra=(), bin_dir=BIN):
    """Runs `program` on `case` with the overrides, writing `out`; never raises on a failed run.
    CPU seconds are the child's own (os.wait4), so concurrent runs do not mix."""
    cmd = [os.path.join(bin_dir, program), case, "-o", out, "--threads", "1"] + set_args(overrides)
    cmd += list(extra)
    start = time.monotonic()
    with tempfile.TemporaryFile("w+") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, text=True)
        _, wait_status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(wait_status)
        log.seek(0)
        text = log.read()
    wall = time.monotonic() - start
    stop = ""
    for line in text.splitlines():
        for tag in ("run stopped: ", "error: ", "output error: "):
            if tag in line:
                stop = line.split(tag, 1)[1]
    r = RunResult(status=p.returncode, stop_message=stop, path=out, stderr=text,
                  warnings=[l for l in text.splitlines() if "WARNING" in l or "warning:" in l],
                  cpu_seconds=usage.ru_utime + usage.ru_stime, wall_seconds=wall)
    if os.path.exists(out):
        try:
            with h5py.File(out, "r") as f:
                r.attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
                if "step_limits" in r.attrs:
                    r.limits = {l["key"]: l for l in json.loads(r.attrs["step_limits"])}
                frames = len(f["time"])
                if "stats" in f and frames > 0:
                    r.stats = {k: float(f["stats"][k][frames - 1]) for k in f["stats"]}
                if "energy/total" in f:
                    r.energy_total = np.array(f["energy/total"][:frames])
        except OSError:
            pass
    return r


def outcome(r):
    """(class, cause) of a run: the first that applies of
    energy blow-up (the energy guard stopped it), stopped (any other stop: divergence, Newton),
    pass-through (/stats/pass_through > 0), missed contact (/stats/deep_first_contact > 0), ok."""
    if r.status != 0:
        if r.stop_message.startswith("energy blow-up"):
            return "energy blow-up", r.stop_message
        return "stopped", r.stop_message
    if r.stat("pass_through") > 0:
        return "pass-through", "%d grains crossed a rod's axis" % r.stat("pass_through")
    if r.stat("deep_first_contact") > 0:
        return "missed contact", "%d pairs first seen deeper than the smaller radius" % r.stat(
            "deep_first_contact")
    return "ok", ""


def parse_range(text):
    """Values of an axis: "a,b,c" (a list), "lo:hi:n" (n linear), "lo:hi:n:log" (n logarithmic)."""
    if ":" in text:
        parts = text.split(":")
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) > 3 and parts[3] == "log":
            return list(np.geomspace(lo, hi, n))
        return list(np.linspace(lo, hi, n))
    return [float(v) for v in text.split(",")]
