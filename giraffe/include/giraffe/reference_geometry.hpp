#pragma once
// Stress-free reference geometry of a rod: nodal triads from the nodes (FORMULATION.md §11, step 1).

#include "giraffe/model_def.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace giraffe {

/// Nodal triads [t1 t2 t3]: t3 = unit tangent dz_r/dxi at the node, averaged over the adjacent
/// elements; t1 = normalize(h - (h.t3) t3) for the hint h (default: the global axis least
/// aligned with the rod's first tangent, propagated node to node); t2 = t3 x t1.
std::vector<Eigen::Matrix3d> nodal_triads(const std::vector<Eigen::Vector3d>& nodes, ElementType type,
                                          const std::optional<Eigen::Vector3d>& hint);

}  // namespace giraffe
