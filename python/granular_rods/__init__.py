"""granular_rods: grains (DEM, psy) and thin flexible rods (FEM, giraffe), coupled as in Gay Neto
& Campello (2016), from Python.

    import granular_rods as gr
    case = gr.Case.load("cases/paper/6.1_elastic/case.json", set={"/time/end": 0.001})
    sim = gr.Simulation(case, output="6.1.h5")
    sim.run()                      # the giraffe executable's run, the same result file
    sim.grains.position            # read-only numpy views on the simulator's memory

Case, CaseError, Simulation (with its Grains and Rods), RunFailure; psy and giraffe alone in the
submodules gr.psy and gr.giraffe. See python/README.md.
"""
from ._core import Case, CaseError, Grains, Rods, RunFailure, Simulation, giraffe, psy

__all__ = ["Case", "CaseError", "Grains", "Rods", "RunFailure", "Simulation", "giraffe", "psy"]
