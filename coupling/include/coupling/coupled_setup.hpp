#pragma once
// What a coupled run is built from and steps with, resolved once (resolved_case.hpp) and fixed
// from then on (coupled_simulation.hpp).
#include <vector>

#include "coupling/coupling_def.hpp"
#include "coupling/grain_rod_contact.hpp"
#include "psy/step_limits.hpp"

namespace coupling {

struct CoupledSetup {
  CaseDef def;  // the case as read and resolved
  GrainRodLaw law;
  GrainRodGeometry geometry = GrainRodGeometry::surface;
  double dt = 0.0;  // the host step, with /time/tolerance the largest [s]
  int dem_substeps = 1, fem_substeps = 1;  // Remark 3
  bool static_rods = false;  // a static rod analysis: advance() solves one load increment
  bool quiet = true;         // no warnings on stderr
  std::vector<psy::StepLimit> limits;  // the stability limits judged at dt
};

}  // namespace coupling
