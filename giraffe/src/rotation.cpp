// Rodrigues utilities that are not one-liners (FORMULATION.md §2, §7).
#include "rotation.hpp"

#include <algorithm>
#include <cmath>

namespace giraffe {

Vector3d rotation_vector(const Matrix3d& q) {
  const double c = std::clamp(0.5 * (q.trace() - 1.0), -1.0, 1.0);
  const Vector3d s = axial(q);  // sin(theta) e
  const double sn = s.norm();
  const double theta = std::atan2(sn, c);
  if (theta < 1e-6) return s * (1.0 + theta * theta / 6.0);  // theta / sin(theta) ~ 1 + theta^2/6
  if (c > -0.99) return s * (theta / sn);
  // Near pi: the axis from the symmetric part, Q + I = 2 cos^2(theta/2) I + 2 sin^2(theta/2) e e^T
  // ... i.e. (Q + Q^T)/2 - c I = (1 - c) e e^T; take the largest column.
  const Matrix3d b = 0.5 * (q + q.transpose()) - c * Matrix3d::Identity();
  int k = 0;
  b.diagonal().maxCoeff(&k);
  Vector3d e = b.col(k) / std::sqrt(std::max(b(k, k) * (1.0 - c), 1e-300));
  e.normalize();
  if (e.dot(s) < 0.0) e = -e;
  return theta * e;
}

Matrix3d retract(const Matrix3d& lambda, const Vector3d& dalpha) { return retract_by(lambda, rotation_matrix(dalpha)); }

Matrix3d retract_by(const Matrix3d& lambda, const Matrix3d& q) {
  const Matrix3d l = q * lambda;
  return 0.5 * l * (3.0 * Matrix3d::Identity() - l.transpose() * l);
}

}  // namespace giraffe
