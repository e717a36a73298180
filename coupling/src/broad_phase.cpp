#include "coupling/broad_phase.hpp"

#include <algorithm>

namespace coupling {

void GrainRodBroadPhase::bin(std::span<const Eigen::Vector3d> grains, double reach) {
  reach_ = reach;
  grid_.build(grains, reach);
}

void GrainRodBroadPhase::query(std::span<const Eigen::Vector3d> nodes,
                               std::span<const double> node_radius,
                               std::span<const Eigen::Vector3d> grains,
                               std::span<const double> grain_radius, double margin,
                               std::vector<CandidatePair>& out) const {
  if (grid_.size() == 0) return;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const Eigen::Vector3d& x = nodes[a];
    const std::size_t row = out.size();
    grid_.for_each_candidate(x, [&](std::uint32_t j) {
      const double touch = node_radius[a] + grain_radius[j] + margin;
      if ((grains[j] - x).squaredNorm() < touch * touch)
        out.push_back({static_cast<int>(a), j});
    });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(row), out.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.grain < q.grain; });
  }
}

}  // namespace coupling
