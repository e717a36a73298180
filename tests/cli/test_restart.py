#!/usr/bin/python3
"""Restart (cases/README.md, "Restart"): a run killed with SIGKILL between two checkpoints and continued
with --restart writes, from its last checkpoint on, the same bits as the uninterrupted run; the
continued file equals the uninterrupted one dataset for dataset (wall-time series aside).

Run by CTest (label `cli`) as: test_restart.py BIN_DIR TEST_NAME
Needs Debian's python3-h5py (so /usr/bin/python3).
"""
import atexit
import fcntl
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"  # read the result of a running run
import h5py  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1])
WORK = tempfile.mkdtemp(prefix="cli_restart_")
atexit.register(shutil.rmtree, WORK, True)


def expect(condition, what):
    if not condition:
        raise AssertionError(what)


def command(program, *args):
    return [os.path.join(BIN, program), "--quiet", "--threads", "1", *args]


def run(program, *args):
    p = subprocess.run(command(program, *args), capture_output=True, text=True, cwd=WORK, timeout=300)
    return p.returncode, p.stderr


def case(path):
    return os.path.join(ROOT, "cases", path, "case.json")


def checkpoint_and_frames(path):
    """(step, frames) of the newest checkpoint of a (running) result file and the frames of its
    /time, or None."""
    try:
        with h5py.File(path, "r") as f:
            slot = f["checkpoint"].attrs["current"]
            c = f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot]
            return int(c.attrs["steps"]), int(c.attrs["frames"]), f["time"].shape[0]
    except Exception:  # not written yet, or caught between two flushes
        return None


def kill_between_checkpoints(program, args, out):
    """Starts the run and SIGKILLs it once a checkpoint is on disk; returns the step of that
    checkpoint and the frames after it on disk (which the restart drops and writes again)."""
    proc = subprocess.Popen(command(program, *args, "-o", out), cwd=WORK, stderr=subprocess.DEVNULL)
    seen = None
    while seen is None:
        expect(proc.poll() is None, "the run ended before it could be killed (seen: %s)" % (seen,))
        time.sleep(0.005)
        seen = checkpoint_and_frames(out)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    expect(proc.returncode == -signal.SIGKILL, "the run ended before it was killed")
    with h5py.File(out, "r") as f:
        expect(f.attrs["status"] in (b"running", "running"), "status of the killed run")
    seen = checkpoint_and_frames(out)
    return seen[0], seen[2] - seen[1]


def datasets(f):
    out = {}
    f.visititems(lambda name, obj: out.update({name: obj[()]})
                 if isinstance(obj, h5py.Dataset) and not name.startswith("checkpoint/") else None)
    return out


def expect_same_bits(reference, continued):
    with h5py.File(reference, "r") as a, h5py.File(continued, "r") as b:
        da, db = datasets(a), datasets(b)
        expect(set(da) == set(db), "datasets: %s vs %s" % (sorted(set(da) ^ set(db)), ""))
        for name, x in da.items():
            if name.endswith("_seconds"):  # wall and CPU time of the steps
                continue
            y = db[name]
            expect(x.shape == y.shape and x.tobytes() == y.tobytes(),
                   "%s differs (%s vs %s)" % (name, x.shape, y.shape))
        expect(b.attrs["status"] in (b"completed", "completed"), "status of the continued run")
        expect("continued from the checkpoint" in str(b.attrs["restarts"]), "restarts attribute")
        return len(da), a["time"].shape[0]


def killed_and_continued(program, args, name):
    reference = os.path.join(WORK, name + "_reference.h5")
    killed = os.path.join(WORK, name + ".h5")
    rc, err = run(program, *args, "-o", reference)
    expect(rc == 0, "uninterrupted run: exit %d, %s" % (rc, err))
    with h5py.File(reference, "r") as f:
        total = int(f.attrs["steps"])
    steps, dropped = kill_between_checkpoints(program, args, killed)
    expect(0 < steps < total, "killed at the checkpoint of step %d of %d" % (steps, total))
    rc, err = run(program, "--restart", killed)
    expect(rc == 0, "restart: exit %d, %s" % (rc, err))
    count, frames = expect_same_bits(reference, killed)
    print("%s: killed after the checkpoint of step %d of %d, %d frames after it dropped; continued: "
          "%d datasets of %d frames bit-identical" % (name, steps, total, dropped, count, frames))


def late_kill(program, name):
    """A run killed once frames after its checkpoint were flushed (at most once a second, so a
    kill at the right instant depends on the machine's speed): the uninterrupted run's file with
    its newest checkpoint un-named, the older one current, as a kill before the newest would
    leave it. The restart drops the frames after the older one and writes them again."""
    reference = os.path.join(WORK, name + "_reference.h5")
    late = os.path.join(WORK, name + "_late.h5")
    shutil.copy(reference, late)
    with h5py.File(late, "r+") as f:
        current = f["checkpoint"].attrs["current"]
        current = current.decode() if isinstance(current, bytes) else current
        older = "a" if current == "b" else "b"
        f["checkpoint"].attrs["current"] = older
        f.attrs["status"] = "running"
        kept, frames = int(f["checkpoint"][older].attrs["frames"]), f["time"].shape[0]
    expect(kept < frames, "frames after the older checkpoint: %d of %d" % (kept, frames))
    rc, err = run(program, "--restart", late)
    expect(rc == 0, "restart: exit %d, %s" % (rc, err))
    expect_same_bits(reference, late)
    print("%s: %d frames after the older checkpoint dropped and written again: bit-identical"
          % (name, frames - kept))


