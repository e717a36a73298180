// giraffe: the host (Sect. 5). Runs any case — rods, grains or both — through coupling.
#include "coupling/simulation.hpp"
#include "io/run_loop.hpp"

int main(int argc, char** argv) {
  return io::run_program(
      argc, argv, "giraffe",
      "Runs a case of rods, grains or both (the host of the coupled DEM-FEM scheme).",
      [](io::CaseInput& in) -> std::unique_ptr<io::Simulation> {
        return coupling::make_host_simulation(in);
      });
}
