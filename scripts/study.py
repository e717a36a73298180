#!/usr/bin/python3
"""Cost against error: run a case over a sweep of one JSON pointer, for one or more families of
overrides, and chart the error of quantities of interest against the cost.

  scripts/study.py CASE.json --sweep /time/dt=1e-6,5e-7,2.5e-7 [--family NAME PTR=VALUE ...]...
      --quantity Q [--quantity Q]... [--reference finest|richardson|FILE.h5|VALUE]
      [--repeat 3] [--jobs N] [--set PTR=VALUE]... --out DIR

Sweep and families. `--sweep PTR=V1,V2,...` lists the values of one pointer from coarse to fine
(the last is the finest). A family is a named set of overrides and gets its own curve; without
`--family` there is one family, "base". An override of a family that lists several values
(`/coupling/dem_substeps=1,2,4`) is that family's own sweep, run instead of the common one.
`--set` overrides apply to every run (e.g. a shorter `/time/end`). Values are JSON (a value
that is not JSON is a string); lists split at top-level commas, so `[0,0,1]` is one value.

Quantities, named by the result layout (cases/README.md "Result files"):
  particles/position:I, particles/velocity:I, particles/angular_velocity:I   grain I's history
  rods/position:NODE, rods/velocity:NODE, rods/rotation:NODE                  rod node's history
  supports/reaction:S:C        component C (0-5: force x y z, moment x y z) of support S
  energy/total                 the drift |E(t) - E0| / |E0| (needs no reference; over the
                               largest kinetic energy or external work where that is larger:
                               a scene that starts at rest has E0 = 0)
  any dataset with indices after the frame axis (energy/kinetic, ...); Q@end: the end value only.
  FILE.py:FUNCTION             FUNCTION(result path) -> (times, values, ...), e.g.
                               scripts/sieve_retained.py:retained (the retained fraction)

Error of a quantity against its reference:
  history: max over the output frames both runs have (same time) of |q(t) - q_ref(t)|
           (Euclidean norm over components), divided by the reference's range, the largest
           max_t - min_t of any of its components (|q_ref| where it is constant);
  @end:    |q(end) - q_ref(end)| / |q_ref(end)| (absolute where q_ref(end) = 0);
  energy/total: the drift itself, its maximum over the frames (or its end value with @end).
A run that stopped reports the error over the frames it wrote (column "frames").

References (`--reference`, default finest): `finest` the last sweep value of the first family
that runs the common sweep; `richardson` the extrapolation of the three finest of that family
(q3 + (q3 - q2) / (r^p - 1), r the refinement ratio, p the observed order, both printed); a
result file FILE.h5; a closed-form VALUE (JSON; for several quantities a list with one value
per quantity), compared with the end value.

Cost of a run: CPU seconds of the child (user + sys), wall seconds, steps (root attribute
"steps"), Newton iterations (root attribute "cost"), peak memory (ru_maxrss); the median of
`--repeat` runs. CPU seconds are the cost charted: on a shared machine wall time is noise.
Use `--jobs 1` for timings (parallel runs share the cores and the memory bandwidth).

Outcome of a run: completed; stopped (exit 1, the message after "run stopped:" kept);
failed (exit 2 or 3, or a signal); blow-up (completed, but a history or end error above 1:
the run left the quantity's whole range; the energy drift is reported, not judged). Every run is a row; none is dropped.

Writes DIR/study.csv (one row per run), DIR/work_precision.png (log error against log CPU
seconds, one curve per family, one panel per quantity) and DIR/convergence.png (log error
against the swept value, the fitted slope in the legend); result files in DIR/runs/.
"""
import argparse
import csv
import importlib.util
import json
import math
import os
import statistics
import sys
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runlib  # noqa: E402

COST = ["cpu_s", "wall_s", "steps", "newton_iterations", "peak_mb"]