def test_psy_settling():
    killed_and_continued("psy", [case("02_settling_column"), "--set", "/time/end=0.1",
                                 "--set", "/time/output_interval=0.002",
                                 "--set", "/output/checkpoint_interval=0.025"], "settling")
    late_kill("psy", "settling")


def test_paper_6_1():
    args = [case("paper/6.1_elastic"), "--set", "/output/checkpoint_interval=0.0005"]
    killed_and_continued("giraffe", args, "paper_6_1")
    continued_further(args, "paper_6_1")


def continued_further(args, name):
    """A completed run to 2 ms continued to 4 ms: the same bits as the run to 4 ms
    (killed_and_continued wrote NAME_reference.h5); returns the continued file."""
    short = os.path.join(WORK, name + "_short.h5")
    rc, err = run("giraffe", *args, "--set", "/time/end=0.002", "-o", short)
    expect(rc == 0, "short run: exit %d, %s" % (rc, err))
    rc, err = run("giraffe", "--restart", short, "--set", "/time/end=0.004")
    expect(rc == 0, "continued further: exit %d, %s" % (rc, err))
    expect_same_bits(os.path.join(WORK, name + "_reference.h5"), short)
    print("%s: a completed run to 2 ms continued to 4 ms: bit-identical" % name)
    return short


def test_adaptive():
    """/time/tolerance: the controller's proposal, the previous step and the statistics are in the
    checkpoint; a killed run and a completed one continued further give the same bits."""
    args = [case("paper/6.1_elastic"), "--set", "/time/dt=2e-5", "--set", "/coupling={\"dem_substeps\": \"auto\"}",
            "--set", "/time/tolerance=1e-6", "--set", "/output/checkpoint_interval=0.0005"]
    killed_and_continued("giraffe", args, "adaptive")
    short = continued_further(args, "adaptive")
    with h5py.File(short, "r") as f:
        expect(f["stats/steps_rejected"][-1] > 0, "rejected steps in the run")


def test_sieve():
    killed_and_continued("giraffe", [case("paper/6.3_sieve_small_shaken_sample1"), "--set", "/time/end=0.3",
                                     "--set", "/time/output_interval=0.01",
                                     "--set", "/output/checkpoint_interval=0.1"], "sieve")
    late_kill("giraffe", "sieve")
    # the same window with a rigid screen (RodModel::rigid: its state is the prescribed one)
    rigid = [a for i in range(14) for a in ("--set", '/rods/%d/model="rigid"' % i)]
    killed_and_continued("giraffe", [case("paper/6.3_sieve_small_shaken_sample1"), "--set", "/time/end=1.0",
                                     "--set", "/time/output_interval=0.01",
                                     "--set", "/output/checkpoint_interval=0.25"] + rigid, "sieve_rigid")


def test_refusals():
    c = case("02_settling_column")
    short = ["--set", "/time/end=0.002"]
    none = os.path.join(WORK, "none.h5")
    rc, err = run("psy", c, *short, "--set", "/output/checkpoint_interval=false", "-o", none)
    expect(rc == 0, "run without checkpoints: %s" % err)
    rc, err = run("psy", "--restart", none)
    expect(rc == 2 and "holds no checkpoint" in err and err.count("\n") == 1, "no checkpoint: %d %s" % (rc, err))
    rc, err = run("psy", "--restart", os.path.join(WORK, "missing.h5"))
    expect(rc == 2 and "cannot open it as a result file" in err, "missing file: %d %s" % (rc, err))
    rc, err = run("psy", "--restart", none, "-o", "x.h5")
    expect(rc == 2 and "-o cannot be given" in err, "-o with --restart: %d %s" % (rc, err))
    some = os.path.join(WORK, "some.h5")
    rc, err = run("psy", c, *short, "-o", some)
    expect(rc == 0, "run with checkpoints: %s" % err)
    rc, err = run("giraffe", "--restart", some, case("paper/6.1_elastic"))
    expect(rc == 2 and "checkpoint" in err and err.count("\n") == 1, "another case: %d %s" % (rc, err))
    with open(some + ".lock", "w") as lock:  # another run writing it
        fcntl.flock(lock, fcntl.LOCK_EX)
        rc, err = run("psy", "--restart", some)
    expect(rc == 3 and "being written by another run" in err, "locked: %d %s" % (rc, err))
    rc, err = run("psy", "--restart", some)
    expect(rc == 0, "restart of a completed run: %d %s" % (rc, err))


if __name__ == "__main__":
    globals()["test_" + sys.argv[2]]()
    print("ok:", sys.argv[2])
