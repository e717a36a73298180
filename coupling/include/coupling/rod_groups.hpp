#pragma once
// Independent rod groups: rods that share no weld and cannot touch each other are solved by
// separate giraffe::Model instances, so a group at rest with no grain nearby costs nothing and
// each Newton solve is as small as the group.
//
// Two rods belong to one group when a weld joins them, or, with rod-rod contact enabled, when
// they could touch: a rod held by supports stays within its length (plus the amplitude of any
// prescribed support motion) of each supported node, so rods i, j are merged when some supported
// nodes a_i, a_j satisfy |a_i - a_j| <= reach_i + reach_j + r_i + r_j. A rod without supports
// can go anywhere and is merged with every rod when rod-rod contact is on.
#include <vector>

#include "giraffe/model_def.hpp"

namespace coupling {

// Groups of rod indices (each ascending; groups ordered by their first rod).
std::vector<std::vector<int>> rod_groups(const giraffe::ModelDef& def);

// The definition of one group: its rods in the given order, their welds and loads (indices
// remapped), everything else (materials, gravity, contact, solver) copied.
giraffe::ModelDef group_definition(const giraffe::ModelDef& def, const std::vector<int>& rods);

}  // namespace coupling
