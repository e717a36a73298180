#!/usr/bin/python3
"""Stability map: runs a grid of overrides of one case and colours each run by its outcome.

    scripts/stability_map.py CASE.json --x PTR=RANGE --y PTR=RANGE --out DIR
        [--program giraffe|psy] [--set PTR=VALUE]... [--x-per KEY] [--y-per KEY]
        [--x-factor F] [--y-factor F] [--theory KEY]... [--jobs N] [--title TEXT]

RANGE: "a,b,c", "lo:hi:n" (linear) or "lo:hi:n:log". --y-per KEY: the RANGE is in units of the
run's step limit KEY (e.g. hertz_contact_time: the y axis is dt / t_c), read from a probe run
at the first grid point. --y-factor F: the value set is F times the grid value (a speed along
-y: --y /particles/list/0/velocity/1=5:50:10 --y-factor -1). --theory KEY: overlays the limit
KEY that each run prints before its first step (the column's value, in the axis' units);
"KEY*F": F times it.

Outcomes (scripts/runlib.py): ok; energy blow-up (the energy guard stopped the run); stopped
(divergence or Newton failure, with its cause); pass-through (a grain's centre crossed a rod's
axis while in contact); missed contact (a grain-rod pair first seen deeper than the smaller
radius). Writes DIR/map.csv (one row per run, with max |E - E0| / E0 of /energy/total), DIR/boundary.csv (per x: the largest ok y below
the first failing one, their midpoint, and each theory value) and DIR/map.png.
"""
import argparse
import csv
import json
import os
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runlib  # noqa: E402

COLOURS = {"ok": "#2e8b57", "energy blow-up": "#d62728", "stopped": "#7f7f7f",
           "pass-through": "#ff7f0e", "missed contact": "#9467bd"}


def axis(spec):
    ptr, rng = spec.split("=", 1)
    return ptr, runlib.parse_range(rng)


def remove_result(path):
    for p in (path, os.path.splitext(path)[0] + ".xmf"):
        if os.path.exists(p):
            os.remove(p)


def limit_value(result, key):
    lim = result.limit(key)
    if lim is None:
        raise SystemExit("stability_map: the run does not report the step limit %r (has: %s)"
                         % (key, ", ".join(result.limits) or "none"))
    return lim["limit"]


def run_grid(case, xs, ys, x_ptr, y_ptr, out_dir, program="giraffe", sets=(), x_per=None,
             y_per=None, x_factor=1.0, y_factor=1.0, jobs=1):
    """Runs every (x, y); returns rows of dicts with the grid values (in the axis' units), the
    values set, the outcome and the run's report."""
    os.makedirs(out_dir, exist_ok=True)
    base = dict(s.split("=", 1) for s in sets)

    def probe(over, key):
        r = runlib.run_case(program, case, {**base, **over}, os.path.join(out_dir, "probe.h5"))
        value = limit_value(r, key)
        remove_result(r.result)
        return value

    # Units: --x-per from one probe at the case's own values; --y-per per column (the limit may
    # depend on x), each probe with x set when x is in absolute units.
    x_unit = probe({}, x_per) if x_per else 1.0
    y_units = [probe({} if x_per else {x_ptr: x_factor * x}, y_per) if y_per else 1.0 for x in xs]
    def one(ij):
        i, j = ij
        x, y = xs[i], ys[j]
        over = {**base, x_ptr: x_factor * x * x_unit, y_ptr: y_factor * y * y_units[i]}
        path = os.path.join(out_dir, "run_%d_%d.h5" % (i, j))
        r = runlib.run_case(program, case, over, path)
        cls, cause = runlib.outcome(r)
        row = {"x": x, "y": y, "y_unit": y_units[i], "x_set": over[x_ptr], "y_set": over[y_ptr], "outcome": cls,
               "cause": cause, "status": r.exit_status, "energy_growth": r.attrs.get("energy_growth", ""),
               "pass_through": r.stat("pass_through"), "deep_first_contact": r.stat("deep_first_contact"),
               "energy_error": r.energy_error(), "cpu_seconds": round(r.cpu_s, 3),
               "limits": r.limits}
        remove_result(path)
        return row

    grid = [(i, j) for i in range(len(xs)) for j in range(len(ys))]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        rows = list(pool.map(one, grid))
    return rows


