#!/usr/bin/python3
"""Seeded fuzzing of the case reader and the set-up: mutants of the shipped cases go to
`--check`, a sample of the valid ones to a short run. Fails on a signal, a hang, an internal
error, a refusal whose message names no JSON pointer, or a completed run with a non-finite
energy. Inputs that once failed live in tests/data/fuzz_regressions/ and are replayed first.

Run by CTest (label `cli`) as: fuzz_cases.py BIN_DIR [--mutants N] [--runs N] [--seed S]
  [--faults N] (N restarts of a checkpoint with one flipped byte, and runs writing to /dev/null,
  a directory and a FIFO) [--keep DIR]  (write each failing mutant to DIR, to add it to the regression corpus)
Prints the outcomes by class.
"""
import argparse
import collections
import concurrent.futures
import copy
import glob
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REGRESSIONS = os.path.join(ROOT, "tests", "data", "fuzz_regressions")
CHECK_TIMEOUT = 30  # s; --check of the largest case takes about 1 s
RUN_TIMEOUT = 240  # s; the slowest valid mutant seen (a sieve with 25 um rods, 53 cut-backs) stops after 90 s

EXTREMES = [0, -1, 1e300, -1e300, 5e-324, 1e-300, 1e-15, 2147483647, -2147483648, 2 ** 40,
            1e15, 0.4999999999, -0.9999999999, 1000, "", "auto", None, True, [], {}]


def seeds():
    """(name, case as JSON text) of every shipped case and of the corpus bases."""
    out = []
    for path in sorted(glob.glob(os.path.join(ROOT, "cases", "**", "*.json"), recursive=True)):
        if os.path.basename(path) != "schema.json":
            out.append((os.path.relpath(path, ROOT), json.dumps(json.load(open(path)))))
    corpus = json.load(open(os.path.join(ROOT, "tests", "data", "broken_cases.json")))
    for name, base in corpus["bases"].items():
        out.append(("broken_cases:" + name, json.dumps(base)))
    return out


def slots(node, path=()):
    """Every (container, key) in the JSON tree down to depth 30, with its path."""
    if len(path) > 30:
        return
    if isinstance(node, dict):
        for k in list(node):
            yield node, k, path + (k,)
            yield from slots(node[k], path + (k,))
    elif isinstance(node, list):
        for i in range(min(len(node), 8)):  # large lists: the first entries stand for the rest
            yield node, i, path + (i,)
            yield from slots(node[i], path + (i,))


def numeric_slots(case):
    return [(c, k) for c, k, _ in slots(case) if isinstance(c[k], (int, float)) and not isinstance(c[k], bool)]


def mutate_tree(case, rng):
    """One structural mutation of a parsed case; returns its name."""
    all_slots = list(slots(case))
    if not all_slots:
        return "none"
    kind = rng.choice(["delete", "type", "extreme", "extreme", "extreme", "scale", "huge_array",
                       "empty_array", "node_index", "zero_length_rod", "coincident_grains",
                       "extreme", "grain_on_rod"])
    if kind == "delete":
        c, k, _ = rng.choice([s for s in all_slots if isinstance(s[0], dict)] or all_slots)
        del c[k]
    elif kind == "type":
        c, k, _ = rng.choice(all_slots)
        v = c[k]
        c[k] = rng.choice([str(v)[:20], [v], {"value": v}, None, 1, True])
    elif kind == "extreme":
        nums = numeric_slots(case)
        c, k = rng.choice(nums) if nums and rng.random() < 0.8 else rng.choice(all_slots)[:2]
        c[k] = rng.choice(EXTREMES)
    elif kind == "scale":
        nums = numeric_slots(case)
        if not nums:
            return "none"
        c, k = rng.choice(nums)
        c[k] = c[k] * rng.choice([1e-6, 1e-3, -1, 1e3, 1e6, 1e12])
    elif kind == "huge_array":
        c, k, _ = rng.choice(all_slots)
        c[k] = [c[k] if len(json.dumps(c[k])) < 200 else 0.0] * 1000 if rng.random() < 0.5 else [0.0] * 100000
    elif kind == "empty_array":
        arrays = [s for s in all_slots if isinstance(s[0][s[1]], list)]
        c, k, _ = rng.choice(arrays or all_slots)
        c[k] = []
    elif kind == "node_index":
        refs = [s for s in all_slots if s[1] == "node"]
        if not refs:
            return "none"
        c, k, _ = rng.choice(refs)
        c[k] = rng.choice([-1, 10 ** 6, 2147483647, 1.5])
    elif kind == "zero_length_rod":
        rods = case.get("rods")
        if not isinstance(rods, list) or not rods or not isinstance(rods[0], dict):
            return "none"
        rod = rng.choice(rods)
        if "from" in rod:
            rod["to"] = copy.deepcopy(rod["from"])
        elif isinstance(rod.get("nodes"), list) and len(rod["nodes"]) > 1:
            rod["nodes"][1] = copy.deepcopy(rod["nodes"][0])
    elif kind == "grain_on_rod":
        # a grain moved onto a rod's node or end (refused: a grain-rod overlap at t = 0)
        rods = case.get("rods")
        grains = case.get("particles", {}).get("list") if isinstance(case.get("particles"), dict) else None
        if not isinstance(rods, list) or not rods or not isinstance(grains, list) or not grains:
            return "none"
        rod, grain = rng.choice(rods), rng.choice(grains)
        points = [rod.get("from"), rod.get("to")] + (rod["nodes"] if isinstance(rod.get("nodes"), list) else [])
        points = [p for p in points if isinstance(p, list) and len(p) == 3]
        if not points or not isinstance(grain, dict):
            return "none"
        grain["position"] = copy.deepcopy(rng.choice(points))
    elif kind == "coincident_grains":
        grains = case.get("particles", {}).get("list") if isinstance(case.get("particles"), dict) else None
        if not isinstance(grains, list) or not grains:
            return "none"
        a = rng.choice(grains)
        b = copy.deepcopy(a)
        if isinstance(b, dict) and isinstance(a, dict) and "position" in a:
            b["position"] = copy.deepcopy(a["position"])
        grains.append(b)
    return kind


