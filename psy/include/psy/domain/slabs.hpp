#pragma once
// The bricks of a domain decomposition: slabs along one axis, one per rank, with cuts that
// move to balance the grains (Plimpton 1995, J. Comput. Phys. 117, spatial decomposition;
// the "shift" balance of LAMMPS' balance command moves cuts the same way). No MPI here.
//
// Rank r owns the grains with cuts[r] <= c < cuts[r + 1] (c the coordinate along `axis`; the
// first slab reaches to -inf and the last to +inf, so a grain that leaves the box stays owned).
// A grain exactly on a cut belongs to the slab above it.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "psy/vec.hpp"

namespace psy::domain {

struct Slabs {
  int axis = 0;
  std::vector<double> cuts;  // ranks + 1 values: -inf, the inner cuts ascending, +inf

  int ranks() const { return static_cast<int>(cuts.size()) - 1; }
  int owner(double c) const;
  // The ranks whose slab lies within `reach` of c: [first, last].
  std::pair<int, int> within(double c, double reach) const;
};

// Slabs for `ranks` along the longest extent of `x`, cut at the quantiles of the grains
// (equal counts, ties kept together). No grains: equal cuts at 0.
Slabs balanced_slabs(std::span<const Vec3> x, int ranks);
// The axis of the longest extent of x (0 for none).
int longest_axis(std::span<const Vec3> x);
// Cuts at the quantiles of a histogram of the grains along the axis: `counts[b]` grains in
// [lo + b h, lo + (b + 1) h), h = (hi - lo) / counts.size(); the cuts fall on bin edges.
std::vector<double> cuts_from_histogram(std::span<const std::int64_t> counts, double lo, double hi, int ranks);
// The largest load over the mean (1: balanced; 0 without load).
double imbalance(std::span<const std::int64_t> load);

}  // namespace psy::domain
