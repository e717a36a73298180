#!/usr/bin/python3
"""The cost of driving a run from Python (python/README.md, "Speed"), one thread:

1. Paper 6.1 (4000 steps, the grain's contact with the rod included): run() against a Python
   loop of step() that reads one value per step; the two alternated, CPU time, best of `rounds`.
2. Reading the state of 100k grains every step: a view (sim.grains.position, no copy) against
   a copy of it, per step, on a lattice of free grains (psy alone).

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python_stepping.py [--rounds 3]
"""
import argparse
import pathlib
import time

import numpy as np

import granular_rods as gr

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAPER_6_1 = str(ROOT / "cases" / "paper" / "6.1_elastic" / "case.json")


def cpu_seconds(work):
    start = time.process_time()
    work()
    return time.process_time() - start


def whole_run():
    gr.Simulation(gr.Case.load(PAPER_6_1), threads=1).run()


def stepped_run():
    sim = gr.Simulation(gr.Case.load(PAPER_6_1), threads=1)
    y = 0.0
    while sim.status == "running":
        sim.step()
        y += sim.grains.position[0, 1]  # one value read per step
    return y


def lattice(n_side):
    """n_side^3 glass grains (r = 1 mm) on a 3 mm lattice, at rest: no contact, no gravity."""
    g = np.arange(n_side) * 0.003
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    grains = [{"position": [float(a), float(b), float(c)], "velocity": [0, 0, 0], "radius": 0.001}
              for a, b, c in zip(x.ravel(), y.ravel(), z.ravel())]
    return gr.Case.from_dict({"time": {"end": 1.0, "dt": 1e-5},
                              "materials": {"glass": {"E": 63e9, "nu": 0.23, "density": 2500}},
                              "particles": {"material": "glass", "list": grains}})


def per_step_read(sim, read, steps):
    """Seconds per step of `read` after each of `steps` steps (the steps themselves left out)."""
    spent = 0.0
    for _ in range(steps):
        sim.step()
        start = time.perf_counter()
        read(sim)
        spent += time.perf_counter() - start
    return spent / steps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    runs, steps = [], []
    for _ in range(args.rounds):
        runs.append(cpu_seconds(whole_run))
        steps.append(cpu_seconds(stepped_run))
    print(f"6.1, 4000 steps: run() {min(runs):.3f} s, step() loop {min(steps):.3f} s CPU "
          f"(best of {args.rounds}): {min(steps) / min(runs):.2f}x")
    sim = gr.Simulation(lattice(47), threads=1)  # 103,823 grains
    view = per_step_read(sim, lambda s: s.grains.position, 20)
    copy = per_step_read(sim, lambda s: np.array(s.grains.position), 20)
    print(f"{len(sim.grains)} grains, per step: the view {1e6 * view:.1f} us, a copy of it {1e6 * copy:.0f} us")


if __name__ == "__main__":
    main()
