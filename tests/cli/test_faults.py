#!/usr/bin/python3
"""Faults that must never pass silently (cases/README.md, "Limits", "Restart", "Result file"):
output targets that are not regular files, damaged and foreign checkpoints, truncated result
files, non-finite energies, aliased prescribed motions, large generation.

Run by CTest (label `cli`) as: test_faults.py BIN_DIR TEST_NAME
Needs Debian's python3-h5py (so /usr/bin/python3).
"""
import json
import os
import shutil
import stat
import subprocess
import sys

os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"
import h5py  # noqa: E402
import numpy  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_common import expect, work_dir  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1])
WORK = work_dir("cli_faults_")


def run(program, *args, timeout=120):
    p = subprocess.run([os.path.join(BIN, program), "--threads", "1", *args], capture_output=True,
                       text=True, cwd=WORK, timeout=timeout)
    return p.returncode, p.stderr


def write_case(name, case):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        json.dump(case, f)
    return path


def beads(end=0.002, dt=1e-5):
    return {"description": "two beads over a floor",
            "time": {"end": end, "dt": dt, "output_interval": end / 4},
            "gravity": [0, 0, -9.81],
            "materials": {"glass": {"E": 1e7, "nu": 0.3, "density": 2500}},
            "particles": {"material": "glass", "list": [{"position": [0, 0, 0.02], "radius": 0.01},
                                                        {"position": [0.03, 0, 0.02], "radius": 0.01}]},
            "walls": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]}],
            "output": {"checkpoint_interval": end / 2}}


def one_line(err):
    return err.count("\n") == 1


def test_output_targets():
    path = write_case("beads.json", beads())
    for program in ("psy", "giraffe"):
        rc, err = run(program, "--quiet", "-o", "/dev/null", path)
        expect(rc == 0 and stat.S_ISCHR(os.stat("/dev/null").st_mode), "%s -o /dev/null: %d %s" % (program, rc, err))
        expect(not os.path.exists("/dev/null.xmf"), "no sidecar beside /dev/null")
        rc, err = run(program, "--quiet", "--no-output", path)
        expect(rc == 0 and "no result file (--no-output)" in err, "%s --no-output: %d %s" % (program, rc, err))
        expect(not os.path.exists(os.path.join(WORK, "beads.h5")), "--no-output wrote a file")
    folder = os.path.join(WORK, "folder")
    os.mkdir(folder)
    fifo = os.path.join(WORK, "fifo")
    os.mkfifo(fifo)
    for target, kind in ((folder, "a directory"), (fifo, "a FIFO")):
        rc, err = run("psy", "--quiet", "-o", target, path)
        expect(rc == 3 and ("it is %s, which a run never replaces" % kind) in err and one_line(err),
               "-o %s: %d %s" % (kind, rc, err))
        # refused before the case is set up: also by --check, and nothing left behind
        rc, err = run("psy", "--check", "--quiet", "-o", target, path)
        expect(rc == 3, "--check -o %s: %d %s" % (kind, rc, err))
    expect(os.path.isdir(folder) and stat.S_ISFIFO(os.stat(fifo).st_mode), "targets kept")
    expect(not os.listdir(folder), "nothing written into the folder")
    rc, err = run("psy", "--restart", os.path.join(WORK, "x.h5"), "--no-output")
    expect(rc == 2 and "--no-output cannot be given" in err, "--restart --no-output: %d %s" % (rc, err))


def completed_run(name):
    out = os.path.join(WORK, name + ".h5")
    rc, err = run("psy", "--quiet", write_case(name + ".json", beads()), "-o", out)
    expect(rc == 0, "run: %d %s" % (rc, err))
    return out


def checkpoint_chunks(path):
    """(file offset, size) of every chunk of the current checkpoint's datasets."""
    chunks = []
    with h5py.File(path, "r") as f:
        slot = f["checkpoint"].attrs["current"]
        group = f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot]

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.size > 0:
                expect(obj.fletcher32, "%s has no Fletcher-32 filter" % name)
                for k in range(obj.id.get_num_chunks()):
                    info = obj.id.get_chunk_info(k)
                    chunks.append((info.byte_offset, info.size))
        group.visititems(visit)
    return chunks


def flipped(source, name, offset):
    path = os.path.join(WORK, name)
    shutil.copy(source, path)
    with open(path, "r+b") as f:
        f.seek(offset)
        b = f.read(1)
        f.seek(offset)
        f.write(bytes([b[0] ^ 0x10]))
    return path


def last_frame(path):
    with h5py.File(path, "r") as f:
        return f["particles/position"][-1].copy(), f["energy/total"][:].copy()