def split_values(text):
    """Top-level comma split: "1,[0,0,1],2" -> ["1", "[0,0,1]", "2"]."""
    values, depth, start = [], 0, 0
    for k, c in enumerate(text):
        depth += c in "[{"
        depth -= c in "]}"
        if c == "," and depth == 0:
            values.append(text[start:k])
            start = k + 1
    values.append(text[start:])
    return [v.strip() for v in values if v.strip()]


def parse_assignment(text):
    if "=" not in text or not text.startswith("/"):
        raise SystemExit("study: expected PTR=VALUE with PTR a JSON pointer, found %r" % text)
    pointer, values = text.split("=", 1)
    return pointer, split_values(values)


def number(text):
    try:
        return float(json.loads(text))
    except (ValueError, TypeError):
        return float("nan")


class Quantity:
    def __init__(self, text):
        self.name = text
        self.at_end = text.endswith("@end")
        spec = text[:-4] if self.at_end else text
        self.function = None
        if ".py:" in spec:  # FILE.py:FUNCTION, a quantity computed from the result file
            file_name, function = spec.rsplit(":", 1)
            loader = importlib.util.spec_from_file_location("quantity_module", file_name)
            module = importlib.util.module_from_spec(loader)
            loader.loader.exec_module(module)
            self.function = getattr(module, function)
            spec = "derived"
        parts = spec.split(":")
        self.dataset = parts[0]
        self.indices = tuple(int(p) for p in parts[1:])
        self.drift = self.dataset == "energy/total"

    def series(self, path):
        """(times, values[F, components]) of this quantity in a result file."""
        if self.function:
            times, values = self.function(path)[:2]
            return np.asarray(times, float), np.asarray(values, float).reshape(len(times), -1)
        with h5py.File(path, "r") as f:
            times = f["time"][:]
            if self.dataset not in f:
                raise SystemExit("study: %s has no dataset %s" % (path, self.dataset))
            data = f[self.dataset][: len(times)]
        values = data[(slice(None),) + self.indices]
        values = values.reshape(len(times), -1).astype(float)
        if self.drift:
            e0 = values[0, 0] if len(values) else 0.0
            scale = abs(e0)
            with h5py.File(path, "r") as f:
                for name in ("energy/kinetic", "energy/external_work"):
                    if name in f and len(times):
                        scale = max(scale, float(np.max(np.abs(f[name][: len(times)]))))
            values = np.abs(values - e0) / (scale or 1.0)
        return times, values


def history_error(times, values, ref_times, ref_values):
    """Max over common frames of |q - q_ref|, over the reference's range (see the help)."""
    if len(times) == 0 or len(ref_times) == 0:
        return float("nan")
    scale = max(1e-300, abs(ref_times[-1]) + abs(ref_times[0])) * 1e-9
    j = np.searchsorted(ref_times, times)
    j = np.clip(j, 0, len(ref_times) - 1)
    common = np.abs(ref_times[j] - times) <= scale
    if not np.any(common):
        return float("nan")
    diff = np.linalg.norm(values[common] - ref_values[j[common]], axis=1)
    span = np.max(np.ptp(ref_values, axis=0))
    if span == 0:
        span = np.max(np.abs(ref_values)) or 1.0
    return float(np.max(diff) / span)


def end_error(value, ref):
    if not np.all(np.isfinite(value)):
        return float("inf")
    size = np.linalg.norm(ref)
    return float(np.linalg.norm(value - ref) / (size if size > 0 else 1.0))


class Reference:
    """What each quantity's error is measured against."""

    def __init__(self, kind, quantities, path=None, values=None, series=None):
        self.kind, self.quantities = kind, quantities
        self.path, self.values, self.series_ = path, values, series

    def error(self, k, q, path):
        times, values = q.series(path)
        if len(values) == 0:
            return float("nan")
        if q.drift:
            return float(values[-1, 0] if q.at_end else np.max(values))
        if self.values is not None:
            return end_error(values[-1], np.atleast_1d(np.asarray(self.values[k], float)))
        ref_times, ref_values = self.series_[k] if self.series_ else q.series(self.path)
        if q.at_end:
            return end_error(values[-1], ref_values[-1])
        return history_error(times, values, ref_times, ref_values)


