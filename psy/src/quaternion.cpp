#include "psy/quaternion.hpp"

#include <cmath>

namespace psy {

Vec3 rotation_vector_of(const Quat& q) {
  const Vec3 v = q.vec();
  const double sn = v.norm();
  if (sn == 0.0) return Vec3::Zero();
  // Shortest rotation: flip the quaternion's sign when w < 0 so the angle stays in [0, pi].
  const double w = q.w() < 0.0 ? -q.w() : q.w();
  const double angle = 2.0 * std::atan2(sn, w);
  return (q.w() < 0.0 ? -angle : angle) / sn * v;
}

Vec3 compose_rotation(const Vec3& total, const Vec3& increment) {
  return rotation_vector_of((quaternion_of(increment) * quaternion_of(total)).normalized());
}

}  // namespace psy
