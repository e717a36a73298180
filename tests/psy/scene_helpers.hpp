#pragma once
// Small builders shared by the psy tests.
#include <cmath>
#include <numbers>

#include "psy/scene_def.hpp"

namespace psy_test {

inline psy::MaterialDef material(double E, double nu, double rho) {
  return {"m", E, nu, rho};
}

inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// A floor z = 0 (rigid plane, normal +z).
inline psy::WallDef floor_wall() {
  psy::WallDef w;
  w.type = psy::WallDef::Type::plane;
  w.point = psy::Vec3::Zero();
  w.normal = psy::Vec3::UnitZ();
  return w;
}

inline psy::ParticleDef particle(const psy::Vec3& x, const psy::Vec3& v, double r) {
  psy::ParticleDef p;
  p.position = x;
  p.velocity = v;
  p.radius = r;
  return p;
}

}  // namespace psy_test
