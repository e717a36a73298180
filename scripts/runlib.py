"""Run one of the executables (psy, giraffe) on a case with --set overrides; collect the outcome.

Used by scripts/study.py and scripts/chart_hertz_impact.py. `run_case` returns an `Outcome`:
the exit status, the stop message of a run that stopped (exit 1, "run stopped: ..." on
stderr), the child's CPU seconds (user + sys from os.wait4), wall seconds, peak resident memory
(ru_maxrss, through /usr/bin/time), and the root attributes of the result file (steps, status,
Newton iterations parsed from the `cost` attribute). `run_command` does the same for any
program (LIGGGHTS). A run that fails is an outcome like any other, never an exception: the
caller decides what to do with it.
"""
import os
import re
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@dataclass
class Outcome:
    exit_status: int
    stop_message: str     # "" unless the run stopped (exit 1) or could not run (exit 2, 3)
    cpu_s: float          # user + sys of the child
    wall_s: float
    peak_mb: float        # peak resident memory of the program (/usr/bin/time %M)
    steps: int            # root attribute "steps" (0 if the file has none)
    newton_iterations: int  # from the root attribute "cost" (0 for psy runs)
    status: str           # root attribute "status": completed, stopped, running, or "" (no file)
    result: str           # path of the result file
    stderr: str = field(repr=False, default="")


def program_for(case):
    """giraffe runs any case; psy only cases without rods (it is the faster choice there)."""
    return "giraffe" if case.get("rods") else "psy"


def _attribute(f, name, default):
    value = f.attrs.get(name, default)
    return value.decode() if isinstance(value, bytes) else value


def newton_iterations(cost):
    """Newton iterations from the `cost` attribute ("... N Newton iterations ...")."""
    m = re.search(r"(\d+) Newton iterations", cost or "")
    return int(m.group(1)) if m else 0


def run_command(args, cwd=None, timeout=None):
    """Run `args`; (exit status, stderr, CPU s (user + sys), wall s, peak MB) of the child.

    CPU and wall come from os.wait4 on the child. The peak memory comes from /usr/bin/time
    wrapped around it: a child forked from Python keeps Python's resident size as the start
    of its ru_maxrss (~45 MB with h5py loaded), the program forked by `time` does not.
    """
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    with tempfile.TemporaryFile() as err, tempfile.NamedTemporaryFile("r") as peak:
        start = time.perf_counter()
        child = subprocess.Popen(["/usr/bin/time", "-q", "-f", "%M", "-o", peak.name] + list(args),
                                 stdout=subprocess.DEVNULL, stderr=err, env=env, cwd=cwd,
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
        err.seek(0)
        stderr = err.read().decode(errors="replace")
        text = peak.read().split()
    if killed:
        stderr += "\nkilled after the timeout of %g s\n" % timeout
    peak_mb = float(text[-1]) / 1024.0 if text and text[-1].isdigit() else float("nan")
    return os.waitstatus_to_exitcode(status), stderr, usage.ru_utime + usage.ru_stime, wall, peak_mb


def run_case(program, case_file, overrides, result, bin_dir=None, threads=1, timeout=None):
    """Run `program` on `case_file` with `overrides` ({pointer: value}) writing `result`."""
    bin_dir = bin_dir or os.path.join(ROOT, "build", "bin")
    args = [os.path.join(bin_dir, program), "--quiet", "--threads", str(threads), "-o", result]
    for pointer, value in overrides.items():
        args += ["--set", "%s=%s" % (pointer, value)]
    args.append(case_file)
    if os.path.exists(result):
        os.remove(result)
    code, stderr, cpu, wall, peak = run_command(args, timeout=timeout)
    message = ""
    if code != 0:
        m = re.search(r"run stopped: (.*)", stderr)
        lines = [l for l in stderr.splitlines() if l.strip()]
        message = m.group(1) if m else (lines[-1] if lines else "killed by signal %d" % -code)
    steps, iterations, run_status = 0, 0, ""
    if os.path.exists(result):
        try:
            with h5py.File(result, "r") as f:
                steps = int(_attribute(f, "steps", 0))
                iterations = newton_iterations(_attribute(f, "cost", ""))
                run_status = _attribute(f, "status", "")
        except OSError:
            pass
    return Outcome(code, message, cpu, wall, peak, steps, iterations, run_status, result, stderr)
