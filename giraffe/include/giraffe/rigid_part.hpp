#pragma once
// RodModel::rigid: what "a rigid rod follows its supports" means, checked once at input.
//
// A rigid part is a set of rigid rods joined by welds (one body). It translates, without
// rotating, by u(t), the translation its supports prescribe: every fixed translation k of every
// support of the part prescribes u_k(t) = amplitude_k (h(t) - h(0)) (a support with a "motion"),
// or u_k = 0 (a held one), and they must all prescribe the same u_k (same amplitude component,
// same history), i.e. a rigid translation, as the shaken sieve screen's corners do. Its fixed
// rotations are held (the format prescribes no rotation). Together the supports' fixed DOFs must
// hold every rigid motion of the part: a clamped support, or pins at three points not on one
// line (RigidSplit: the reactions then exist for any load). Input errors, each naming where:
//  - a rigid rod with no support in its part, or with an initial_velocity (it moves with its supports);
//  - two supports of one part that prescribe different translations;
//  - supports that leave a rigid motion free (a translation no support fixes, a rotation about
//    the line through pinned supports);
//  - a weld between a rigid and a non-rigid rod (the non-rigid rod would need the rigid part's
//    motion as its boundary condition: make both rigid, or neither);
//  - with contact.rod_rod, a rigid rod that can touch another part (giraffe::partition_rods):
//    rod-rod contact acts inside the Newton solve of the rods that touch, and a rigid rod has
//    none (contact between the rods of one rigid part is internal to the body and is not needed).
// The reactions: RigidSplit (rigid_split.hpp, least norm over the supports); the step: rigid_step.cpp.

#include "giraffe/model_def.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace giraffe {

/// An input error of a rigid rod: `path` locates it in the case (JSON pointer tokens, e.g.
/// {"rods", 3, "supports", 1}), what() is the message alone.
struct RigidInputError : std::invalid_argument {
  RigidInputError(std::vector<std::variant<std::string, int>> where, const std::string& message)
      : std::invalid_argument(message), path(std::move(where)) {}
  std::vector<std::variant<std::string, int>> path;
  std::string pointer() const;  ///< "/rods/3/supports/1"
};

struct RigidPart {
  std::vector<int> rods;  ///< rigid rods of the definition, ascending
  /// Per translation component: the motion that drives it (into the definition), or null where
  /// every support fixing it holds it (u_k = 0).
  std::array<const MotionDef*, 3> drive{};
  int supports = 0;  ///< supported nodes (a support "at": "all" counts every node)
};

/// The rigid parts of `def`, checked against the rules above (throws RigidInputError). The
/// MotionDef pointers point into `def`.
std::vector<RigidPart> rigid_parts(const ModelDef& def);

/// The set-up lines: one per rigid part (the first 10, then a count), what it follows.
std::vector<std::string> describe_rigid_parts(const ModelDef& def);

}  // namespace giraffe
