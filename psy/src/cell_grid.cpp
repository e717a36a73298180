#include "psy/cell_grid.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace psy {

void CellGrid::build(std::span<const Vec3> points, double reach) {
  if (!(reach > 0.0)) throw std::invalid_argument("psy::CellGrid: reach must be positive");
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (const Vec3& x : points) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (points.empty()) lo = hi = Vec3::Zero();
  const Vec3 extent = hi - lo;

  // Cells of edge >= reach; grow the edge until the count is bounded by the point count.
  const double max_cells = 2.0 * static_cast<double>(points.size()) + 64.0;
  double h = reach;
  auto count = [&](double edge, int axis) {
    return std::max(1.0, std::floor(extent[axis] / edge));
  };
  while (count(h, 0) * count(h, 1) * count(h, 2) > max_cells) h *= 1.26;
  nx_ = static_cast<int>(count(h, 0));
  ny_ = static_cast<int>(count(h, 1));
  nz_ = static_cast<int>(count(h, 2));
  // Stretch the edge so the cells tile the box exactly; it stays >= h >= reach.
  h_ = std::max({h, extent[0] / nx_, extent[1] / ny_, extent[2] / nz_});
  inv_h_ = 1.0 / h_;
  origin_ = lo;

  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  cell_start_.assign(ncell + 1, 0);
  point_cell_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::array<int, 3> c = cell_of(points[i]);
    const std::uint32_t id =
        static_cast<std::uint32_t>((static_cast<std::size_t>(c[2]) * ny_ + c[1]) * nx_ + c[0]);
    point_cell_[i] = id;
    ++cell_start_[id + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(points.size());
  // Fill in ascending point order so each cell lists its points in ascending order.
  for (std::size_t i = 0; i < points.size(); ++i)
    sorted_[cell_start_[point_cell_[i]]++] = static_cast<std::uint32_t>(i);
  // cell_start_[c] now holds the old start of c+1: shift back by one cell.
  for (std::size_t c = ncell; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
}

}  // namespace psy
