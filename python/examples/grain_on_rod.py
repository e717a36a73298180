# The paper's example 6.1 from Python: a grain shot at a clamped rod, pushed sideways by a
# force of our own; the result file is the giraffe executable's.
import sys

import numpy as np

import granular_rods as gr

case = gr.Case.load("cases/paper/6.1_elastic/case.json", set={"/time/end": 0.0015})
sim = gr.Simulation(case, output=sys.argv[1] if len(sys.argv) > 1 else None, threads=1)
grain = sim.grains.position[0]  # a read-only view: follows the grain, copies nothing
tip = sim.rods.offsets[1] - 1   # the rod's last node
closest = []
sim.on_step(lambda s: closest.append(np.linalg.norm(grain - s.rods.position[tip])), every=10)
sim.grains.external_force[0] = [0.2, 0.0, 0.0]  # [N], from now on
sim.run()
print(f"t = {sim.time:.4g} s after {sim.steps} steps; grain at {np.round(grain, 4)} m, "
      f"moving at {sim.grains.velocity[0, 1]:+.2f} m/s along y")
print(f"closest to the rod's tip {min(closest):.4f} m; the push did {sim.energy['grain_applied_work']:.3g} J")
