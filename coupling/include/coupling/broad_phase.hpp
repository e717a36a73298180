#pragma once
// Broad phase of the grain-rod contact: grains are binned once per FEM step in psy's cell grid
// (psy/cell_grid.hpp) and every rod node asks for the grains near its sphere, so the cost is
// O(grains + nodes), never grains x nodes.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "psy/cell_grid.hpp"

namespace coupling {

// A rod node (global node of one giraffe::Model) and a grain (psy particle index) that may
// touch during the coming step.
struct CandidatePair {
  int node = 0;
  std::uint32_t grain = 0;
};

class GrainRodBroadPhase {
 public:
  // Bins the grain centres; `reach` >= max grain radius + max node radius + margin [m].
  void bin(std::span<const Eigen::Vector3d> grains, double reach);

  // Appends to `out` every (node, grain) whose centres are closer than r_node + r_grain + margin.
  // `grains`/`grain_radius` must be the arrays given to bin(). Nodes in ascending order, grains
  // ascending per node (deterministic).
  void query(std::span<const Eigen::Vector3d> nodes, std::span<const double> node_radius,
             std::span<const Eigen::Vector3d> grains, std::span<const double> grain_radius,
             double margin, std::vector<CandidatePair>& out) const;

  bool empty() const { return grid_.size() == 0; }

 private:
  psy::CellGrid grid_;
  double reach_ = 0.0;
};

}  // namespace coupling
