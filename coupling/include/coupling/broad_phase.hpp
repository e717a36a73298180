#pragma once
// Broad phase of the grain-rod contact: grains are binned once per FEM step in psy's cell grid
// (psy/cell_grid.hpp) and every rod site asks for the grains near its sphere, so the cost is
// O(grains + sites), never grains x sites. A site is a rod node with its contact sphere
// (geometry "node_spheres", Sect. 4) or an element with a ball that holds its centreline, grown
// by the section radius (geometry "surface"). The queries below name the sites "nodes".
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "psy/cell_grid.hpp"

namespace coupling {

// A rod site (a global node or an element of one giraffe::Model) and a grain (psy particle
// index) that may touch during the coming step.
struct CandidatePair {
  int site = 0;
  std::uint32_t grain = 0;
};

class GrainRodBroadPhase {
 public:
  // Bins the grain centres within `reach` of `nodes` (the box of the rod nodes that will ask:
  // only those grains can be candidates, and the grid's cells, bounded in number by the grains
  // binned, stay as small as `reach` around a screen or a lawn); `reach` >= max grain radius +
  // max node radius + margin [m].
  void bin(std::span<const Eigen::Vector3d> grains, double reach, const Eigen::AlignedBox3d& nodes);

  // Appends to `out` every (node, grain) whose centres are closer than r_node + r_grain + margin.
  // `grains`/`grain_radius` must be the arrays given to bin(); a node outside the binned box
  // (grown by the reach less the margin) is checked against every grain. Nodes in ascending
  // order, grains ascending per node (deterministic). Not const: it reuses the scratch below.
  void query(std::span<const Eigen::Vector3d> nodes, std::span<const double> node_radius,
             std::span<const Eigen::Vector3d> grains, std::span<const double> grain_radius,
             double margin, std::vector<CandidatePair>& out);

  bool empty() const { return binned_.empty(); }

 private:
  psy::CellGrid grid_;
  double reach_ = 0.0;
  Eigen::AlignedBox3d box_;            // the nodes' box given to bin()
  std::vector<std::uint32_t> binned_;  // grain of each binned point (ascending)
  std::vector<Eigen::Vector3d> binned_x_;
  psy::CellGrid node_grid_;  // query's scratch: the asking nodes, where they outnumber the grains
  std::vector<std::uint32_t> node_slot_;     // query's scratch: the counting sort by node
  std::vector<CandidatePair> pair_scratch_;  // and its output
};

}  // namespace coupling
