"""Run one of the executables (psy, giraffe) on a case with --set overrides; collect the outcome.

Shared by every script that drives many runs: scripts/study.py, scripts/chart_hertz_impact.py,
scripts/stability_map.py and the tests in tests/cli/test_guards.py (Debian's python3 with h5py,
/usr/bin/python3).

    r = run_case("giraffe", "case.json", {"/time/dt": 2e-5}, "out.h5")
    r.exit_status, r.stop_message, r.cpu_s, r.limit("hertz_stiffness"), r.stat("pass_through")
    outcome(r)  # ("ok" | "energy blow-up" | "stopped" | "pass-through" | "missed contact", cause)

A run that fails is an outcome like any other, never an exception. The run's own report is the
source of every theoretical value: the step limits printed before the first step are the root
attribute "step_limits" (io/step_report.hpp), the pass-through and deep-first-contact counts
/stats series (coupling/contact_watch.hpp), the energy guard's stop the "run stopped: energy
blow-up ..." line (exit status 1).
"""
import json
import os
import re
import signal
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
class Outcome:
    exit_status: int      # 0 completed, 1 stopped, 2 bad input, 3 output error, < 0 signal
    stop_message: str     # the "run stopped: ..." or "error: ..." text, "" when completed
    cpu_s: float          # user + sys of the child
    wall_s: float
    peak_mb: float        # peak resident memory of the program (/usr/bin/time %M)
    steps: int            # root attribute "steps" (0 if the file has none)
    newton_iterations: int  # from the root attribute "cost" (0 for psy runs)
    status: str           # root attribute "status": completed, stopped, running, or "" (no file)
    result: str           # path of the result file
    stderr: str = field(repr=False, default="")   # stdout and stderr of the run together
    warnings: list = field(default_factory=list)  # lines with "WARNING" or "warning:"
    limits: dict = field(default_factory=dict)    # step_limits attribute by key
    stats: dict = field(default_factory=dict)     # last value of every /stats series
    energy_total: np.ndarray = None               # /energy/total over the frames
    attrs: dict = field(default_factory=dict)     # every root attribute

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


def program_for(case):
    """giraffe runs any case; psy only cases without rods (it is the faster choice there)."""
    return "giraffe" if case.get("rods") else "psy"


def newton_iterations(cost):
    """Newton iterations from the `cost` attribute ("... N Newton iterations ...")."""
    m = re.search(r"(\d+) Newton iterations", cost or "")
    return int(m.group(1)) if m else 0


def set_args(overrides):
    """--set arguments for a dict {pointer: value} or a list of "PTR=VALUE" strings; a string
    value is passed as written (the executable parses it as JSON, else takes it as a string)."""
    items = overrides.items() if isinstance(overrides, dict) else (o.split("=", 1) for o in overrides)
    args = []
    for ptr, value in items:
        text = value if isinstance(value, str) else json.dumps(value)
        args += ["--set", "%s=%s" % (ptr, text)]
    return args


def run_command(args, cwd=None, timeout=None):
    """Run `args`; (exit status, stdout and stderr, CPU s (user + sys), wall s, peak MB).

    CPU and wall come from os.wait4 on the child, so concurrent runs do not mix. The peak memory
    comes from /usr/bin/time wrapped around it: a child forked from Python keeps Python's
    resident size as the start of its ru_maxrss (~45 MB with h5py loaded), the program forked
    by `time` does not.
    """
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    with tempfile.TemporaryFile() as log, tempfile.NamedTemporaryFile("r") as peak:
        start = time.perf_counter()
        child = subprocess.Popen(["/usr/bin/time", "-q", "-f", "%M", "-o", peak.name] + list(args),
                                 stdout=log, stderr=subprocess.STDOUT, env=env, cwd=cwd,
                                 start_new_session=True)
        deadline = None if timeout is None else start + timeout
        killed = False
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG if deadline else 0)
            if pid:
                break
            if time.perf_counter() > deadline:
                os.killpg(child.pid, signal.SIGKILL)  # time and the program under it
                killed, deadline = True, None
            time.sleep(0.01)
        wall = time.perf_counter() - start
        log.seek(0)
        text = log.read().decode(errors="replace")
        peak_text = peak.read().split()
    if killed:
        text += "\nkilled after the timeout of %g s\n" % timeout
    peak_mb = float(peak_text[-1]) / 1024.0 if peak_text and peak_text[-1].isdigit() else float("nan")
    return os.waitstatus_to_exitcode(status), text, usage.ru_utime + usage.ru_stime, wall, peak_mb


def _read_result(path, r):
    """Fills the result file's part of `r` (a file that does not open leaves it empty)."""
    try:
        with h5py.File(path, "r") as f:
            r.attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
            r.steps = int(r.attrs.get("steps", 0))
            r.newton_iterations = newton_iterations(r.attrs.get("cost", ""))
            r.status = r.attrs.get("status", "")
            if "step_limits" in r.attrs:
                r.limits = {l["key"]: l for l in json.loads(r.attrs["step_limits"])}
            frames = len(f["time"]) if "time" in f else 0
            if "stats" in f and frames > 0:
                r.stats = {k: float(f["stats"][k][frames - 1]) for k in f["stats"]}
            if "energy/total" in f:
                r.energy_total = np.array(f["energy/total"][:frames])
    except (OSError, KeyError):
        pass


def run_case(program, case_file, overrides, result, bin_dir=None, threads=1, timeout=None, extra=()):
    """Run `program` on `case_file` with `overrides` ({pointer: value} or ["PTR=VALUE"]) and
    `extra` arguments, writing `result`."""
    bin_dir = bin_dir or BIN
    args = [os.path.join(bin_dir, program), case_file, "-o", result, "--threads", str(threads)]
    args += set_args(overrides) + list(extra)
    if os.path.exists(result):
        os.remove(result)
    code, text, cpu, wall, peak = run_command(args, timeout=timeout)
    message = ""
    if code != 0:
        for line in text.splitlines():
            for tag in ("run stopped: ", "error: ", "output error: "):
                if tag in line:
                    message = line.split(tag, 1)[1]
        lines = [l for l in text.splitlines() if l.strip()]
        if not message:
            message = lines[-1] if lines else "killed by signal %d" % -code
    r = Outcome(code, message, cpu, wall, peak, 0, 0, "", result, text,
                warnings=[l for l in text.splitlines() if "WARNING" in l or "warning:" in l])
    if os.path.exists(result):
        _read_result(result, r)
    return r


def outcome(r):
    """(class, cause) of a run: the first that applies of
    energy blow-up (the energy guard stopped it), stopped (any other stop: divergence, Newton),
    pass-through (/stats/pass_through > 0), missed contact (/stats/deep_first_contact > 0), ok."""
    if r.exit_status != 0:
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
