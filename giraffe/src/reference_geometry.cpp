// Reference nodes and nodal triads (FORMULATION.md §11).
#include "giraffe/reference_geometry.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace giraffe {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Vector3d> straight_nodes(const Vector3d& from, const Vector3d& to, int elements, ElementType type) {
  if (elements < 1) throw std::invalid_argument("straight_nodes: elements must be >= 1");
  const int per = type == ElementType::linear ? 1 : 2;
  if (elements > (std::numeric_limits<int>::max() - 1) / per)
    throw std::invalid_argument("straight_nodes: the node count must fit an int");
  const int count = elements * per + 1;
  std::vector<Vector3d> nodes(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    nodes[static_cast<std::size_t>(i)] = from + (to - from) * (static_cast<double>(i) / (count - 1));
  return nodes;
}

std::vector<Vector3d> arc_nodes(const Vector3d& from, const Vector3d& center, const Vector3d& axis,
                               double angle, int elements, ElementType type) {
  std::vector<Vector3d> nodes = straight_nodes(Vector3d::Zero(), Vector3d::UnitX(), elements, type);
  for (Vector3d& x : nodes) x = center + Eigen::AngleAxisd(angle * x.x(), axis) * (from - center);
  return nodes;
}

std::vector<Matrix3d> nodal_triads(const std::vector<Vector3d>& nodes, ElementType type,
                                   const std::optional<Vector3d>& hint) {
  const int per = type == ElementType::linear ? 1 : 2;
  const int count = static_cast<int>(nodes.size());
  if (count < per + 1 || (count - 1) % per != 0)
    throw std::invalid_argument("nodal_triads: node count does not fit the element type");
  std::vector<Vector3d> tangent(nodes.size(), Vector3d::Zero());
  for (int e = 0; e < (count - 1) / per; ++e) {
    const int a = e * per;
    for (int k = 0; k <= per; ++k) {
      Vector3d d;  // dz/dxi at local node k
      if (per == 1) {
        d = nodes[a + 1] - nodes[a];
      } else {
        const double xi = -1.0 + k;  // -1, 0, 1
        d = (xi - 0.5) * nodes[a] - 2.0 * xi * nodes[a + 1] + (xi + 0.5) * nodes[a + 2];
      }
      if (d.norm() <= 0.0) throw std::invalid_argument("nodal_triads: coincident nodes");
      tangent[a + k] += d.normalized();
    }
  }
  std::vector<Matrix3d> triads(nodes.size());
  Vector3d h;
  if (hint) {
    h = *hint;
  } else {
    const Vector3d t = tangent[0].normalized();
    int i = 0;
    t.cwiseAbs().minCoeff(&i);
    h = Vector3d::Unit(i);
  }
  for (int i = 0; i < count; ++i) {
    const Vector3d t3 = tangent[i].normalized();
    Vector3d t1 = h - h.dot(t3) * t3;
    if (t1.norm() < 1e-6) throw std::invalid_argument("nodal_triads: triad hint parallel to the rod axis");
    t1.normalize();
    triads[i].col(0) = t1;
    triads[i].col(1) = t3.cross(t1);
    triads[i].col(2) = t3;
    if (!hint) h = t1;  // propagate: keeps t1 continuous along a curved rod
  }
  return triads;
}

}  // namespace giraffe
