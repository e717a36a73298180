"""Shared by the tests of the Python module granular_rods (CTest label `python`): paths, the
giraffe executable, and result files read dataset by dataset. CTest runs them from the source
tree with PYTHONPATH=BUILD/python and GRANULAR_RODS_BIN=BUILD/bin."""
import os
import pathlib
import subprocess

import h5py

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("GRANULAR_RODS_BIN", ROOT / "build" / "bin"))


def case_path(name):
    """The shipped case cases/NAME/case.json."""
    return str(ROOT / "cases" / name / "case.json")


def giraffe(*args):
    """Runs the giraffe executable quietly on one thread; returns the completed process."""
    return subprocess.run([str(BIN / "giraffe"), "--quiet", "--threads", "1", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def datasets(path, checkpoints=True):
    """Every dataset of a result file by name, the wall-time ones aside (stats/*seconds and the
    checkpoints' copy of them); without `checkpoints`, the checkpoint group aside too."""
    out = {}

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset) or "seconds" in name:
            return
        if checkpoints or not name.startswith("checkpoint/"):
            out[name] = obj[()]
    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return out


def same_bits(a, b):
    """Two {name: array} of the same names and the same bytes."""
    assert sorted(a) == sorted(b)
    for name in a:
        assert a[name].dtype == b[name].dtype and a[name].shape == b[name].shape, name
        assert a[name].tobytes() == b[name].tobytes(), name
