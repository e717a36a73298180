#pragma once
// Uniform cell grid over a set of points (O(N) build by counting sort, O(1) query).
// Public and reusable: psy bins grain centres with it to build its Verlet list, and coupling
// can bin grains once and ask, for every rod node, which grains may touch that node's sphere.
//
//   CellGrid g;
//   g.build(grain_positions, reach);            // reach >= r_grain_max + r_node + margin
//   g.for_each_candidate(node_x, [&](std::uint32_t j) { /* exact distance test */ });
//
// Guarantee: every binned point closer than `reach` to the query point (any point in space,
// inside the binned box or not) is visited exactly once; farther points may be visited too.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "psy/vec.hpp"

namespace psy {

class CellGrid {
 public:
  // Bins the points; reach > 0 [m] is the cell edge lower bound. The number of cells is kept
  // below 2 N + 64 by enlarging the cells when the points are spread far apart.
  // The grid keeps indices into `points`, not the points themselves.
  void build(std::span<const Vec3> points, double reach);

  double cell_size() const { return h_; }
  std::array<int, 3> dims() const { return {nx_, ny_, nz_}; }
  std::size_t size() const { return sorted_.size(); }

  // Cell coordinates of x, clamped into the grid.
  std::array<int, 3> cell_of(const Vec3& x) const {
    return {clamp_axis((x[0] - origin_[0]) * inv_h_, nx_),
            clamp_axis((x[1] - origin_[1]) * inv_h_, ny_),
            clamp_axis((x[2] - origin_[2]) * inv_h_, nz_)};
  }

  // Indices of the points binned in cell (cx, cy, cz), ascending.
  std::span<const std::uint32_t> cell_points(int cx, int cy, int cz) const {
    const std::size_t c = cell_index(cx, cy, cz);
    return {sorted_.data() + cell_start_[c], sorted_.data() + cell_start_[c + 1]};
  }

  // Every point index grouped by cell, the cells in index order (x fastest, then y, then z):
  // cell c holds the slots [slot_begin(c), slot_begin(c + 1)) of points_by_cell().
  std::span<const std::uint32_t> points_by_cell() const { return sorted_; }
  std::size_t cell_index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * ny_ + cy) * nx_ + cx;
  }
  std::uint32_t slot_begin(std::size_t c) const { return cell_start_[c]; }

  // Calls f(index) for every point in the 3x3x3 block of cells around x's cell.
  template <class F>
  void for_each_candidate(const Vec3& x, F&& f) const {
    const std::array<int, 3> c = cell_of(x);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, nz_ - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, ny_ - 1); ++y)
        for (int xx = std::max(c[0] - 1, 0); xx <= std::min(c[0] + 1, nx_ - 1); ++xx)
          for (std::uint32_t j : cell_points(xx, y, z)) f(j);
  }

 private:
  static int clamp_axis(double s, int n) {
    if (!(s > 0.0)) return 0;  // also catches NaN
    return s >= n - 1 ? n - 1 : static_cast<int>(s);
  }

  Vec3 origin_ = Vec3::Zero();
  double h_ = 1.0, inv_h_ = 1.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell c holds sorted_[cell_start_[c] ..)
  std::vector<std::uint32_t> sorted_;      // point indices grouped by cell
  std::vector<std::uint32_t> point_cell_;  // scratch: cell of each point
};

}  // namespace psy
