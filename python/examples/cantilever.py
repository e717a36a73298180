# giraffe alone, from Python: a steel cantilever under a tip load, against P L^3 / (3 E I).
import math

import granular_rods as gr

model = gr.giraffe.ModelDef()
model.materials.append(gr.giraffe.MaterialDef("steel", 210e9, 0.3, 7850))  # E [Pa], nu, rho
rod = gr.giraffe.RodDef()
rod.name = "beam"
rod.material = 0
rod.diameter = 0.01  # [m]
rod.nodes = gr.giraffe.straight_nodes([0, 0, 0], [1, 0, 0], 10, gr.giraffe.ElementType.quadratic)
rod.supports.append(gr.giraffe.SupportDef())  # node 0 clamped: all six DOFs
model.rods.append(rod)
tip = gr.giraffe.LoadDef()
tip.node = len(rod.nodes) - 1
tip.force = [0, 0, -1.0]  # [N]
model.loads.append(tip)
model.solver.analysis = gr.giraffe.Analysis.static_analysis
beam = gr.giraffe.Model(model)
if not beam.solve_static(1).converged:
    raise SystemExit(1)
I = math.pi * 0.01**4 / 64.0
print(f"tip deflection {-beam.position(tip.node)[2]:.6e} m, "
      f"Euler-Bernoulli {1.0 / (3.0 * 210e9 * I):.6e} m")
