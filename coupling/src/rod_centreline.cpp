#include "coupling/rod_centreline.hpp"

#include <algorithm>
#include <cmath>

namespace coupling {

ShapeValues shape_values(int count, double xi) {
  ShapeValues s;
  if (count == 2) {
    s.n = {0.5 * (1.0 - xi), 0.5 * (1.0 + xi), 0.0};
    s.dn = {-0.5, 0.5, 0.0};
  } else {
    s.n = {0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)};
    s.dn = {xi - 0.5, -2.0 * xi, xi + 0.5};
    s.ddn = {1.0, -2.0, 1.0};
  }
  return s;
}

CurvePoint curve_point(const ElementCurve& e, double xi) {
  CurvePoint p;
  p.xi = xi;
  p.shape = shape_values(e.count, xi);
  for (int a = 0; a < e.count; ++a) {
    const auto k = static_cast<std::size_t>(a);
    p.c += p.shape.n[k] * e.node[k];
    p.dc += p.shape.dn[k] * e.node[k];
    p.ddc += p.shape.ddn[k] * e.node[k];
  }
  return p;
}

CurvePoint closest_point(const ElementCurve& e, const Vec3& x) {
  constexpr int kIterations = 30;
  constexpr double kTolerance = 1e-14;
  const Vec3& a = e.node[0];
  const Vec3 chord = e.node[static_cast<std::size_t>(e.count - 1)] - a;
  const double l2 = chord.squaredNorm();
  double xi = l2 > 0.0 ? std::clamp(2.0 * (x - a).dot(chord) / l2 - 1.0, -1.0, 1.0) : 0.0;
  CurvePoint p = curve_point(e, xi);
  for (int it = 0; it < kIterations; ++it) {
    const Vec3 d = p.c - x;
    const double h = d.dot(p.dc);
    const double metric = p.dc.squaredNorm();
    if (!(metric > 0.0)) break;
    double slope = metric + d.dot(p.ddc);
    if (slope < 0.1 * metric) slope = metric;  // Gauss-Newton where the curvature term dominates
    const double next = std::clamp(xi - h / slope, -1.0, 1.0);
    const bool done = std::abs(next - xi) <= kTolerance;
    xi = next;
    p = curve_point(e, xi);
    if (done) break;
  }
  // At an end the minimum is the end when the distance still decreases outwards.
  const double h = (p.c - x).dot(p.dc);
  p.clamped = (xi == 1.0 && h < 0.0) || (xi == -1.0 && h > 0.0);
  return p;
}

Ball enclosing_ball(const ElementCurve& e) {
  const Vec3& a = e.node[0];
  const Vec3& b = e.node[static_cast<std::size_t>(e.count - 1)];
  std::array<Vec3, 3> hull{a, b, b};
  if (e.count == 3) hull[2] = 2.0 * e.node[1] - 0.5 * (a + b);
  Ball ball;
  ball.centre = 0.5 * (hull[0].cwiseMin(hull[1]).cwiseMin(hull[2]) + hull[0].cwiseMax(hull[1]).cwiseMax(hull[2]));
  for (const Vec3& x : hull) ball.radius = std::max(ball.radius, (x - ball.centre).norm());
  return ball;
}

double distance_lower_bound(const ElementCurve& e, const Vec3& x) {
  const Vec3& a = e.node[0];
  const Vec3& b = e.node[static_cast<std::size_t>(e.count - 1)];
  const Vec3 chord = b - a;
  const double l2 = chord.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((x - a).dot(chord) / l2, 0.0, 1.0) : 0.0;
  const double offset = e.count == 3 ? (e.node[1] - 0.5 * (a + b)).norm() : 0.0;
  return (a + t * chord - x).norm() - offset;
}

}  // namespace coupling
