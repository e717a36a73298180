#pragma once
// CaseDef builders for the coupling tests (by hand: the tests do not depend on the case reader).
#include "coupling/coupling_def.hpp"

namespace coupling_test {

// A straight clamped (or free) rod from `from` to `to`.
inline giraffe::RodDef straight_rod(const char* name, const Eigen::Vector3d& from,
                                    const Eigen::Vector3d& to, int elements, double diameter,
                                    bool clamped) {
  giraffe::RodDef rod;
  rod.name = name;
  rod.material = 0;
  rod.diameter = diameter;
  rod.element = giraffe::ElementType::quadratic;
  rod.nodes = giraffe::straight_nodes(from, to, elements, rod.element);
  if (clamped) rod.supports.push_back(giraffe::SupportDef{});  // node 0, all six DOFs
  return rod;
}

// Example 6.1 (elastic): grain d 0.02 m, 1300 kg/m3, 10 GPa, nu 0.45, at (0, 0.05, 0.04) with
// v = (0, -60, 0); clamped steel rod d 0.005 m, L 0.05 m along z, 10 quadratic elements;
// eps_n 1.41e7 N/m, no damping or friction, no gravity, drag c_F = 0.005 N s/m (Sect. 6).
inline coupling::CaseDef paper_6_1_elastic(double dt, double end) {
  coupling::CaseDef c;
  c.run.end = end;
  c.run.dt = dt;
  c.run.output_interval = end / 100;
  c.run.has_time = true;
  c.scene.materials.push_back({"grain", 10e9, 0.45, 1300});
  psy::ParticleDef p;
  p.position = {0, 0.05, 0.04};
  p.velocity = {0, -60, 0};
  p.radius = 0.01;
  c.scene.particles.push_back(p);
  c.scene.drag = 0.005;
  c.has_particles = true;
  c.rods.materials.push_back({"steel", 210e9, 0.3, 8000});
  c.rods.rods.push_back(straight_rod("post", {0, 0, 0}, {0, 0, 0.05}, 10, 0.005, true));
  c.rods.dt = dt;
  c.has_rods = true;
  coupling::GrainRodContactDef law;
  law.penalty_auto = false;
  law.penalty = 1.41e7;
  c.grain_rod = law;
  return c;
}

}  // namespace coupling_test