def richardson(quantities, runs, swept):
    """Extrapolated series from the three finest runs (same frames); prints the observed order."""
    (h1, p1), (h2, p2), (h3, p3) = [(abs(number(v)), r) for v, r in runs[-3:]]
    ratio = max(h1 / h2, h2 / h1)
    if abs(max(h2 / h3, h3 / h2) - ratio) > 1e-6 * ratio:
        print("study: richardson: refinement ratios %.4g and %.4g differ; using %.4g"
              % (ratio, max(h2 / h3, h3 / h2), ratio))
    series = []
    for q in quantities:
        if q.drift:
            series.append(None)
            continue
        (t1, a), (t2, b), (t3, c) = q.series(p1), q.series(p2), q.series(p3)
        n = min(len(t1), len(t2), len(t3))
        a, b, c = a[:n], b[:n], c[:n]
        if q.at_end:
            a, b, c = a[-1:], b[-1:], c[-1:]
        d12 = np.max(np.linalg.norm(a - b, axis=1))
        d23 = np.max(np.linalg.norm(b - c, axis=1))
        order = math.log(d12 / d23) / math.log(ratio) if d12 > 0 and d23 > 0 else float("nan")
        print("study: richardson %s: observed order %.3f over %s (ratio %.4g)" % (q.name, order, swept, ratio))
        factor = ratio ** order - 1 if math.isfinite(order) and order > 0 else float("inf")
        extrapolated = c + (c - b) / factor
        series.append((t3[:n] if not q.at_end else t3[n - 1:n], extrapolated))
    return series


def frames(path):
    if not os.path.exists(path):
        return 0
    with h5py.File(path, "r") as f:
        return int(f["time"].shape[0]) if "time" in f else 0


def classify(outcome, errors):
    """errors: those of the history and end quantities (an energy drift is reported as is)."""
    if outcome.exit_status == 1:
        return "stopped"
    if outcome.exit_status != 0:
        return "failed"
    if any(not math.isfinite(e) or e > 1 for e in errors if not math.isnan(e)):
        return "blow-up"
    return "completed"


def fitted_slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys)
           if x > 0 and y > 0 and math.isfinite(x) and math.isfinite(y)]
    if len(pts) < 2:
        return float("nan")
    return float(np.polyfit([p[0] for p in pts], [p[1] for p in pts], 1)[0])


