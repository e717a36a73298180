#include "coupling/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace coupling {

namespace {

// f(index) for every point of `grid` in the cells that the box [x - reach, x + reach] touches:
// at most 2 x 2 x 2 cells, as the cells are at least `reach` wide (for_each_candidate visits 27).
template <class F>
void for_each_within(const psy::CellGrid& grid, const Eigen::Vector3d& x, double reach, F&& f) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(reach);
  const std::array<int, 3> lo = grid.cell_of(x - r), hi = grid.cell_of(x + r);
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int c = lo[0]; c <= hi[0]; ++c)
        for (std::uint32_t j : grid.cell_points(c, y, z)) f(j);
}

// Sorts a node's few candidates by grain (insertion: most nodes have none or one).
void sort_by_grain(CandidatePair* first, CandidatePair* last) {
  for (CandidatePair* i = first + 1; i < last; ++i)
    for (CandidatePair* j = i; j > first && j->grain < (j - 1)->grain; --j) std::swap(*j, *(j - 1));
}

}  // namespace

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
                               std::vector<CandidatePair>& out) {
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
      for_each_within(node_grid_, binned_x_[k], reach_, [&](std::uint32_t a) {
        if (inside(a)) test(a, binned_[k]);
      });
    for (std::size_t a = 0; a < nodes.size(); ++a)
      if (!inside(a))
        for (std::size_t j = 0; j < grains.size(); ++j) test(a, static_cast<std::uint32_t>(j));
    // grain-major, the grains ascending (binned_ is, and a node outside the box has only its
    // own loop): a stable counting sort by node gives the (node, grain) order
    std::vector<std::uint32_t>& slot = node_slot_;
    slot.assign(nodes.size() + 1, 0);
    for (std::size_t k = first; k < out.size(); ++k) ++slot[static_cast<std::size_t>(out[k].site) + 1];
    for (std::size_t a = 0; a < nodes.size(); ++a) slot[a + 1] += slot[a];
    pair_scratch_.resize(out.size() - first);
    for (std::size_t k = first; k < out.size(); ++k) pair_scratch_[slot[static_cast<std::size_t>(out[k].site)]++] = out[k];
    std::copy(pair_scratch_.begin(), pair_scratch_.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
  } else {
    // nodes in ascending order, each appending its own few candidates: sorted node by node
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      const std::size_t from = out.size();
      if (inside(a)) {
        if (!binned_.empty()) for_each_within(grid_, nodes[a], reach_, [&](std::uint32_t k) { test(a, binned_[k]); });
        sort_by_grain(out.data() + from, out.data() + out.size());
      } else {
        for (std::size_t j = 0; j < grains.size(); ++j) test(a, static_cast<std::uint32_t>(j));
      }
    }
  }
}

}  // namespace coupling
