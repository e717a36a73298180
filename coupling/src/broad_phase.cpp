#include "coupling/broad_phase.hpp"

#include <algorithm>

namespace coupling {

void GrainRodBroadPhase::bin(std::span<const Eigen::Vector3d> grains, double reach,
                             const Eigen::AlignedBox3d& nodes) {
  reach_ = reach;
  box_ = nodes;
  binned_.clear();
  binned_x_.clear();
  if (!nodes.isEmpty())
    for (std::size_t j = 0; j < grains.size(); ++j)
      if (nodes.exteriorDistance(grains[j]) < reach) {
        binned_.push_back(static_cast<std::uint32_t>(j));
        binned_x_.push_back(grains[j]);
      }
  grid_.build(binned_x_, reach);
}

void GrainRodBroadPhase::query(std::span<const Eigen::Vector3d> nodes,
                               std::span<const double> node_radius,
                               std::span<const Eigen::Vector3d> grains,
                               std::span<const double> grain_radius, double margin,
                               std::vector<CandidatePair>& out) const {
  if (grains.empty()) return;
  const std::size_t first = out.size();
  const auto test = [&](std::size_t a, std::uint32_t j) {
    const double touch = node_radius[a] + grain_radius[j] + margin;
    if ((grains[j] - nodes[a]).squaredNorm() < touch * touch) out.push_back({static_cast<int>(a), j});
  };
  // every grain within reach_ of a node inside the box is binned; a node outside asks them all
  const auto inside = [&](std::size_t a) { return !box_.isEmpty() && box_.contains(nodes[a]); };
  if (nodes.size() > binned_.size()) {
    // more nodes than binned grains (a screen under a few grains): the nodes binned, each binned
    // grain asks for its nodes
    node_grid_.build(nodes, reach_);
    for (std::size_t k = 0; k < binned_.size(); ++k)
      node_grid_.for_each_candidate(binned_x_[k], [&](std::uint32_t a) {
        if (inside(a)) test(a, binned_[k]);
      });
    for (std::size_t a = 0; a < nodes.size(); ++a)
      if (!inside(a))
        for (std::size_t j = 0; j < grains.size(); ++j) test(a, static_cast<std::uint32_t>(j));
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.node != q.node ? p.node < q.node : p.grain < q.grain; });
  } else {
    // nodes in ascending order, each appending its own few candidates: sorted node by node
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      const auto from = static_cast<std::ptrdiff_t>(out.size());
      if (inside(a)) {
        if (!binned_.empty()) grid_.for_each_candidate(nodes[a], [&](std::uint32_t k) { test(a, binned_[k]); });
        std::sort(out.begin() + from, out.end(), [](const CandidatePair& p, const CandidatePair& q) { return p.grain < q.grain; });
      } else {
        for (std::size_t j = 0; j < grains.size(); ++j) test(a, static_cast<std::uint32_t>(j));
      }
    }
  }
}

}  // namespace coupling
