// Rod-to-rod contact between two straight segments (Sect. 3.2, Eq. 19-22, Remark 1) and the
// pinball broad phase.
#include "rod_contact.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace giraffe {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// d(x, zeta) = z1(zeta1) - z2(zeta2) = G(zeta) x (Eq. 19).
Eigen::Matrix<double, 3, 12> g_matrix(double z1, double z2) {
  Eigen::Matrix<double, 3, 12> g = Eigen::Matrix<double, 3, 12>::Zero();
  g.block<3, 3>(0, 0).diagonal().setConstant(0.5 * (1.0 - z1));
  g.block<3, 3>(0, 3).diagonal().setConstant(0.5 * (1.0 + z1));
  g.block<3, 3>(0, 6).diagonal().setConstant(-0.5 * (1.0 - z2));
  g.block<3, 3>(0, 9).diagonal().setConstant(-0.5 * (1.0 + z2));
  return g;
}

// Node contacts are told apart from interior ones with this band of the element coordinate
// (round-off of the closest-point solve, far below any physical resolution of the contact point).
constexpr double kEndBand = 1e-9;

}  // namespace

SegmentGap segment_gap(const std::array<Vector3d, 4>& x, double radius_sum, const SegmentTips& tips) {
  return segment_gap(x, radius_sum, tips, nullptr, nullptr);
}

SegmentGap segment_gap(const std::array<Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                       const Vector3d* next1, const Vector3d* next2) {
  const SegmentGap g = closest_segment_gap(x, radius_sum, tips, next1, next2);
  return g.owned ? g : SegmentGap{};
}

namespace {

// Closest points of two segments: element coordinates and whether each is held at an end.
struct ClosestPoints {
  double z1 = 0.0, z2 = 0.0;
  bool fixed1 = false, fixed2 = false;
};

// Eq. 20: (c1 + z1 t1 - c2 - z2 t2).t1 = 0, (...).t2 = 0, over the closed segments [-1, 1]^2:
// the line solution when it lies inside, otherwise the best of the four edges of the box (one
// coordinate at an end, the other projected and clamped; |d|^2 is convex, so its minimum over
// the box is on an edge). Coplanar rods need this: their lines meet outside the elements.
ClosestPoints closest_points(const Vector3d& t1, const Vector3d& t2, const Vector3d& dc) {
  const double a = t1.dot(t1), b = t1.dot(t2), c = t2.dot(t2);
  const double det = a * c - b * b;
  // (sin^2 of the angle below 1e-14: nearly parallel pairs take the line solution or the edges,
  // whose closest point sits at the right end; only truly parallel ones emulate a middle point)
  const bool parallel = !(det > 1e-14 * a * c);
  ClosestPoints p;
  bool inside = false;
  if (!parallel) {
    p.z1 = (b * dc.dot(t2) - c * dc.dot(t1)) / det;
    p.z2 = (a * dc.dot(t2) - b * dc.dot(t1)) / det;
    inside = std::abs(p.z1) <= 1.0 + kEndBand && std::abs(p.z2) <= 1.0 + kEndBand;
  } else {
    p.z2 = dc.dot(t2) / c;  // parallel: emulate a point at the middle of element 1
    inside = std::abs(p.z2) <= 1.0 + kEndBand;
    p.fixed1 = inside;
  }
  if (inside) {
    // a closest point on an element end where the rod runs on straight (within the band) slides:
    // it keeps the point-to-segment linearisation (its coordinate stays free)
    p.z1 = std::clamp(p.z1, -1.0, 1.0);
    p.z2 = std::clamp(p.z2, -1.0, 1.0);
    return p;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int edge = 0; edge < 4; ++edge) {
    ClosestPoints e;
    if (edge < 2) {
      e.z1 = edge == 0 ? -1.0 : 1.0;
      e.fixed1 = true;
      e.z2 = (dc + e.z1 * t1).dot(t2) / c;
      e.fixed2 = std::abs(e.z2) > 1.0 + kEndBand;
      e.z2 = std::clamp(e.z2, -1.0, 1.0);
    } else {
      e.z2 = edge == 2 ? -1.0 : 1.0;
      e.fixed2 = true;
      e.z1 = -(dc - e.z2 * t2).dot(t1) / a;
      e.fixed1 = std::abs(e.z1) > 1.0 + kEndBand;
      e.z1 = std::clamp(e.z1, -1.0, 1.0);
    }
    const double dist2 = (dc + e.z1 * t1 - e.z2 * t2).squaredNorm();
    if (dist2 < best) {
      best = dist2;
      p = e;
    }
  }
  return p;
}

// Node contacts count once (Remark 1 extended): a closest point at a lower end that is not a rod
// tip belongs to the preceding element (as its upper end); one at a non-tip upper end is kept
// only where the following element (far end next1 / next2, when given) does not come closer,
// i.e. where that element's own closest point sits at its lower end and is dropped there. Both
// tests use the same band kEndBand, so exactly one of the two elements reports a node contact.
bool owns_node_contact(const ClosestPoints& p, const std::array<Vector3d, 4>& x, const Vector3d& d0,
                       const SegmentTips& tips, const Vector3d* next1, const Vector3d* next2) {
  bool owned = !((p.z1 <= -1.0 + kEndBand && !tips.lo1) || (p.z2 <= -1.0 + kEndBand && !tips.lo2));
  if (owned && p.fixed1 && p.z1 >= 1.0 && !tips.hi1 && next1 != nullptr) {
    const Vector3d e = *next1 - x[1];
    // the next element's coordinate of this point is about -1 - 2 d0.e / |e|^2
    if (-2.0 * d0.dot(e) / e.squaredNorm() > kEndBand) owned = false;
  }
  if (owned && p.fixed2 && p.z2 >= 1.0 && !tips.hi2 && next2 != nullptr) {
    const Vector3d e = *next2 - x[3];
    if (2.0 * d0.dot(e) / e.squaredNorm() > kEndBand) owned = false;
  }
  return owned;
}

}  // namespace

