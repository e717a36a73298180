#pragma once
// Case file -> psy definitions: the granular part of a case (materials, particles, grain
// contact laws, walls, gravity, fluid) and the run settings shared by both executables.
#include <string>
#include <vector>

#include "io/run_def.hpp"
#include "io/json_input.hpp"
#include "psy/scene_def.hpp"

namespace io {

// `description`, `output`, `/solver/energy_guard` and, when present, `time`. `case_path` gives the default output name.
RunDef read_run(const JsonNode& root, const std::string& case_path);

// `materials`: name -> definition, in file order.
std::vector<psy::MaterialDef> read_materials(const JsonNode& root);
// Index of material `name` (the node is where the name was given, for the message).
int material_index(const std::vector<psy::MaterialDef>& materials, const JsonNode& name);

// `gravity`, `fluid`, `particles`, `contact/grain_grain`, `contact/grain_wall`, `walls`.
psy::SceneDef read_scene(const JsonNode& root, const std::vector<psy::MaterialDef>& materials,
                    const RunDef& run);

}  // namespace io
