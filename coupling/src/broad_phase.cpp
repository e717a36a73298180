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
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const Eigen::Vector3d& x = nodes[a];
    const std::size_t row = out.size();
    const auto test = [&](std::uint32_t j) {
      const double touch = node_radius[a] + grain_radius[j] + margin;
      if ((grains[j] - x).squaredNorm() < touch * touch) out.push_back({static_cast<int>(a), j});
    };
    // every grain within reach_ - (reach_ - touch) of a node inside the box is binned
    if (!box_.isEmpty() && box_.contains(x)) {
      if (!binned_.empty()) grid_.for_each_candidate(x, [&](std::uint32_t k) { test(binned_[k]); });
    } else {
      for (std::size_t j = 0; j < grains.size(); ++j) test(static_cast<std::uint32_t>(j));
    }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(row), out.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.grain < q.grain; });
  }
}

}  // namespace coupling
