#pragma once
// Rodrigues rotation utilities (FORMULATION.md §2). alpha = 2 tan(theta/2) e, A = skew(alpha),
// g = 4 / (4 + alpha.alpha) (paper Eq. 17 with the erratum applied).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace giraffe {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// skew(a) b = a x b.
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// axial(skew(a)) = a (of the skew part of m).
inline Vector3d axial(const Matrix3d& m) {
  return 0.5 * Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

inline double rodrigues_g(const Vector3d& alpha) { return 4.0 / (4.0 + alpha.squaredNorm()); }

/// Q(alpha) = I + g (A + A^2 / 2)   (Eq. 17).
inline Matrix3d rotation_matrix(const Vector3d& alpha) {
  const Matrix3d a = skew(alpha);
  return Matrix3d::Identity() + rodrigues_g(alpha) * (a + 0.5 * a * a);
}

/// Xi(alpha) = g (I + A/2): spin axial(dQ Q^T) = Xi dalpha.
inline Matrix3d xi_matrix(const Vector3d& alpha) {
  return rodrigues_g(alpha) * (Matrix3d::Identity() + 0.5 * skew(alpha));
}

/// Xi^{-1} = I - A/2 + alpha alpha^T / 4.
inline Matrix3d xi_inverse(const Vector3d& alpha) {
  return Matrix3d::Identity() - 0.5 * skew(alpha) + 0.25 * alpha * alpha.transpose();
}

/// Xi' = -(g/2)(alpha.alpha') Xi + (g/2) skew(alpha').
inline Matrix3d xi_derivative(const Vector3d& alpha, const Vector3d& dalpha) {
  const double g = rodrigues_g(alpha);
  return -0.5 * g * alpha.dot(dalpha) * xi_matrix(alpha) + 0.5 * g * skew(dalpha);
}

/// V(v) = d(Xi^T v)/d alpha = -(g/2)(Xi^T v) alpha^T + (g/2) skew(v).
inline Matrix3d v_matrix(const Vector3d& alpha, const Vector3d& v) {
  const double g = rodrigues_g(alpha);
  return -0.5 * g * (xi_matrix(alpha).transpose() * v) * alpha.transpose() + 0.5 * g * skew(v);
}

/// V'(v) = d(V(v) alpha')/d alpha  (FORMULATION.md §2).
inline Matrix3d v_prime_matrix(const Vector3d& alpha, const Vector3d& dalpha, const Vector3d& v) {
  const double g = rodrigues_g(alpha);
  const double ad = alpha.dot(dalpha);
  const Vector3d xtv = xi_matrix(alpha).transpose() * v;
  return 0.25 * g * g * ad * xtv * alpha.transpose() -
         0.5 * g * (ad * v_matrix(alpha, v) + xtv * dalpha.transpose()) -
         0.25 * g * g * v.cross(dalpha) * alpha.transpose();
}

/// Rodrigues vector of a rotation matrix, 2 axial(Q - Q^T) / (1 + tr Q); rotations below pi.
inline Vector3d rodrigues_vector(const Matrix3d& q) {
  return 4.0 * axial(q) / (1.0 + q.trace());
}

/// Rotation vector theta e of the Rodrigues vector alpha = 2 tan(theta / 2) e, without forming
/// Q(alpha): the same as rotation_vector(rotation_matrix(alpha)) to round-off.
inline Vector3d rotation_vector_of_rodrigues(const Vector3d& alpha) {
  const double a = alpha.norm();
  if (a < 1e-4) return alpha * (1.0 - a * a / 12.0);  // 2 atan(a/2) / a = 1 - a^2/12 + a^4/80 - ...
  return alpha * (2.0 * std::atan(0.5 * a) / a);
}

/// Rotation vector theta e of a rotation matrix (log map), valid up to and including pi.
Vector3d rotation_vector(const Matrix3d& q);

/// The one rotation update of a committed frame (FORMULATION.md §7): Lambda <- Q(Delta alpha) Lambda,
/// with one Newton step of the polar decomposition, L (3 I - L^T L) / 2, so the product stays
/// orthonormal to round-off over any number of steps. Used for the Gauss-point, mass-point and
/// nodal triads alike.
Matrix3d retract(const Matrix3d& lambda, const Vector3d& dalpha);
/// The same with Q(Delta alpha) already formed.
Matrix3d retract_by(const Matrix3d& lambda, const Matrix3d& q);

}  // namespace giraffe
