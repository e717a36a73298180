#!/usr/bin/python3
"""End-to-end checks of the two executables: usage, bad input, SIGKILL, XDMF, divergence.

Run by CTest (label `cli`) as: test_cli.py BIN_DIR TEST_NAME
Needs Debian's python3-h5py (so /usr/bin/python3).
"""
import atexit
import copy
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1])
WORK = tempfile.mkdtemp(prefix="cli_test_")
atexit.register(shutil.rmtree, WORK, True)


def run(program, *args, timeout=120):
    p = subprocess.run([os.path.join(BIN, program), *args], capture_output=True, text=True,
                       cwd=WORK, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def expect(condition, what):
    if not condition:
        raise AssertionError(what)


def write_case(name, case):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(case if isinstance(case, str) else json.dumps(case))
    return path


def printable(text):
    """As the executables print it: control characters as \\u00XX."""
    return "".join("\\u%04x" % ord(c) if ord(c) < 0x20 or ord(c) == 0x7f else c for c in text)


def no_crash(stderr):
    for sign in ("terminate called", "Aborted", "Segmentation", "core dumped", "std::"):
        expect(sign not in stderr, "crash signature %r in: %s" % (sign, stderr))


def falling_beads(n=27, end=0.05, dt=1e-5, interval=1e-3):
    beads = [{"position": [0.03 * i, 0.03 * j, 0.05 + 0.03 * k], "radius": 0.01}
             for i in range(3) for j in range(3) for k in range(n // 9)]
    return {"description": "beads falling onto a floor",
            "time": {"end": end, "dt": dt, "output_interval": interval},
            "gravity": [0, 0, -9.81],
            "materials": {"glass": {"E": 1e7, "nu": 0.3, "density": 2500}},
            "particles": {"material": "glass", "list": beads},
            "walls": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]}],
            "contact": {"grain_grain": {"damping_ratio": 0.2, "friction": 0.3},
                        "grain_wall": {"damping_ratio": 0.2, "friction": 0.3}}}


def test_usage():
    for program in ("psy", "giraffe"):
        rc, out, _ = run(program, "--help")
        expect(rc == 0 and "Usage:" in out and "--set" in out and "Exit status" in out, "--help")
        rc, out, _ = run(program, "--version")
        expect(rc == 0 and out.startswith(program + " "), "--version: " + out)
        rc, _, err = run(program, "--bogus", "x.json")
        expect(rc == 2 and "unknown option --bogus" in err, "unknown option: " + err)
        rc, _, err = run(program)
        expect(rc == 2 and "no case file given" in err, "no case: " + err)
        rc, _, err = run(program, "--threads", "zero", "x.json")
        expect(rc == 2 and "--threads expects a positive integer" in err, "--threads: " + err)
        rc, _, err = run(program, "missing.json")
        expect(rc == 2 and "missing.json: /: cannot open the file for reading" in err, "missing: " + err)
        no_crash(err)


def test_broken_cases():
    corpus = json.load(open(os.path.join(ROOT, "tests", "data", "broken_cases.json")))
    for entry in corpus["cases"]:
        if "text" in entry:
            case = entry["text"]
        else:
            case = copy.deepcopy(corpus["bases"][entry["base"]])
            for pointer, value in entry.get("set", {}).items():
                parts = [p.replace("~1", "/").replace("~0", "~") for p in pointer.split("/")[1:]]
                node = case
                for p in parts[:-1]:
                    node = node[int(p)] if isinstance(node, list) else node[p]
                last = parts[-1]
                if isinstance(node, list) and int(last) == len(node):
                    node.append(value)
                elif isinstance(node, list):
                    node[int(last)] = value
                else:
                    node[last] = value
            for pointer in entry.get("remove", []):
                del case[pointer.split("/")[1]]
        path = write_case("broken.json", case)
        programs = ["giraffe"] + (["psy"] if '"rods"' not in json.dumps(case) else [])
        for program in programs:
            rc, _, err = run(program, "--check", "--quiet", path)
            no_crash(err)
            where = printable(entry["pointer"] or "/")
            expect(rc == 2, "%s on %r: exit %d, %s" % (program, entry["name"], rc, err))
            expect(("error: %s: %s: " % (path, where)) in err and entry["message"] in err,
                   "%s on %r: message %r" % (program, entry["name"], err))
            expect(err.count("\n") == 1, "one line: %r" % err)


def test_psy_refuses_rods():
    corpus = json.load(open(os.path.join(ROOT, "tests", "data", "broken_cases.json")))
    path = write_case("rods.json", corpus["bases"]["rods"])
    rc, _, err = run("psy", "--check", path)
    expect(rc == 2 and "/rods: psy runs pure granular cases" in err, err)


def series_lengths(f):
    out = {}
    f.visititems(lambda name, obj: out.update({name: obj.shape[0]})
                 if isinstance(obj, h5py.Dataset) and obj.maxshape[0] is None else None)
    return out