def mutate_text(text, rng):
    """Mutations below the JSON level."""
    kind = rng.choice(["truncate", "duplicate_key", "non_finite", "nul_key", "nesting"])
    if kind == "nesting":
        nums = [m for m in re.finditer(r"(?<=: )-?[0-9][0-9.e+-]*", text)]
        if not nums:
            return kind, text
        m = rng.choice(nums)
        depth = rng.choice([50, 5000, 100000])
        return kind, text[:m.start()] + "[" * depth + m.group(0) + "]" * depth + text[m.end():]
    if kind == "truncate":
        return kind, text[:rng.randrange(len(text))]
    if kind == "duplicate_key":
        keys = [m for m in re.finditer(r'"([a-z_]+)":\s*([-0-9.e]+|"[^"]*")', text)]
        if not keys:
            return kind, text
        m = rng.choice(keys)
        return kind, text[:m.end()] + ', "%s": %s' % (m.group(1), m.group(2)) + text[m.end():]
    if kind == "non_finite":
        nums = [m for m in re.finditer(r"(?<=: )-?[0-9][0-9.e+-]*", text)]
        if not nums:
            return kind, text
        m = rng.choice(nums)
        return kind, text[:m.start()] + rng.choice(["1e999", "NaN", "Infinity", "-1e400"]) + text[m.end():]
    quote = [m.start() for m in re.finditer(r'"[a-z_]+":', text)]
    if not quote:
        return kind, text
    i = rng.choice(quote) + 1
    return kind, text[:i] + "\x00" + text[i:]


def make_mutant(seed_list, weights, rng):
    name, seed_text = rng.choices(seed_list, weights)[0]
    case = json.loads(seed_text)
    if rng.random() < 0.25:
        kind, text = mutate_text(json.dumps(case, indent=1), rng)
    else:
        kinds = [mutate_tree(case, rng) for _ in range(rng.choice([1, 1, 2, 3]))]
        kind, text = "+".join(kinds), json.dumps(case, allow_nan=False) if ok_json(case) else json.dumps(case)
    return name, kind, text


def ok_json(case):
    try:
        json.dumps(case, allow_nan=False)
        return True
    except ValueError:
        return False


POINTER = re.compile(r"error: .*?: /[^\n]*?: ")


def classify(rc, err, timed_out, run):
    """The outcome class of one invocation; classes in FAILURES fail the test."""
    if timed_out:
        return "hang"
    if any(s in err for s in ("AddressSanitizer", "LeakSanitizer", "runtime error:")):
        return "crash message"
    if rc < 0:
        return "signal %d" % -rc
    if "internal error" in err:
        return "internal error"
    if any(s in err for s in ("terminate called", "Segmentation")):
        return "crash message"
    if rc == 0:
        return "completed" if run else "valid"
    if rc == 2:
        errors = [l for l in err.splitlines() if ": error: " in l]
        if len(errors) == 1 and POINTER.search(errors[0]):
            return "refused with pointer"
        return "refused without pointer"
    if rc == 1 and run and "run stopped:" in err:
        return "stopped"
    if rc == 3:
        return "output error"
    return "exit %d" % rc


