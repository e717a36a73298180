#include "coupling/simulation.hpp"

#include <iostream>

#include "coupling/coupled_simulation.hpp"
#include "coupling/resolved_case.hpp"

namespace coupling {

std::unique_ptr<psy::io::Simulation> make_simulation(const CaseDef& def, bool quiet) {
  const ResolvedCase resolved = resolve_case(def);
  if (!quiet)
    for (const std::string& line : resolved.lines) std::cerr << "coupling: " << line << "\n";
  return std::make_unique<CoupledSimulation>(resolved, quiet);
}

}  // namespace coupling
