#!/usr/bin/python3
"""Paper example 6.1 swept over the grain's speed from Python (the module granular_rods): the
rebound ratio v_out / v_in of the grain thrown back by the clamped rod against its speed.

Each speed is one run of cases/paper/6.1_elastic to 3 ms after the first contact (the grain
starts 0.0375 m from touching the rod's node spheres); the rebound is the grain's speed along +y
at the end over its initial speed (the rod keeps the rest, the drag a little). Writes
grain_speed_rebound.csv and grain_speed_rebound.png into OUT.

    PYTHONPATH=build/python /usr/bin/python3 scripts/sweep_grain_speed.py OUT [--speeds 20 40 60 80]
"""
import argparse
import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import granular_rods as gr  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "paper" / "6.1_elastic" / "case.json"
GAP = 0.0375  # [m] the grain's surface to the rod's node spheres at t = 0
AFTER_CONTACT = 0.003  # [s] simulated after the first contact


def rebound(speed):
    """v_out / v_in of the grain shot at `speed` [m/s]."""
    case = gr.Case.load(str(CASE), set={"/particles/list/0/velocity": [0, -speed, 0],
                                        "/time/end": GAP / speed + AFTER_CONTACT})
    sim = gr.Simulation(case, threads=1)
    sim.run()
    return sim.grains.velocity[0, 1] / speed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--speeds", type=float, nargs="+", default=[10, 20, 30, 40, 60, 80, 100])
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [(v, rebound(v)) for v in args.speeds]
    with open(args.out / "grain_speed_rebound.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["speed_m_per_s", "rebound_ratio"])
        writer.writerows(rows)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([v for v, _ in rows], [e for _, e in rows], "o-")
    ax.set_xlabel("grain speed [m/s]")
    ax.set_ylabel("rebound v_out / v_in")
    ax.set_title("6.1: a grain shot at a clamped steel rod")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out / "grain_speed_rebound.png", dpi=120)
    for v, e in rows:
        print(f"{v:6.1f} m/s: rebound {e:.4f}")


if __name__ == "__main__":
    main()
