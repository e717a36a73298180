// giraffe: the host (Sect. 5). Runs any case — rods, grains or both — through coupling.
#include "coupling/case_reader.hpp"
#include "coupling/motion_sampling.hpp"
#include "coupling/simulation.hpp"
#include "psy/io/run_loop.hpp"
#include "psy/io/scene_checks.hpp"

int main(int argc, char** argv) {
  return psy::io::run_program(
      argc, argv, "giraffe",
      "Runs a case of rods, grains or both (the host of the coupled DEM-FEM scheme).",
      [](psy::io::CaseInput& in) {
        const coupling::CaseDef def = coupling::read_case(in.document.root(), in.run);
        in.document.reject_unread_keys();  // before any expensive set-up
        in.run = def.run;
        in.size = coupling::case_size(def);
        psy::io::check_memory(in.size, in.run.case_file, "",
                              std::to_string(in.size.grains) + " grains and " +
                                  std::to_string(static_cast<long>(in.size.other_bytes / coupling::kBytesPerRodNode)) +
                                  " rod nodes");
        in.warnings = psy::io::scene_warnings(def.scene);
        std::unique_ptr<coupling::CoupledSimulation> sim = coupling::make_simulation(def, in.quiet);
        in.size.substeps = sim->substeps();  // as resolved ("auto" substeps)
        for (std::string& w : psy::io::check_prescribed_frequencies(
                 coupling::prescribed_frequencies(def, sim->dem_dt(), sim->fem_dt()), in.run.case_file))
          in.warnings.push_back(std::move(w));
        return sim;
      });
}
