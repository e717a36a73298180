#pragma once
// Orientations as unit quaternions and rotation vectors (the grains' spin, integrator.hpp).
#include <cmath>

#include "psy/vec.hpp"

namespace psy {

// Unit quaternion of a rotation vector (exponential map). Below theta = 0.1 rad (a grain
// spinning at up to 2000 rad/s at dt = 5e-5 s) the Taylor series of cos(theta/2) and
// sin(theta/2)/theta up to theta^8 replace sin/cos: the first term left out is below
// (theta/2)^10 / 10! < 3e-20, under the round-off of the result.
inline Quat quaternion_of(const Vec3& a) {
  const double t2 = a.squaredNorm();  // theta^2
  double c, s;                        // cos(theta/2), sin(theta/2)/theta
  if (t2 < 1e-2) {
    const double u = 0.25 * t2;  // (theta/2)^2
    c = 1.0 + u * (-1.0 / 2 + u * (1.0 / 24 + u * (-1.0 / 720 + u * (1.0 / 40320))));
    s = 0.5 * (1.0 + u * (-1.0 / 6 + u * (1.0 / 120 + u * (-1.0 / 5040 + u * (1.0 / 362880)))));
  } else {
    const double t = std::sqrt(t2);
    c = std::cos(0.5 * t);
    s = std::sin(0.5 * t) / t;
  }
  return Quat(c, s * a.x(), s * a.y(), s * a.z());
}

// Rotation vector (angle in [0, pi] times unit axis) of a unit quaternion.
Vec3 rotation_vector_of(const Quat& q);

// Rotation vector of R(b) R(a): total rotation a followed by increment b (both rotation vectors).
Vec3 compose_rotation(const Vec3& total, const Vec3& increment);

}  // namespace psy