def theory_key(spec):
    """"KEY" or "KEY*FACTOR" (a theory that is a multiple of a reported limit)."""
    key, _, factor = spec.partition("*")
    return key, float(factor) if factor else 1.0


def boundaries(rows, theories=()):
    """Per x (ascending y): the largest ok y below the first failing run, the first failing y,
    their midpoint and outcome, and each theory's value (the run's limit in the y axis' units)."""
    out = []
    for x in sorted({r["x"] for r in rows}):
        col = sorted((r for r in rows if r["x"] == x), key=lambda r: r["y"])
        first_bad = next((k for k, r in enumerate(col) if r["outcome"] != "ok"), None)
        b = {"x": x, "y_ok": "", "y_fail": "", "y_boundary": "", "fail_outcome": ""}
        if first_bad is not None:
            b["y_fail"] = col[first_bad]["y"]
            b["fail_outcome"] = col[first_bad]["outcome"]
            if first_bad > 0:
                b["y_ok"] = col[first_bad - 1]["y"]
                b["y_boundary"] = 0.5 * (b["y_ok"] + b["y_fail"])
        for spec in theories:
            key, factor = theory_key(spec)
            values = [r["limits"][key]["limit"] for r in col if key in r["limits"]]
            b["theory_" + spec] = factor * values[0] / col[0]["y_unit"] if values else ""
        out.append(b)
    return out


def write_csv(path, rows):
    keys = [k for k in rows[0] if k != "limits"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def draw(path, rows, bounds, theories, xlabel, ylabel, title, xlog, ylog):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for cls in runlib.OUTCOMES:
        pts = [r for r in rows if r["outcome"] == cls]
        if pts:
            ax.scatter([r["x"] for r in pts], [r["y"] for r in pts], c=COLOURS[cls], s=36,
                       marker="s", label="%s (%d)" % (cls, len(pts)))
    styles = ["-", "--", ":", "-."]
    for k, key in enumerate(theories):
        pts = [(b["x"], b["theory_" + key]) for b in bounds if b["theory_" + key] != ""]
        if pts:
            ax.plot(*zip(*pts), "k" + styles[k % len(styles)], label="theory: " + key)
    meas = [(b["x"], b["y_boundary"]) for b in bounds if b["y_boundary"] != ""]
    if meas:
        ax.plot(*zip(*meas), "b^", ms=5, label="measured boundary")
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("--x", required=True, help="PTR=RANGE")
    p.add_argument("--y", required=True, help="PTR=RANGE")
    p.add_argument("--out", required=True)
    p.add_argument("--program", default="giraffe", choices=["giraffe", "psy"])
    p.add_argument("--set", action="append", default=[], help="PTR=VALUE for every run")
    p.add_argument("--x-per", help="the x RANGE is in units of this step limit")
    p.add_argument("--y-per", help="the y RANGE is in units of this step limit")
    p.add_argument("--x-factor", type=float, default=1.0)
    p.add_argument("--y-factor", type=float, default=1.0)
    p.add_argument("--theory", action="append", default=[], help="step limit to overlay")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--title", default="")
    a = p.parse_args()
    (x_ptr, xs), (y_ptr, ys) = axis(a.x), axis(a.y)
    rows = run_grid(a.case, xs, ys, x_ptr, y_ptr, a.out, a.program, a.set, a.x_per,
                            a.y_per, a.x_factor, a.y_factor, a.jobs)
    bounds = boundaries(rows, a.theory)
    write_csv(os.path.join(a.out, "map.csv"), rows)
    write_csv(os.path.join(a.out, "boundary.csv"), bounds)
    label = lambda ptr, per: ptr + (" / " + per if per else "")  # noqa: E731
    log = lambda v: len(v) > 2 and v[0] > 0 and abs((v[2] / v[1]) - (v[1] / v[0])) < 1e-6 * (v[1] / v[0])  # noqa: E731
    draw(os.path.join(a.out, "map.png"), rows, bounds, a.theory, label(x_ptr, a.x_per),
         label(y_ptr, a.y_per), a.title or os.path.basename(os.path.dirname(os.path.abspath(a.case))),
         log(xs), log(ys))
    for b in bounds:
        print(json.dumps(b))


if __name__ == "__main__":
    main()
