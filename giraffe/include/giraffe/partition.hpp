#pragma once
// Independent parts of a rod model for a whole run: rods that share no weld and can never touch
// each other may be solved by separate giraffe::Model instances (a part at rest costs nothing,
// and each Newton solve is as small as its part). Within one Model, Model::step splits further,
// step by step, by the rod-rod contact candidates of the step.
//
// Two rods belong to one part when a weld joins them, or, with rod-rod contact enabled, when they
// could touch: a rod held by supports stays within its length (plus the amplitude of any
// prescribed support motion) of each supported node, so rods i, j are merged when some supported
// nodes a_i, a_j satisfy |a_i - a_j| <= reach_i + reach_j + r_i + r_j. A rod without supports
// can go anywhere and is merged with every rod when rod-rod contact is on.

#include "giraffe/model_def.hpp"

#include <vector>

namespace giraffe {

struct RodPartition {
  struct Part {
    std::vector<int> rods;  ///< rods of the definition, ascending
    ModelDef definition;    ///< those rods alone, in that order, with their welds and loads (indices remapped)
    bool time_dependent = false;  ///< a load or a prescribed support motion acts on one of its rods
  };
  /// Where a rod of the definition lives.
  struct Place {
    int part = 0;
    int rod = 0;         ///< its index in the part's definition
    int first_node = 0;  ///< its first node in the part's Model (rods numbered in part order)
  };
  std::vector<Part> parts;    ///< ordered by their first rod
  std::vector<Place> places;  ///< per rod of the definition
};

/// Throws std::invalid_argument on a weld member or load whose rod index is out of range.
RodPartition partition_rods(const ModelDef& def);

}  // namespace giraffe