def test_sigkill():
    # A run killed at an arbitrary instant leaves a file that opens and holds every completed frame.
    path = write_case("long.json", falling_beads(n=243, end=10.0, dt=1e-5, interval=1e-4))
    proc = subprocess.Popen([os.path.join(BIN, "psy"), "--quiet", path], cwd=WORK,
                            stderr=subprocess.DEVNULL)
    time.sleep(2.0)
    expect(proc.poll() is None, "the run ended before it could be killed")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with h5py.File(os.path.join(WORK, "long.h5"), "r") as f:
        frames = f["time"].shape[0]
        expect(frames >= 2, "frames written before the kill: %d" % frames)
        t = f["time"][:]
        expect(all(abs(t[i] - 1e-4 * i) < 1e-9 for i in range(frames)), "frame times")
        for name, length in series_lengths(f).items():
            expect(length in (frames, frames + 1), "%s holds %d frames, /time %d" % (name, length, frames))
        pos = f["particles/position"][frames - 1]
        expect(pos.shape == (243, 3) and (abs(pos) < 1.0).all(), "last complete frame readable")
        expect(f.attrs["status"] in (b"running", "running"), "status of a killed run")
    print("killed after %d frames; file opens and holds them" % frames)


def check_xdmf(h5_path):
    xmf_path = h5_path[:-3] + ".xmf"
    tree = ET.parse(xmf_path)
    with h5py.File(h5_path, "r") as f:
        frames = f["time"].shape[0]
        times = f["time"][:]
        collections = tree.getroot().findall("./Domain/Grid")
        expect(len(collections) >= 1, "temporal collections")
        for c in collections:
            expect(c.get("CollectionType") == "Temporal", "temporal")
            grids = c.findall("Grid")
            expect(len(grids) == frames, "%s: %d frames in XDMF, %d in HDF5" % (c.get("Name"), len(grids), frames))
            for k, g in enumerate(grids):
                expect(abs(float(g.find("Time").get("Value")) - times[k]) < 1e-12, "time of frame %d" % k)
        for item in tree.getroot().iter("DataItem"):
            if item.get("Format") != "HDF":
                continue
            file_name, dataset = item.text.strip().split(":")
            expect(file_name == os.path.basename(h5_path), "relative file name")
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            expect(dataset in f, "dataset %s exists" % dataset)
            expect(f[dataset].shape == dims, "%s: XDMF %s vs HDF5 %s" % (dataset, dims, f[dataset].shape))
        for slab in tree.getroot().iter("DataItem"):
            if slab.get("ItemType") != "HyperSlab":
                continue
            select, source = slab.findall("DataItem")
            numbers = [int(x) for x in select.text.split()]
            rank = len(numbers) // 3
            start, count = numbers[:rank], numbers[2 * rank:]
            shape = f[source.text.strip().split(":")[1]].shape
            expect(start[0] < shape[0] and count[1:] == list(shape[1:]), "hyperslab inside the dataset")
            expect(tuple(int(d) for d in slab.get("Dimensions").split()) == tuple(count[1:]), "slab dims")
    return frames


def test_xdmf():
    path = write_case("beads.json", falling_beads(end=0.02, interval=2e-3))
    rc, _, err = run("psy", "--quiet", path)
    expect(rc == 0, err)
    frames = check_xdmf(os.path.join(WORK, "beads.h5"))
    expect(frames == 11, "frames %d" % frames)
    with h5py.File(os.path.join(WORK, "beads.h5"), "r") as f:
        expect(f.attrs["status"] in (b"completed", "completed"), "status")
        expect(int(f.attrs["steps"]) == 2000, "steps attribute")
        expect(float(f.attrs["wall_time"]) > 0, "wall time attribute")
        expect(json.loads(f.attrs["case"])["time"]["end"] == 0.02, "case JSON as run")
        expect(len(f.attrs["code_version"]) > 0, "code version")
    rods = os.path.join(ROOT, "cases", "paper", "6.1_elastic", "case.json")
    if os.path.exists(rods):
        out = os.path.join(WORK, "rod.h5")
        rc, _, err = run("giraffe", "--quiet", "-o", out, "--set", "/time/end=2e-5", rods)
        expect(rc == 0, err)
        check_xdmf(out)


def test_divergence():
    # dt far above the contact's stability limit: the run stops with a message and keeps its file.
    case = falling_beads(end=0.5, dt=2e-3, interval=2e-3)
    case["materials"]["glass"]["E"] = 1e12
    case["contact"] = {}
    path = write_case("diverge.json", case)
    rc, _, err = run("psy", "--quiet", path)
    no_crash(err)
    expect(rc == 1 and "run stopped: diverged at step" in err, "exit %d: %s" % (rc, err))
    with h5py.File(os.path.join(WORK, "diverge.h5"), "r") as f:
        expect(f["time"].shape[0] >= 1, "frames kept")
        expect(f.attrs["status"] in (b"stopped", "stopped"), "status stopped")


