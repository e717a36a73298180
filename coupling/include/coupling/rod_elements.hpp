#pragma once
// The elements of one giraffe::Model as the grain-rod surface contact sees them: nodes, section
// radius, the neighbour across each end, and which element owns a point near a joint.
//
// Ownership: one contact per grain, rod and local minimum of the distance along the rod. The
// elements of a rod that come within the grain's reach (r1 + r2) form chains of consecutive
// elements; each chain touches the grain in one contact, at the nearest of its elements'
// closest points (the lower element index at equal distance). That point is a minimum of the
// distance along the rod: inside an element, at a free end (a hemispherical cap of the rod's
// radius, the node sphere of Sect. 4 there), or at a joint both elements are clamped to (the
// convex side of a kink and every joint of a straight rod: the surface is the node's sphere
// there). Where two elements' points are both inside them (the concave side of a kink, where the
// tubes overlap) the nearer counts, so the gap is continuous where they hand over and the normal
// turns by the kink angle. A soft rod wrapped round a grain has many nearly equal minima along
// the wrap, which appear and vanish with every wiggle; one contact per chain keeps them from
// doubling the force. Two parts of a rod that touch the grain apart from each other (a U round
// it) are two chains and two contacts. Rods welded at a crossing are separate rods, each with
// its own contact: the grain meets two cylinders.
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
  // Whether element e owns the contact of a grain centred at p within `reach` of its closest
  // point on e, `mine` (see above), with the node positions `x`.
  bool owns(int e, std::span<const Vec3> x, const Vec3& p, const CurvePoint& mine, double reach) const;
};

RodElements rod_elements(const giraffe::Model& model);

}  // namespace coupling
