#pragma once
// Test rods given by their section constants, and support functions: a straight rod with bending stiffness EI, axial and
// shear stiffness EA = GA = `axial` EI (nearly inextensible), rhoA = 1 and the given rotary inertia.
#include "giraffe/model.hpp"
#include "giraffe/model_def.hpp"

namespace giraffe::test {

inline RodDef section_beam(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int elements, double ei,
                           double radius, double rho_i, ElementType type = ElementType::quadratic,
                           double axial = 1e4) {
  RodDef r;
  r.nodes = straight_nodes(from, to, elements, type);
  r.element = type;
  SectionDef s;
  s.EI1 = s.EI2 = s.GJ = ei;
  s.EA = s.GA1 = s.GA2 = axial * ei;
  s.rhoA = 1.0;
  s.rhoI1 = s.rhoI2 = rho_i;
  s.radius = radius;
  r.section = s;
  return r;
}

/// A support holding every node of a rod.
inline SupportDef all_nodes_held() {
  SupportDef s;
  s.node = kAllNodes;
  return s;
}

/// Sum over the supported nodes of `rod` of reaction component k (0-2: force [N], 3-5: moment).
inline double reaction_sum(const Model& m, int rod, int k) {
  double sum = 0.0;
  for (const SupportReaction& s : m.reactions())
    if (s.rod == rod) sum += s.values[k];
  return sum;
}

}  // namespace giraffe::test
