#pragma once
// RodModel "auto" before the run: per part of partition_rods (welded rods, and rods that can
// touch, are one part), a linear static estimate of the largest rotation and chord strain under
// the loads the part will see decides whether its automatic rods start linear or are solved
// exact (RodModel::automatic -> exact). During the run an automatic rod still switches to exact
// when it passes its linear_limit (Model::step's notice), so a low estimate is never silently wrong.

#include "giraffe/model_def.hpp"

#include <string>
#include <vector>

namespace giraffe {

/// What the host expects the grains to add to every part (zero for a rod-only case).
struct ExpectedContact {
  double weight = 0.0;        ///< [N] grains that can rest on a part: spread along its rods (per length) along gravity (-z without)
  double impact_force = 0.0;  ///< [N] peak force of one grain impact, at the part's node farthest from its supports, along x, y and z in turn
  std::string source;         ///< how the host estimated them (printed)
};

/// The estimate of one part: load case A (gravity, the loads at full value, the prescribed support
/// translations, `weight`) plus the worst of the three impact cases B_x, B_y, B_z (superposed:
/// the largest rotation and strain are bounded by the sum), each a linear static solve.
struct LinearEstimate {
  double rotation = 0.0;  ///< [rad]
  double strain = 0.0;    ///< [-] chord strain (Model::linear_measure)
  bool solved = true;     ///< false: no static equilibrium (a part without supports)
  /// Translations no support holds ("y": a screen held in x and z only), estimated with
  /// inertia relief: the load balanced by the rigid acceleration it gives the part.
  std::string free_translations;
};
LinearEstimate estimate_linear_response(const ModelDef& part, const ExpectedContact& contact);

/// Decides every part's automatic rods: automatic (starts linear) where the estimate is below the
/// smallest linear_limit of those rods, else exact. One line per part with automatic rods (the
/// first 10, then one summary), saying the choice and why.
std::vector<std::string> choose_rod_models(ModelDef& def, const ExpectedContact& contact);

}  // namespace giraffe