def test_checkpoint_integrity():
    good = completed_run("good")
    chunks = checkpoint_chunks(good)
    expect(len(chunks) > 5, "checkpoint chunks: %d" % len(chunks))
    # A flipped byte in any checkpoint dataset: Fletcher-32 fails, exit 2 with HDF5's reason.
    for k in (0, len(chunks) // 2, len(chunks) - 1):
        offset, size = chunks[k]
        path = flipped(good, "flip%d.h5" % k, offset + size // 2)
        rc, err = run("psy", "--quiet", "--restart", path)
        expect(rc == 2 and "is damaged" in err and one_line(err), "flipped chunk %d: %d %s" % (k, rc, err))
    # A value changed consistently (its Fletcher-32 rewritten): the digest of the whole fails.
    edited = os.path.join(WORK, "edited.h5")
    shutil.copy(good, edited)
    with h5py.File(edited, "r+") as f:
        slot = f["checkpoint"].attrs["current"]
        group = f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot]
        v = group["sim/velocity"]
        data = v[:]
        data[0] += 1e-9
        v[:] = data
    rc, err = run("psy", "--quiet", "--restart", edited)
    expect(rc == 2 and "checksum does not match its contents" in err and one_line(err), "edited: %d %s" % (rc, err))
    # A checkpoint without a digest (another version): refused, not read.
    with h5py.File(edited, "r+") as f:
        slot = f["checkpoint"].attrs["current"]
        del f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot].attrs["fnv1a64_lanes"]
    rc, err = run("psy", "--quiet", "--restart", edited)
    expect(rc == 2 and "carries no checksum" in err, "unsealed: %d %s" % (rc, err))
    # A truncated file: HDF5's reason in one line.
    cut = os.path.join(WORK, "cut.h5")
    with open(good, "rb") as f, open(cut, "wb") as g:
        g.write(f.read(os.path.getsize(good) // 2))
    rc, err = run("psy", "--quiet", "--restart", cut)
    expect(rc == 2 and "cannot open it as a result file: " in err and "truncated" in err and one_line(err),
           "truncated: %d %s" % (rc, err))
    # Bytes flipped anywhere in the middle third: refused (exit 2), or the same continuation.
    reference = os.path.join(WORK, "reference.h5")
    shutil.copy(good, reference)
    rc, err = run("psy", "--quiet", "--restart", reference, "--set", "/time/end=0.003")
    expect(rc == 0, "reference restart: %d %s" % (rc, err))
    want = last_frame(reference)
    size = os.path.getsize(good)
    for k in range(6):
        path = flipped(good, "middle%d.h5" % k, size // 3 + (k * 7919) % (size // 3))
        rc, err = run("psy", "--quiet", "--restart", path, "--set", "/time/end=0.003")
        expect(rc == 0 or rc == 2 and one_line(err), "middle flip %d: %d %s" % (k, rc, err))
        if rc == 0:
            got = last_frame(path)
            expect(numpy.array_equal(got[0], want[0]), "middle flip %d continued into another state" % k)


def test_foreign_checkpoint():
    good = completed_run("foreign")
    rc, err = run("psy", "--quiet", "--restart", good, "--set", "/time/dt=1.0000000000000003e-05")
    expect(rc == 2 and "its psy step 1e-05 s differs from the case's 1.0000000000000003e-05 s" in err and
           "/time/dt (1e-05 in the file, 1.0000000000000003e-05 now)" in err and one_line(err),
           "another dt: %d %s" % (rc, err))


def test_non_finite_energy():
    case = beads()
    case["particles"]["list"][0]["velocity"] = [0, 0, 1e300]  # finite, its kinetic energy is not
    path = write_case("inf.json", case)
    for program in ("psy", "giraffe"):
        rc, err = run(program, "--quiet", path, "-o", os.path.join(WORK, "inf.h5"))
        expect(rc == 1 and "run stopped: non-finite energy at step 0" in err, "%s: %d %s" % (program, rc, err))
        with h5py.File(os.path.join(WORK, "inf.h5"), "r") as f:
            expect(f.attrs["status"] in ("stopped", b"stopped"), "status %r" % f.attrs["status"])


def test_motion_frequency():
    case = beads()
    case["walls"][0]["motion"] = {"type": "sine", "amplitude": [0, 0, 1e-4], "frequency": 8000}
    path = write_case("shaken.json", case)
    for program in ("psy", "giraffe"):
        rc, err = run(program, "--check", path)
        expect(rc == 0 and "warning: /walls/0/motion/frequency = 8000 Hz: above a tenth of the Nyquist rate" in err,
               "%s: %d %s" % (program, rc, err))


def test_generation():
    case = beads()
    case["particles"] = {"material": "glass", "generate": {
        "region": {"min": [0, 0, 0.001], "max": [0.5, 0.5, 0.05]}, "count": 70000,
        "radius": {"distribution": "constant", "mean": 0.0005}, "seed": 3}}
    path = write_case("many.json", case)
    rc, err = run("psy", "--check", path)
    expect(rc == 0 and "psy: generated 65536 of 70000 grains" in err, "progress: %d %s" % (rc, err))
    rc, err = run("psy", "--check", "--quiet", path)
    expect(rc == 0 and "generated" not in err, "--quiet: %d %s" % (rc, err))


if __name__ == "__main__":
    globals()["test_" + sys.argv[2]]()
    print("ok:", sys.argv[2])
