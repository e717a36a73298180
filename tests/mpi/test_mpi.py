#!/usr/bin/python3
"""psy on MPI ranks (psy/include/psy/domain/distributed_world.hpp) against the serial run.

Every grain dataset of the result file (positions, velocities, angular velocities, radii, time)
must equal the serial run's bit for bit, and so must the kinetic energy (summed on rank 0 in id
order). The other energies are sums over all grains added per rank and then across ranks, whose
rounding differs from the serial sum: they must agree to 1e-10 of the largest energy of the run.

Run by CTest (label `mpi`) as: test_mpi.py BIN_DIR CHECK RANKS
Needs Debian's python3-h5py and openmpi-bin (mpirun).
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
from cli_common import expect, work_dir  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1])
CHECK = sys.argv[2]
RANKS = int(sys.argv[3])
WORK = work_dir("mpi_" + CHECK + "_")
EXACT_ENERGIES = {"energy/kinetic"}
LEDGER_TOLERANCE = 1e-10


def psy(args, ranks, threads=1, status=0):
    cmd = [os.path.join(BIN, "psy"), "--quiet", "--threads", str(threads), *args]
    if ranks > 0:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks), *cmd]
    # threads that wait sleep: more threads and ranks than cores share them
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=WORK, timeout=600, env=env)
    expect(p.returncode == status, f"{' '.join(cmd)} exited {p.returncode}, not {status}:\n{p.stdout}\n{p.stderr}")
    return p


def write_case(name, case):
    path = os.path.join(WORK, name + ".json")
    with open(path, "w") as f:
        json.dump(case, f)
    return path


def datasets(f):
    out = {}
    f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    return {n: v for n, v in out.items() if not n.startswith("checkpoint") and not n.startswith("stats")}


def compare(serial, parallel, what):
    with h5py.File(serial, "r") as a, h5py.File(parallel, "r") as b:
        expect(int(b.attrs["ranks"]) == RANKS, f"{what}: root attribute ranks is {b.attrs['ranks']}")
        da, db = datasets(a), datasets(b)
        expect(set(da) == set(db), f"{what}: datasets differ: {sorted(set(da) ^ set(db))}")
        scale = max(float(np.max(np.abs(v))) for n, v in da.items() if n.startswith("energy/"))
        for name, va in da.items():
            vb = db[name]
            expect(va.shape == vb.shape, f"{what}: {name} has shape {vb.shape}, serial {va.shape}")
            if name.startswith("energy/") and name not in EXACT_ENERGIES:
                err = float(np.max(np.abs(va - vb))) / scale if va.size else 0.0
                expect(err <= LEDGER_TOLERANCE, f"{what}: {name} differs by {err:.3g} of the largest energy")
            else:
                same = va.tobytes() == vb.tobytes()
                expect(same, f"{what}: {name} is not bit-identical to serial "
                             f"(max |diff| {float(np.max(np.abs(va.astype(float) - vb.astype(float)))):.3g})")
        print(f"{what}: {len(da)} datasets equal to serial on {RANKS} ranks (energies other than kinetic "
              f"within {LEDGER_TOLERANCE:g})")


def serial_and_parallel(case, name, extra=(), threads=1):
    path = write_case(name, case)
    serial, parallel = os.path.join(WORK, name + "_1.h5"), os.path.join(WORK, name + f"_{RANKS}.h5")
    psy([path, "-o", serial, *extra], 0)
    psy([path, "-o", parallel, *extra], RANKS, threads)
    compare(serial, parallel, name)
    return path, serial, parallel


def base_case(end, grains=None):
    return {
        "description": "MPI test",
        "time": {"end": end, "dt": 2e-5, "output_interval": end / 4},
        "gravity": [0, 0, -9.81],
        "materials": {"glass": {"E": 1.0e8, "nu": 0.23, "density": 2500}},
        "contact": {
            "grain_grain": {"damping_ratio": 0.2, "friction": 0.3, "tangential": "stick_slip"},
            "grain_wall": {"damping_ratio": 0.2, "friction": 0.3, "tangential": "stick_slip"},
        },
        "walls": [{"type": "box", "min": [0, 0, 0], "max": [0.08, 0.04, 0.2], "open": ["+z"]}],
        "particles": grains,
    }


def deck(nx, ny, nz, r=0.002, gap=1.02, jitter=0.0):
    """Grains on a lattice (the settling deck), a little off it so that they collide at once."""
    rng = np.random.default_rng(3)
    out = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                x = [r * gap * (2 * i + 1), r * gap * (2 * j + 1), r * gap * (2 * k + 1)]
                d = rng.uniform(-jitter, jitter, 3) * r
                out.append({"position": [x[0] + d[0], x[1] + d[1], x[2] + d[2]], "radius": r,
                            "velocity": [0, 0, -0.1 * (k % 3)]})
    return {"material": "glass", "list": out}


def check_settling_deck():
    serial_and_parallel(base_case(0.02, deck(18, 9, 10, jitter=0.05)), "settling_deck")


def check_threads():
    """MPI x OpenMP: 2 threads on each rank (psy is bit-identical for any thread count)."""
    case = base_case(0.004, deck(40, 16, 8, jitter=0.05))  # enough grains per rank for threads
    case["walls"][0]["max"] = [0.17, 0.07, 0.2]
    serial_and_parallel(case, "threads", threads=2)


def check_settling_column():
    with open(os.path.join(ROOT, "cases", "02_settling_column", "case.json")) as f:
        case = json.load(f)
    case["time"] = {"end": 0.02, "dt": "auto", "output_interval": 0.005}
    case["particles"]["generate"]["region"]["max"][2] = 0.12  # fewer grains: a short test
    serial_and_parallel(case, "settling_column")


def check_wall_shear():
    case = base_case(0.01, deck(16, 8, 6, jitter=0.05))
    case["walls"] = [{"type": "box", "min": [0, 0, 0], "max": [0.08, 0.04, 0.2], "open": ["+z"]},
                     {"type": "plane", "point": [0, 0, 0.0245], "normal": [0, 0, -1],
                      "motion": {"type": "linear", "velocity": [0.5, 0, -0.05]}}]
    serial_and_parallel(case, "wall_shear")


def check_crossing_cut():
    """A fast grain through the bed and across the cuts (along x, the longest extent)."""
    grains = deck(18, 4, 2)
    grains["list"].append({"position": [0.003, 0.008, 0.012], "radius": 0.002, "velocity": [8.0, 0.0, 0.0]})
    serial_and_parallel(base_case(0.01, grains), "crossing_cut")


def check_on_cut():
    """Columns of grains whose x is exactly a cut (the cuts are quantiles of the grains' x)."""
    grains = deck(RANKS * 2, 3, 3, gap=1.0)
    serial_and_parallel(base_case(0.01, grains), "on_cut")


def check_empty_rank():
    """One grain: every rank but one holds none."""
    grains = {"material": "glass",
              "list": [{"position": [0.02, 0.02, 0.01], "radius": 0.002, "velocity": [0.3, 0.0, 0.0]}]}
    serial_and_parallel(base_case(0.02, grains), "empty_rank")


def check_restart():
    """Checkpointed on RANKS ranks, continued on 1 and on RANKS + 1: the uninterrupted serial run."""
    case = base_case(0.02, deck(18, 9, 6, jitter=0.05))
    case["output"] = {"checkpoint_interval": 0.01}
    full = write_case("restart_full", case)
    psy([full, "-o", os.path.join(WORK, "full.h5")], 0)
    half = dict(case)
    half["time"] = dict(case["time"], end=0.01)
    short = write_case("restart_half", half)
    for later in (0, RANKS + 1):
        out = os.path.join(WORK, f"cont_{later}.h5")
        psy([short, "-o", out], RANKS)
        psy(["--restart", out, "--set", "/time/end=0.02"], later)
        with h5py.File(os.path.join(WORK, "full.h5"), "r") as a, h5py.File(out, "r") as b:
            for name in ("particles/position", "particles/velocity", "particles/angular_velocity", "time"):
                expect(a[name][()].tobytes() == b[name][()].tobytes(),
                       f"restart from {RANKS} ranks on {max(later, 1)}: {name} differs from the uninterrupted run")
        print(f"restart: checkpointed on {RANKS} ranks, continued on {max(later, 1)}: bit-identical")


def check_runaway():
    """A grain that moves farther than its radius in one step stops every rank (exit 1) with the
    serial run's message: the grain named by its id."""
    grains = {"material": "glass", "list": [
        {"position": [0.01 * (1 + 2 * k), 0.02, 0.01], "radius": 0.002, "velocity": [0, 0, 0]} for k in range(4)]}
    grains["list"][2]["velocity"] = [150.0, 0.0, 0.0]  # 3 mm in a step of 2e-5 s
    path = write_case("runaway", base_case(0.002, grains))
    serial = psy([path, "-o", os.path.join(WORK, "runaway_1.h5")], 0, status=1)
    parallel = psy([path, "-o", os.path.join(WORK, f"runaway_{RANKS}.h5")], RANKS, status=1)
    line = next(l for l in serial.stderr.splitlines() if "diverged at step" in l)
    expect("particle 2 moved" in line, f"serial run: {line}")
    expect(line in parallel.stderr, f"on {RANKS} ranks rank 0 did not say\n{line}\n:\n{parallel.stderr}")
    expect("another rank" not in parallel.stderr, f"on {RANKS} ranks:\n{parallel.stderr}")
    print(f"runaway grain: stopped on {RANKS} ranks at the serial run's step, named as serial")


def check_sleep_refused():
    """Sleeping grains run on one process: under mpirun psy refuses them (exit 2, the pointer)."""
    case = base_case(0.002, deck(4, 2, 2))
    for law in ("grain_grain", "grain_wall"):
        case["contact"][law]["tangential"] = "sliding"
    case["solver"] = {"sleep": True}
    path = write_case("sleep", case)
    psy([path, "--check"], 0)
    p = psy([path, "-o", os.path.join(WORK, "sleep.h5")], RANKS, status=2)
    expect("/solver/sleep" in p.stderr and "one process" in p.stderr, f"psy under mpirun said:\n{p.stderr}")
    expect(not os.path.exists(os.path.join(WORK, "sleep.h5")), "a refused run wrote a result file")
    print(f"sleeping grains on {RANKS} ranks: refused, no result file")


def check_coupled_host_refuses():
    """The coupled host is one process: under mpirun it refuses (exit 2) instead of running the
    case once per rank into one file."""
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(RANKS), os.path.join(BIN, "giraffe"),
           "--quiet", os.path.join(ROOT, "cases", "03_bouncing_particle", "case.json"), "-o",
           os.path.join(WORK, "host.h5")]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=WORK, timeout=120)
    expect(p.returncode == 2, f"giraffe under mpirun exited {p.returncode}:\n{p.stderr}")
    expect("runs on one process" in p.stderr, f"giraffe under mpirun said:\n{p.stderr}")
    expect(not os.path.exists(os.path.join(WORK, "host.h5")), "giraffe under mpirun wrote a result file")
    print("giraffe under mpirun: refused, no result file")


globals()["check_" + CHECK]()
