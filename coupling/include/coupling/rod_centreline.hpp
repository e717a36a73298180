#pragma once
// An element's centreline as the grain-rod surface contact sees it: the line of a 2-node element
// or the quadratic curve of a 3-node one, interpolated from the current node positions with the
// element's Lagrange shape functions on xi in [-1, 1] (mid node at xi = 0):
//   c(xi) = sum_a N_a(xi) X_a
// and the closest point of a grain centre x to it, the minimum of 1/2 |c(xi) - x|^2 over the
// element: Newton on the stationarity h(xi) = (c - x) . c' = 0 with h' = c'.c' + (c - x).c''
// (the minimum distance problem of Eq. 20 with one curve), started from the chord projection and
// clamped to the element.
#include <array>

#include <Eigen/Core>

namespace coupling {

using Vec3 = Eigen::Vector3d;

// The nodes of one element in element order (start, [mid,] end).
struct ElementCurve {
  int count = 2;                 // 2 (linear) or 3 (quadratic)
  std::array<Vec3, 3> node{};    // X_a [m]
};

// Shape functions and their first two derivatives in xi at one point.
struct ShapeValues {
  std::array<double, 3> n{}, dn{}, ddn{};
};
ShapeValues shape_values(int count, double xi);

// A point of the centreline with its derivatives in xi.
struct CurvePoint {
  double xi = 0.0;
  bool clamped = false;    // the minimum lies at an end of the element (xi = -1 or +1)
  ShapeValues shape;
  Vec3 c = Vec3::Zero();   // c(xi) [m]
  Vec3 dc = Vec3::Zero();  // c'(xi) [m]
  Vec3 ddc = Vec3::Zero(); // c''(xi) [m]
};
CurvePoint curve_point(const ElementCurve& e, double xi);

// The closest point of the element's centreline to x. Converges to 1e-14 in xi (quadratically:
// a few iterations); where c'' makes h' non-positive (x beyond the centre of curvature) the step
// falls back to the Gauss-Newton one, h / c'.c'. Always from the chord projection: a start
// from a pair's last solution makes the point depend on the iterations' history (within the
// tolerance, or across two minima of a bent element), which stalls giraffe's Newton solves.
CurvePoint closest_point(const ElementCurve& e, const Vec3& x);

// A ball that holds the whole centreline: the quadratic curve lies in the triangle of its end
// nodes and its Bezier control point 2 X_mid - (X_start + X_end) / 2.
struct Ball {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  // [m]
};
Ball enclosing_ball(const ElementCurve& e);

// A lower bound of the distance from x to the centreline, exact for a linear element: the
// distance to the chord less the largest offset of the curve from it, |X_mid - (X_start +
// X_end) / 2| (c(xi) is the chord's point plus (1 - xi^2) times that offset). A broad-phase test.
double distance_lower_bound(const ElementCurve& e, const Vec3& x);

}  // namespace coupling
