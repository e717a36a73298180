// giraffe: the host (Sect. 5). Runs any case — rods, grains or both — through coupling.
#include <iostream>

#include "coupling/simulation.hpp"
#include "io/launcher.hpp"
#include "io/run_loop.hpp"

int main(int argc, char** argv) {
  // The coupled host is one process: under mpirun every rank would run the whole case into
  // the same result file. psy alone runs on MPI ranks.
  if (io::launched_ranks() > 1) {
    std::cerr << "giraffe: error: the coupled host runs on one process (psy alone runs on MPI "
                 "ranks): run giraffe without mpirun, with --threads for its cores\n";
    return 2;
  }
  return io::run_program(
      argc, argv, "giraffe",
      "Runs a case of rods, grains or both (the host of the coupled DEM-FEM scheme).",
      [](io::CaseInput& in) -> std::unique_ptr<io::Simulation> {
        return coupling::make_host_simulation(in);
      });
}
