#pragma once
// Forces acting on each particle alone (no partner): gravity and drag, Eq. (2) and (4).
#include "psy/vec.hpp"

namespace psy {

// m g, the first term of Eq. (2).
inline Vec3 gravity_force(double mass, const Vec3& g) { return mass * g; }

// Eq. (4): f_drag = -c_F (v - v_F).
inline Vec3 drag_force(double c_fluid, const Vec3& v, const Vec3& v_fluid) {
  return -c_fluid * (v - v_fluid);
}

}  // namespace psy
