#!/usr/bin/python3
"""Cost of error-controlled steps against the cheapest fixed step at equal error, from a
scripts/study.py CSV with a fixed-dt family and a /time/tolerance family (cases/README.md
"Error-controlled steps").

  scripts/adaptive_vs_fixed.py STUDY.csv --fixed NAME --adaptive NAME --quantity Q [--cost cpu_s]

For each run of the adaptive family: its error of Q, the fixed family's cost at that error
(log-log interpolation between the two fixed runs that bracket it; outside their range the
nearest two, extrapolated, marked "extrapolated"), and the ratio adaptive / fixed cost. Prints
one line per run and the largest ratio; exit 1 when an adaptive error does not fall
monotonically with the tolerance.
"""
import argparse
import csv
import math
import sys


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv")
    p.add_argument("--fixed", required=True)
    p.add_argument("--adaptive", required=True)
    p.add_argument("--quantity", required=True)
    p.add_argument("--cost", default="cpu_s", help="cpu_s (default), steps or newton_iterations")
    a = p.parse_args(argv)
    rows = [r for r in csv.DictReader(open(a.csv)) if r["outcome"] == "completed"]
    key = "error:" + a.quantity
    fixed = sorted(((float(r[key]), float(r[a.cost])) for r in rows if r["family"] == a.fixed), key=lambda x: x[0])
    adaptive = [(float(r["/time/tolerance"]), float(r[key]), float(r[a.cost])) for r in rows
                if r["family"] == a.adaptive]
    if len(fixed) < 2 or not adaptive:
        raise SystemExit("adaptive_vs_fixed: need two fixed runs and an adaptive one")
    worst, previous, monotone = 0.0, math.inf, True
    for tol, err, cost in sorted(adaptive, reverse=True):
        k = next((i for i in range(1, len(fixed)) if fixed[i][0] >= err), len(fixed) - 1)
        (e0, c0), (e1, c1) = fixed[k - 1], fixed[k]
        s = (math.log(err) - math.log(e0)) / (math.log(e1) - math.log(e0))
        at = math.exp(math.log(c0) + s * (math.log(c1) - math.log(c0)))
        outside = not (fixed[0][0] <= err <= fixed[-1][0])
        ratio = cost / at
        worst = max(worst, ratio)
        monotone = monotone and err < previous
        previous = err
        print("tolerance %-8g error %.3g  %s %.4g  fixed at equal error %.4g%s  ratio %.2f"
              % (tol, err, a.cost, cost, at, " (extrapolated)" if outside else "", ratio))
    print("largest ratio %.2f; error %s with the tolerance" % (worst, "falls monotonically" if monotone else "does NOT fall monotonically"))
    return 0 if monotone else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