def test_lock():
    # A second run on a result file that a run is writing is refused (exit 3); a later run
    # replaces the file and says so.
    path = write_case("locked.json", falling_beads(n=243, end=10.0, dt=1e-5, interval=1e-3))
    first = subprocess.Popen([os.path.join(BIN, "psy"), "--quiet", path], cwd=WORK,
                             stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):  # until the first run holds the lock
            if os.path.exists(os.path.join(WORK, "locked.h5.lock")):
                break
            time.sleep(0.05)
        rc, _, err = run("psy", "--quiet", path)
        no_crash(err)
        expect(rc == 3 and "is being written by another run" in err and "locked.h5.lock" in err,
               "second run: exit %d, %s" % (rc, err))
    finally:
        first.kill()
        first.wait()
    with h5py.File(os.path.join(WORK, "locked.h5"), "r") as f:
        expect(f["time"].shape[0] >= 1, "the first run's file is intact")
    rc, _, err = run("psy", "--set", "/time/end=0.001", path)
    expect(rc == 0 and "replaced the existing result file" in err, "replacing run: %s" % err)
    expect(not os.path.exists(os.path.join(WORK, "locked.h5.lock")), "lock file removed at the end")


def test_early_kill():
    # Killed within its first milliseconds, a run leaves the earlier file at its path readable
    # (or its own, once renamed into place), never a half-written one.
    path = write_case("early.json", falling_beads(n=243, end=1.0, dt=1e-5, interval=1e-3))
    out = os.path.join(WORK, "early.h5")
    rc, _, err = run("psy", "--quiet", "--set", "/time/end=0.001", path)
    expect(rc == 0, err)
    # The kill lands from before the file is created to after its first frame.
    for k in range(40):
        proc = subprocess.Popen([os.path.join(BIN, "psy"), "--quiet", path], cwd=WORK,
                                stderr=subprocess.DEVNULL)
        time.sleep(0.002 * (k + 1))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        with h5py.File(out, "r") as f:
            expect("time" in f and "particles/position" in f and "case" in f.attrs, "kill after %d ms: file readable" % (2 * k + 2))
    print("40 runs killed at 2..80 ms: the result file always opened")


def test_notes_and_warnings():
    case = falling_beads(end=0.01, dt=1e-5, interval=1e-9)
    case["contact"]["grain_grain"]["friction"] = 1000
    case["materials"]["glass"]["nu"] = -0.9999
    path = write_case("warned.json", case)
    rc, out, err = run("psy", "--check", path)
    expect(rc == 0 and "valid" in out, err)
    expect("warning: /contact/grain_grain/friction = 1000: a friction coefficient above 1" in err, err)
    expect("warning: /materials/glass/nu = -0.9999: near -1" in err, err)
    expect("time.output_interval 1e-09 s is below the step 1e-05 s: rounded up to the step" in err, err)
    rc, _, err = run("psy", "--quiet", path)
    expect(rc == 0, err)
    with h5py.File(os.path.join(WORK, "warned.h5"), "r") as f:
        expect(f["time"].shape[0] == 1001, "a frame every step: %d" % f["time"].shape[0])
    case = falling_beads(end=10.0, dt=1e-5, interval=1e-5)
    path = write_case("forced.json", case)
    rc, _, err = run("psy", "--check", "--quiet", path)
    expect(rc == 2 and "/time/output_interval: an interval of 1e-05 s makes 1e+06 frames" in err, err)
    rc, _, err = run("psy", "--check", "--quiet", "--force", path)
    expect(rc == 0, "--force lifts the frame limit: " + err)


def test_runaway():
    # Both executables stop a grain that runs away at its first step; none ends "completed".
    # (At 1e300 m/s its kinetic energy is infinite already: the first frame stops the run.)
    case = falling_beads(end=0.01, dt=1e-5)
    case["particles"]["list"][0]["velocity"] = [0, 0, 1e150]
    path = write_case("runaway.json", case)
    for program in ("psy", "giraffe"):
        rc, _, err = run(program, "--quiet", path)
        no_crash(err)
        expect(rc == 1 and "run stopped: diverged at step 1" in err, "%s: exit %d, %s" % (program, rc, err))
    case = falling_beads(end=8.0, dt=0.8)
    case["particles"] = {"material": "glass", "list": [{"position": [0, 0, 0.011], "radius": 0.01},
                                                       {"position": [0, 0, 0.0315], "radius": 0.01}]}
    path = write_case("big_step.json", case)
    for program in ("psy", "giraffe"):
        rc, _, err = run(program, "--quiet", path)
        expect(rc == 1 and "run stopped: diverged at step 1" in err, "%s: exit %d, %s" % (program, rc, err))


def test_output_errors():
    path = write_case("nowhere.json", falling_beads(end=0.01))
    rc, _, err = run("psy", "--quiet", "-o", os.path.join(WORK, "missing", "x.h5"), path)
    expect(rc == 3 and "No such file or directory" in err and err.count("\n") == 1, "exit %d, %s" % (rc, err))


if __name__ == "__main__":
    globals()["test_" + sys.argv[2]]()
    print("ok:", sys.argv[2])
