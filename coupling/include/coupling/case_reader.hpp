#pragma once
// A whole case file -> CaseDef: the granular part through io::read_scene, the rod part
// (rods, joints, loads, solver, contact/rod_rod) into giraffe::ModelDef, and the coupling part
// (contact/grain_rod, coupling). Every key read is marked; the caller rejects the rest.
#include "coupling/coupling_def.hpp"
#include "io/json_input.hpp"
#include "io/run_limits.hpp"

namespace coupling {

// `run` comes from io::read_run; static analyses without /time get end 1 (the load factor)
// and one frame per increment.
CaseDef read_case(const io::JsonNode& root, const io::RunDef& run);

// The rod part alone, for rod-only tools (materials as read from /materials).
giraffe::ModelDef read_rod_model(const io::JsonNode& root,
                                 const std::vector<psy::MaterialDef>& materials);

// Resident memory per rod node (mid-nodes included): the measured peak (cases/README.md, "Limits") with a
// margin.
inline constexpr double kBytesPerRodNode = 16384.0;

// Rods of `nodes` nodes and `supports` supported nodes as the run's limits see them.
io::CaseSize rod_case_size(double nodes, double supports);

// Grains and the rods' memory and output per frame of a case read by read_case (for the run's
// limits).
io::CaseSize case_size(const CaseDef& def);

}  // namespace coupling
