#include "coupling/simulation.hpp"

#include <iostream>

#include "coupling/resolved_case.hpp"

namespace coupling {

std::unique_ptr<CoupledSimulation> make_simulation(const CaseDef& def, bool quiet) {
  const ResolvedCase resolved = resolve_case(def);
  if (!quiet)
    for (const std::string& line : resolved.lines) std::cerr << "coupling: " << line << "\n";
  auto sim = std::make_unique<CoupledSimulation>(resolved, quiet);
  if (!quiet && sim->world() && sim->world()->spin_free() && resolved.law.friction == 0.0)
    std::cerr << "coupling: psy: no friction anywhere (grains, walls, rods): no moment acts on the grains, their "
                 "angular velocities stay as given and their update is skipped\n";
  return sim;
}

}  // namespace coupling
