#pragma once
// The elements of one giraffe::Model as the grain-rod surface contact sees them: nodes, section
// radius, the neighbour across each end, and which element owns a point near a joint.
//
// Ownership. A grain near the node J shared by elements e and f has a closest point on each. On
// the convex side of a kink (and at every joint of a straight rod) both are clamped to J, the
// same point; on the concave side both are interior, nearly the same distance. Counting both
// would double the force, the ridge problem of Sect. 4 again. So the joint splits space by the
// plane through J normal to b = t_e - t_f, t_e and t_f the unit tangents of e and f pointing out
// of each through J (on a straight rod, the plane normal to the axis): e owns the points with
// (x - X_J).b < 0, f the others (a point exactly on the plane goes to the lower element
// index). The gap is continuous across the plane: both distances are |x - X_J| on the convex
// side, and equal by symmetry of the two tangents on the concave one (to the curvature of a
// quadratic element's ends); the normal turns there by at most the kink angle.
// A rod's free end has no neighbour: the closest point is clamped to the end node, so the rod
// ends in a hemispherical cap of its radius (the node sphere of Sect. 4 there). Rods welded at a
// crossing are separate rods, each with its own contact: the grain meets two cylinders.
#include <array>
#include <span>
#include <vector>

#include "coupling/rod_centreline.hpp"
#include "giraffe/model.hpp"

namespace coupling {

struct RodElements {
  // The neighbour sharing one end of an element: its index (-1: a free end) and whether the
  // shared node is its end (true) or its start.
  struct Joint {
    int element = -1;
    bool at_end = false;
  };
  std::vector<std::array<int, 3>> nodes;  // model nodes, element order (start, [mid,] end)
  std::vector<int> count;                 // 2 or 3
  std::vector<double> radius;             // section radius r1 [m] (the nodes' contact radius)
  std::vector<std::array<Joint, 2>> joint;  // [0]: across the start, [1]: across the end

  int size() const { return static_cast<int>(count.size()); }
  // The element's centreline at the node positions `x` (model numbering).
  ElementCurve curve(int e, std::span<const Vec3> x) const;
  // Whether element e owns the point p (see above), with the node positions `x`.
  bool owns(int e, std::span<const Vec3> x, const Vec3& p) const;
};

RodElements rod_elements(const giraffe::Model& model);

}  // namespace coupling