SegmentGap closest_segment_gap(const std::array<Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                               const Vector3d* next1, const Vector3d* next2) {
  SegmentGap out;
  const Vector3d t1 = 0.5 * (x[1] - x[0]);  // dz1/dzeta1
  const Vector3d t2 = 0.5 * (x[3] - x[2]);
  const Vector3d c1 = 0.5 * (x[0] + x[1]);
  const Vector3d c2 = 0.5 * (x[2] + x[3]);
  const double a = t1.dot(t1), b = t1.dot(t2), c = t2.dot(t2);
  const Vector3d dc = c1 - c2;
  const ClosestPoints p = closest_points(t1, t2, dc);
  const double z1 = p.z1, z2 = p.z2;
  const Vector3d d0 = dc + z1 * t1 - z2 * t2;  // from the point on segment 2 to the one on 1
  out.owned = owns_node_contact(p, x, d0, tips, next1, next2);
  const Eigen::Matrix<double, 3, 12> gm = g_matrix(z1, z2);
  Vector12d xv;
  for (int k = 0; k < 4; ++k) xv.segment<3>(3 * k) = x[k];
  const Vector3d d = gm * xv;
  const double dist = d.norm();
  if (dist < 1e-14 * std::sqrt(a + c)) return out;  // axes intersect: normal undefined
  // phi = |d|^2 / 2 minimised over the free zetas; gradient by the envelope theorem, Hessian
  // phi_xx - phi_xz phi_zz^{-1} phi_zx over the free coordinates.
  Matrix12d h = gm.transpose() * gm;
  Eigen::Matrix<double, 12, 2> pxz;
  pxz.col(0) = gm.transpose() * t1;
  pxz.col(0).segment<3>(0) -= 0.5 * d;
  pxz.col(0).segment<3>(3) += 0.5 * d;
  pxz.col(1) = -gm.transpose() * t2;
  pxz.col(1).segment<3>(6) += 0.5 * d;
  pxz.col(1).segment<3>(9) -= 0.5 * d;
  if (!p.fixed1 && !p.fixed2) {
    Eigen::Matrix2d pzz;
    pzz << a, -b, -b, c;
    h -= pxz * pzz.inverse() * pxz.transpose();
  } else if (!p.fixed1) {
    h -= pxz.col(0) * pxz.col(0).transpose() / a;
  } else if (!p.fixed2) {
    h -= pxz.col(1) * pxz.col(1).transpose() / c;
  }
  out.valid = true;
  out.zeta1 = z1;
  out.zeta2 = z2;
  out.gap = dist - radius_sum;
  out.grad = gm.transpose() * d / dist;
  out.hess = (h - out.grad * out.grad.transpose()) / dist;
  return out;
}

PairResponse pair_response(const SegmentGap& g, const Vector12d& xdot, double penalty, double damping, double c_v) {
  PairResponse p;
  if (!g.valid || g.gap >= 0.0) return p;
  p.active = true;
  const double gdot = g.grad.dot(xdot);
  const double s = penalty * g.gap + damping * gdot;  // Eq. 22 (+ normal damping)
  p.r = s * g.grad;
  p.k = penalty * g.grad * g.grad.transpose() + s * g.hess +
        damping * g.grad * (c_v * g.grad + g.hess * xdot).transpose();
  p.energy = 0.5 * penalty * g.gap * g.gap;
  p.power = damping * gdot * gdot;
  return p;
}

std::vector<std::array<int, 2>> pinball_pairs(const std::vector<Vector3d>& centers, const std::vector<double>& radii) {
  std::vector<std::array<int, 2>> pairs;
  if (centers.empty()) return pairs;
  const double cell = 2.0 * *std::max_element(radii.begin(), radii.end());
  if (!(cell > 0.0)) return pairs;
  const auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  };
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  std::vector<Eigen::Matrix<std::int64_t, 3, 1>> cells(centers.size());
  for (std::size_t e = 0; e < centers.size(); ++e) {
    cells[e] = (centers[e] / cell).array().floor().cast<std::int64_t>();
    grid[key(cells[e][0], cells[e][1], cells[e][2])].push_back(static_cast<int>(e));
  }
  for (std::size_t e = 0; e < centers.size(); ++e) {
    for (std::int64_t i = -1; i <= 1; ++i)
      for (std::int64_t j = -1; j <= 1; ++j)
        for (std::int64_t k = -1; k <= 1; ++k) {
          const auto it = grid.find(key(cells[e][0] + i, cells[e][1] + j, cells[e][2] + k));
          if (it == grid.end()) continue;
          for (int f : it->second) {
            if (f <= static_cast<int>(e)) continue;
            if (cells[static_cast<std::size_t>(f)] - cells[e] != Eigen::Matrix<std::int64_t, 3, 1>(i, j, k)) continue;  // hash collision
            if ((centers[e] - centers[static_cast<std::size_t>(f)]).norm() < radii[e] + radii[static_cast<std::size_t>(f)])
              pairs.push_back({static_cast<int>(e), f});
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace giraffe
