#include "coupling/simulation.hpp"

#include <iostream>

#include "coupling/case_reader.hpp"
#include "coupling/motion_sampling.hpp"
#include "coupling/resolved_case.hpp"
#include "io/case_keys.hpp"
#include "io/scene_checks.hpp"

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

std::unique_ptr<CoupledSimulation> make_host_simulation(io::CaseInput& in) {
  const CaseDef def = read_case(in.document.root(), in.run);
  reject_unread_keys(in.document);  // before any expensive set-up
  in.run = def.run;
  in.size = case_size(def);
  io::check_memory(in.size, in.run.case_file, "",
                        std::to_string(in.size.grains) + " grains and " +
                            std::to_string(static_cast<long>(in.size.other_bytes / kBytesPerRodNode)) +
                            " rod nodes");
  in.warnings = io::scene_warnings(def.scene);
  std::unique_ptr<CoupledSimulation> sim = make_simulation(def, in.quiet);
  in.size.substeps = sim->substeps();  // as resolved ("auto" substeps)
  for (std::string& w : io::check_prescribed_frequencies(
           prescribed_frequencies(def, sim->dem_dt(), sim->fem_dt()), in.run.case_file))
    in.warnings.push_back(std::move(w));
  return sim;
}

}  // namespace coupling
