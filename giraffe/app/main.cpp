// giraffe: the host (Sect. 5). Runs any case — rods, grains or both — through coupling.
#include "coupling/simulation.hpp"
#include "psy/io/run_loop.hpp"

int main(int argc, char** argv) {
  return psy::io::run_program(
      argc, argv, "giraffe",
      "Runs a case of rods, grains or both (the host of the coupled DEM-FEM scheme).",
      [](psy::io::CaseInput& in) -> std::unique_ptr<psy::io::Simulation> {
        return coupling::make_host_simulation(in);
      });
}