def plot(rows, quantities, families, out):
    """work_precision.png: a panel per quantity; convergence.png: a row per quantity and a
    column per swept pointer. Stopped, failed and blown-up runs: red crosses."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    swept_pointers = list(dict.fromkeys(swept for _, swept in families))
    n, m = len(quantities), len(swept_pointers)
    fig, axes = plt.subplots(1, n, figsize=(5.4 * n, 4.4), squeeze=False)
    fig2, axes2 = plt.subplots(n, m, figsize=(5.4 * m, 4.2 * n), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, q in enumerate(quantities):
        key = "error:" + q.name
        ax = axes[0][k]
        for c, (name, swept) in enumerate(families):
            colour = colours[c % len(colours)]
            ax2 = axes2[k][swept_pointers.index(swept)]
            mine = [r for r in rows if r["family"] == name]
            good = [r for r in mine if r["outcome"] == "completed" and r[key] > 0]
            ys = [r[key] for r in good]
            ax.loglog([r["cpu_s"] for r in good], ys, "o-", color=colour, label=name)
            hs = [abs(number(r[swept])) for r in good]
            ax2.loglog(hs, ys, "o-", color=colour, label="%s: slope %.2f" % (name, fitted_slope(hs, ys)))
            top = max([r[key] for r in rows if math.isfinite(r[key]) and r[key] > 0] or [1.0])
            for r in mine:
                if r["outcome"] == "completed":
                    continue
                e = r[key]
                y = e if math.isfinite(e) and 0 < e <= top else top
                ax.loglog([r["cpu_s"]], [y], "x", color="red", ms=9)
                ax2.loglog([abs(number(r[swept]))], [y], "x", color="red", ms=9)
        ax.set_xlabel("CPU time [s]")
        ax.set_ylabel("error of " + q.name)
        for j, swept in enumerate(swept_pointers):
            axes2[k][j].set_xlabel(swept)
            axes2[k][j].set_ylabel("error of " + q.name)
    for a in list(axes.flat) + list(axes2.flat):
        a.grid(True, which="both", alpha=0.3)
        if a.lines:
            a.legend(fontsize=7)
    if any(r["outcome"] != "completed" for r in rows):
        fig.suptitle("red x: stopped, failed or blown-up run (at its error, or at the top)", fontsize=8)
    fig.tight_layout()
    fig2.tight_layout()
    fig.savefig(os.path.join(out, "work_precision.png"), dpi=120)
    fig2.savefig(os.path.join(out, "convergence.png"), dpi=120)
    plt.close(fig)
    plt.close(fig2)


def parse_arguments(argv):
    p = argparse.ArgumentParser(prog="study.py", description=__doc__.split("\n\n")[0],
                                epilog=__doc__[__doc__.index("Sweep and"):],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case")
    p.add_argument("--sweep", required=True, help="PTR=V1,V2,... coarse to fine")
    p.add_argument("--family", nargs="+", action="append", metavar=("NAME", "PTR=VALUE"),
                   help="a named set of overrides, its own curve (repeatable)")
    p.add_argument("--quantity", action="append", required=True, help="quantity of interest (repeatable)")
    p.add_argument("--reference", default="finest", help="finest, richardson, FILE.h5 or a JSON value")
    p.add_argument("--repeat", type=int, default=1, help="runs per point; costs are the median")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (1 for timings)")
    p.add_argument("--set", action="append", default=[], metavar="PTR=VALUE", help="override for every run")
    p.add_argument("--program", choices=["psy", "giraffe"], help="default: psy without rods, else giraffe")
    p.add_argument("--threads", type=int, default=1, help="OpenMP threads of each run (default 1)")
    p.add_argument("--bin", help="folder of the executables (default build/bin)")
    p.add_argument("--timeout", type=float, help="seconds before a run is killed (a failed row)")
    p.add_argument("--out", required=True)
    return p.parse_args(argv)


def plan(args):
    """Runs as (family, swept pointer, overrides) in order, coarse to fine within a family."""
    common = {}
    for s in args.set:
        pointer, values = parse_assignment(s)
        common[pointer] = ",".join(values)
    sweep_pointer, sweep_values = parse_assignment(args.sweep)
    families = args.family or [["base"]]
    runs, curves = [], []
    for spec in families:
        name, fixed, own = spec[0], {}, None
        for text in spec[1:]:
            pointer, values = parse_assignment(text)
            if len(values) > 1:
                if own:
                    raise SystemExit("study: family %s sweeps two pointers" % name)
                own = (pointer, values)
            else:
                fixed[pointer] = values[0]
        pointer, values = own or (sweep_pointer, sweep_values)
        if not own and sweep_pointer in fixed:
            raise SystemExit("study: family %s fixes the swept pointer %s" % (name, sweep_pointer))
        curves.append((name, pointer))
        for v in values:
            runs.append((name, pointer, dict(common, **fixed, **{pointer: v})))
    return sweep_pointer, runs, curves


def main(argv):
    args = parse_arguments(argv)
    quantities = [Quantity(q) for q in args.quantity]
    sweep_pointer, runs, curves = plan(args)
    with open(args.case) as f:
        case = json.load(f)
    program = args.program or runlib.program_for(case)
    if not args.program:
        print("study: running %s (%s)" % (program, "the case has rods" if program == "giraffe" else "no rods in the case"))
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    case_file = os.path.abspath(args.case)

    def execute(index):
        name, _, overrides = runs[index]
        path = os.path.join(args.out, "runs", "%02d_%s.h5" % (index, name.replace("/", "_").replace(" ", "_")))
        outcomes = [runlib.run_case(program, case_file, overrides, path, args.bin, args.threads, args.timeout)
                    for _ in range(args.repeat)]
        print("study: %-12s %s -> exit %d, %.3g s CPU%s" % (
            name, " ".join("%s=%s" % kv for kv in overrides.items()), outcomes[0].exit_status,
            statistics.median(o.cpu_s for o in outcomes),
            (": " + outcomes[0].stop_message) if outcomes[0].stop_message else ""), flush=True)
        return outcomes

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(execute, range(len(runs))))

    reference = make_reference(args, quantities, runs, results, sweep_pointer, curves)
    pointers = []
    for _, _, overrides in runs:
        pointers += [p for p in overrides if p not in pointers]
    rows = []
    for (name, swept, overrides), outcomes in zip(runs, results):
        first = outcomes[0]
        row = {"family": name, "swept": swept}
        row.update({p: overrides.get(p, "") for p in pointers})
        for c in COST:
            row[c] = statistics.median(getattr(o, c) for o in outcomes)
        errors = []
        for k, q in enumerate(quantities):
            e = reference.error(k, q, first.result) if os.path.exists(first.result) else float("nan")
            row["error:" + q.name] = e
            if not q.drift:
                errors.append(e)
        row["frames"] = frames(first.result)
        row["exit_status"] = first.exit_status
        row["outcome"] = classify(first, errors)
        row["stop_message"] = first.stop_message
        row["result"] = os.path.relpath(first.result, args.out)
        rows.append(row)

    with open(os.path.join(args.out, "study.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in r.items()})
    for q in quantities:
        for name, swept in curves:
            good = [r for r in rows if r["family"] == name and r["outcome"] == "completed"]
            slope = fitted_slope([abs(number(r[swept])) for r in good], [r["error:" + q.name] for r in good])
            print("study: %s, family %s: fitted slope %.3f of log error against log %s" % (q.name, name, slope, swept))
    plot(rows, quantities, curves, args.out)
    print("study: wrote %s (%d runs), work_precision.png, convergence.png"
          % (os.path.join(args.out, "study.csv"), len(rows)))


def make_reference(args, quantities, runs, results, sweep_pointer, curves):
    ref = args.reference
    if ref.endswith(".h5"):
        print("study: reference: the result file %s" % ref)
        return Reference("file", quantities, path=ref)
    if ref not in ("finest", "richardson"):
        value = json.loads(ref)
        values = value if len(quantities) > 1 else [value]
        if len(values) != len(quantities):
            raise SystemExit("study: --reference VALUE: %d values for %d quantities" % (len(values), len(quantities)))
        print("study: reference: closed-form values %s, compared with the end values" % json.dumps(values))
        return Reference("value", quantities, values=values)
    family = next((name for name, swept in curves if swept == sweep_pointer), curves[0][0])
    mine = [(ov[sw], o[0].result) for (name, sw, ov), o in zip(runs, results)
            if name == family and o[0].exit_status == 0]
    if not mine:
        raise SystemExit("study: no completed run in family %s to serve as reference" % family)
    if ref == "finest":
        print("study: reference: the finest run of family %s (%s=%s)" % (family, sweep_pointer, mine[-1][0]))
        return Reference("finest", quantities, path=mine[-1][1])
    if len(mine) < 3:
        raise SystemExit("study: richardson needs three completed runs in family %s" % family)
    print("study: reference: Richardson extrapolation of family %s, %s=%s" % (
        family, sweep_pointer, ",".join(v for v, _ in mine[-3:])))
    series = richardson(quantities, mine, sweep_pointer)
    return Reference("richardson", quantities, path=mine[-1][1], series=series)


if __name__ == "__main__":
    main(sys.argv[1:])
