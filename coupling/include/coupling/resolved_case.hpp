#pragma once
// The set-up of a run, resolved once from the case before any solver object exists: the
// generated grains, one impact speed v_rel of Eq. (37) for every "auto" choice, the host and
// DEM steps (Remark 3), the grain-rod law with its "auto" values (Sect. 6), each with its reason.
// CoupledSimulation runs a ResolvedCase; --check stops after resolving and building it.
#include <optional>
#include <string>
#include <vector>

#include "coupling/auto_parameters.hpp"
#include "coupling/coupling_def.hpp"
#include "coupling/grain_rod_contact.hpp"
#include "psy/scene_setup.hpp"

namespace coupling {

struct ResolvedCase {
  CaseDef def;                              // as read (def.scene: before resolving)
  std::optional<psy::ResolvedScene> grains; // the case has "particles": psy's scene, its dt the
                                            // host step / dem_substeps
  double dt = 0.0;                          // host step [s] (Sect. 5)
  GrainRodLaw law;                          // resolved eps_n, c_n, mu (with grains and rods)
  std::optional<GrainRodAuto> grain_rod;    // the grain-rod derivations (with grains and rods)
  std::vector<std::string> lines;           // each choice with its reason, in order
};

// v_rel of Eq. (37) for a case: psy::impact_speed over the grains and walls of `scene` and the
// nodes and initial velocities of the rods.
psy::ImpactSpeed case_impact_speed(const psy::SceneDef& scene, const giraffe::ModelDef& rods);

// Throws std::invalid_argument (message opening with the JSON pointer) on what the case reader
// cannot see: a step that comes out non-positive, a grain-rod law out of range.
ResolvedCase resolve_case(const CaseDef& def);

}  // namespace coupling