FAILURES = {"hang", "internal error", "crash message", "refused without pointer", "non-finite energy",
            "output target written", "silent checkpoint corruption", "silently different"}


def failed(outcome):
    return outcome in FAILURES or outcome.startswith("signal")


def invoke(bin_dir, program, path, extra, timeout):
    try:
        p = subprocess.run([os.path.join(bin_dir, program), *extra, path], capture_output=True,
                           text=True, errors="replace", timeout=timeout, cwd=os.path.dirname(path))
        return p.returncode, p.stderr, False
    except subprocess.TimeoutExpired:
        return 0, "", True


def check_one(bin_dir, path, programs):
    out = []
    for program in programs:
        rc, err, hung = invoke(bin_dir, program, path, ["--check"], CHECK_TIMEOUT)
        out.append((program, classify(rc, err, hung, False), err))
    return out


DT = re.compile(r"dt = ([0-9.eE+-]+) s")


def run_one(bin_dir, path):
    """A short run: 20 steps of the mutant's own step (read from its --check line for "auto")."""
    try:
        dt = json.load(open(path))["time"]["dt"]
    except (ValueError, KeyError, TypeError):
        dt = None
    if not isinstance(dt, (int, float)) or isinstance(dt, bool):
        rc, err, hung = invoke(bin_dir, "giraffe", path, ["--check"], CHECK_TIMEOUT)
        m = DT.search(err)
        if rc != 0 or not m:
            return None
        dt = float(m.group(1))
    h5 = path[:-5] + ".h5"
    rc, err, hung = invoke(bin_dir, "giraffe", path, ["--quiet", "--threads", "1", "-o", h5, "--set", "/time/end=%r" % (20 * dt),
                                                      "--set", "/time/output_interval=%r" % (5 * dt)], RUN_TIMEOUT)
    outcome = classify(rc, err, hung, True)
    if outcome == "completed":
        with h5py.File(h5, "r") as f:
            if "energy/total" in f and not numpy.isfinite(f["energy/total"][:]).all():
                outcome = "non-finite energy"
    return outcome, err


SMALL_RUN = {"description": "two beads over a floor", "time": {"end": 0.002, "dt": 1e-5, "output_interval": 5e-4},
             "gravity": [0, 0, -9.81], "materials": {"glass": {"E": 1e7, "nu": 0.3, "density": 2500}},
             "particles": {"material": "glass", "list": [{"position": [0, 0, 0.02], "radius": 0.01},
                                                         {"position": [0.03, 0, 0.02], "radius": 0.01}]},
             "walls": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]}],
             "output": {"checkpoint_interval": 0.001}}


