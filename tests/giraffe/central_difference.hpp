#pragma once
// Central differences of the giraffe tests' finite-difference checks (rod-rod pair tangents and
// energy gradients): the 12 coordinates of a pair's four end points, step h.
#include "rod_contact.hpp"

#include <array>
#include <cmath>

namespace giraffe::test {

inline std::array<Eigen::Vector3d, 4> points(const Vector12d& xv) {
  std::array<Eigen::Vector3d, 4> x;
  for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(k)] = xv.segment<3>(3 * k);
  return x;
}

/// A fixed, generic pair velocity for the damped checks.
inline Vector12d pair_velocity() {
  Vector12d v;
  for (int i = 0; i < 12; ++i) v[i] = 0.1 * std::sin(1.0 + i);
  return v;
}

/// d g / d x of a function g at xv with `Rows` components (column j: the derivative along x_j).
template <int Rows, class G>
Eigen::Matrix<double, Rows, 12> central_jacobian(const Vector12d& xv, G g, double h) {
  Eigen::Matrix<double, Rows, 12> k;
  for (int j = 0; j < 12; ++j) {
    Vector12d a = xv, b = xv;
    a[j] += h;
    b[j] -= h;
    k.col(j) = (g(a) - g(b)) / (2 * h);
  }
  return k;
}

/// d f / d x of a scalar function f at xv.
template <class F>
Vector12d central_gradient(const Vector12d& xv, F f, double h) {
  const auto row = [&](const Vector12d& x) { return Eigen::Matrix<double, 1, 1>(f(x)); };
  return central_jacobian<1>(xv, row, h).transpose();
}

}  // namespace giraffe::test
