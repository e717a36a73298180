#pragma once
// Test rods given by their section constants: a straight rod of quadratic elements with bending
// stiffness EI, EA = GA = 1e4 EI (nearly inextensible), rhoA = 1 and the given rotary inertia.
#include "giraffe/model_def.hpp"

namespace giraffe::test {

inline RodDef section_beam(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int elements, double ei,
                           double radius, double rho_i) {
  RodDef r;
  r.nodes = straight_nodes(from, to, elements, ElementType::quadratic);
  SectionDef s;
  s.EI1 = s.EI2 = s.GJ = ei;
  s.EA = s.GA1 = s.GA2 = 1e4 * ei;
  s.rhoA = 1.0;
  s.rhoI1 = s.rhoI2 = rho_i;
  s.radius = radius;
  r.section = s;
  return r;
}

}  // namespace giraffe::test