def fault_runs(bin_dir, work, count, rng):
    """Runs against faulty output targets and restarts of checkpoints with a flipped byte:
    (family, outcome, stderr) each; outcomes in FAILURES fail the test."""
    case = os.path.join(work, "small_run.json")
    with open(case, "w") as f:
        json.dump(SMALL_RUN, f)
    program = os.path.join(bin_dir, "psy")

    def call(*args):
        p = subprocess.run([program, "--quiet", "--threads", "1", *args], capture_output=True, text=True,
                           errors="replace", timeout=RUN_TIMEOUT, cwd=work)
        return p.returncode, p.stderr

    out = []
    folder, fifo = os.path.join(work, "target_dir"), os.path.join(work, "target_fifo")
    os.makedirs(folder, exist_ok=True)
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    for target, want in (("/dev/null", 0), (folder, 3), (fifo, 3)):
        rc, err = call(case, "-o", target)
        intact = os.path.exists("/dev/null") and not os.path.isfile("/dev/null") and os.path.isdir(folder) \
            and not os.listdir(folder) and not os.path.isfile(fifo)
        out.append(("output target", "as documented" if rc == want and intact else "output target written", err))
    good = os.path.join(work, "checkpointed.h5")
    rc, err = call(case, "-o", good)
    if rc != 0:
        return out + [("checkpoint bytes", "internal error", err)]
    reference = os.path.join(work, "reference.h5")
    shutil.copy(good, reference)
    call("--restart", reference, "--set", "/time/end=0.003")
    with h5py.File(reference, "r") as f:
        want = f["particles/position"][-1].copy()
    chunks = []
    with h5py.File(good, "r") as f:
        slot = f["checkpoint"].attrs["current"]
        group = f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot]
        group.visititems(lambda name, o: chunks.extend(
            (o.id.get_chunk_info(k).byte_offset, o.id.get_chunk_info(k).size)
            for k in range(o.id.get_num_chunks())) if isinstance(o, h5py.Dataset) and o.size else None)
    size = os.path.getsize(good)
    for k in range(count):
        in_checkpoint = k % 2 == 0
        if in_checkpoint:
            start, length = rng.choice(chunks)
            offset = start + rng.randrange(length)
        else:
            offset = rng.randrange(size // 3, 2 * size // 3)
        path = os.path.join(work, "flipped%d.h5" % k)
        shutil.copy(good, path)
        with open(path, "r+b") as f:
            f.seek(offset)
            b = f.read(1)
            f.seek(offset)
            f.write(bytes([b[0] ^ (1 << rng.randrange(8))]))
        rc, err = call("--restart", path, "--set", "/time/end=0.003")
        if rc == 2 and err.count("\n") == 1:
            outcome = "refused with reason"
        elif rc == 0 and not in_checkpoint:
            with h5py.File(path, "r") as f:
                same = numpy.array_equal(f["particles/position"][-1], want)
            outcome = "continued identically" if same else "silently different"
        else:
            outcome = "silent checkpoint corruption" if rc == 0 else "signal %d" % -rc if rc < 0 else "exit %d" % rc
        out.append(("checkpoint bytes", outcome, err))
    return out


def programs_for(text):
    return ["giraffe"] + ([] if '"rods"' in text else ["psy"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin")
    ap.add_argument("--mutants", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--faults", type=int, default=0,
                    help="restarts of checkpoints with a flipped byte (and the output-target runs)")
    ap.add_argument("--keep")
    args = ap.parse_args()
    bin_dir = os.path.abspath(args.bin)
    work = tempfile.mkdtemp(prefix="fuzz_cases_")
    try:
        failures = []
        # The regression corpus first: each input that once failed.
        replayed = 0
        for path in sorted(glob.glob(os.path.join(REGRESSIONS, "*.json"))):
            local = os.path.join(work, "regression_" + os.path.basename(path))
            shutil.copy(path, local)
            text = open(path, errors="replace").read()
            for program, outcome, err in check_one(bin_dir, local, programs_for(text)):
                replayed += 1
                if failed(outcome):
                    failures.append("%s (%s): %s: %s" % (os.path.basename(path), program, outcome, err.strip()[:300]))
        rng = random.Random(args.seed)
        seed_list = seeds()
        # The large cases (the four sieves, the grass field) cost 5-10 small ones per --check:
        # drawn 5 times less often.
        weights = [0.2 if len(text) > 50000 else 1.0 for _, text in seed_list]
        mutants = []
        for i in range(args.mutants):
            name, kind, text = make_mutant(seed_list, weights, rng)
            path = os.path.join(work, "m%05d.json" % i)
            with open(path, "w", errors="surrogateescape") as f:
                f.write(text)
            mutants.append((path, name, kind, programs_for(text)))
        counts = collections.Counter()
        valid = []
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            results = pool.map(lambda m: check_one(bin_dir, m[0], m[3]), mutants)
            for (path, name, kind, _), res in zip(mutants, results):
                for program, outcome, err in res:
                    counts["check " + outcome] += 1
                    if failed(outcome):
                        failures.append("%s from %s [%s] (%s --check): %s: %s" % (
                            os.path.basename(path), name, kind, program, outcome, err.strip()[:300]))
                        if args.keep:
                            os.makedirs(args.keep, exist_ok=True)
                            shutil.copy(path, os.path.join(args.keep, "%s_%s" % (program, os.path.basename(path))))
                if res[0][1] == "valid":
                    valid.append(path)
            sample = random.Random(args.seed + 1).sample(valid, min(args.runs, len(valid)))
            for path, res in zip(sample, pool.map(lambda p: run_one(bin_dir, p), sample)):
                if res is None:
                    continue
                outcome, err = res
                counts["run " + outcome] += 1
                if failed(outcome):
                    failures.append("%s (short run): %s: %s" % (os.path.basename(path), outcome, err.strip()[:300]))
                    if args.keep:
                        os.makedirs(args.keep, exist_ok=True)
                        shutil.copy(path, os.path.join(args.keep, "run_" + os.path.basename(path)))
        if args.faults:
            for family, outcome, err in fault_runs(bin_dir, work, args.faults, random.Random(args.seed + 2)):
                counts["%s: %s" % (family, outcome)] += 1
                if failed(outcome) or classify(0, err, False, True) == "crash message":
                    failures.append("%s: %s: %s" % (family, outcome, err.strip()[:300]))
        print("fuzz: seed %d, %d mutants of %d cases, %d regression inputs replayed" % (
            args.seed, args.mutants, len(seed_list), replayed))
        for outcome, n in sorted(counts.items()):
            print("  %-40s %d" % (outcome, n))
        if failures:
            print("%d failures:" % len(failures))
            print("\n".join(failures[:60]))
            sys.exit(1)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
