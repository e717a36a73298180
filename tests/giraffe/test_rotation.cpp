// The one rotation update retract(Lambda, Delta alpha) = Q(Delta alpha) Lambda kept orthonormal
// (giraffe/FORMULATION.md §7), used for the Gauss-point, mass-point and nodal triads.
#include "rotation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace giraffe;

namespace {

double orthonormality_error(const Matrix3d& l) { return (l.transpose() * l - Matrix3d::Identity()).norm(); }

}  // namespace

TEST_CASE("retract applies Q(Delta alpha) and keeps the frame orthonormal", "[giraffe][rotation]") {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Vector3d a0(0.3, -0.2, 0.9);
  // from the identity it is Q(alpha) (orthonormal to round-off already)
  CHECK((retract(Matrix3d::Identity(), a0) - rotation_matrix(a0)).norm() < 1e-15);
  // 100k random increments of up to ~50 degrees: the frame stays orthonormal to round-off, and
  // each update equals Q Lambda to round-off
  Matrix3d l = Matrix3d::Identity();
  double worst_step = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const Vector3d a(u(gen), u(gen), u(gen));
    const Matrix3d next = retract(l, a);
    worst_step = std::max(worst_step, (next - rotation_matrix(a) * l).norm());
    l = next;
  }
  CHECK(orthonormality_error(l) < 1e-14);
  CHECK(l.determinant() == Approx(1.0).margin(1e-14));
  CHECK(worst_step < 1e-14);
  // a drifted frame (error 1e-6) comes back quadratically: error ~ (1e-6)^2
  Matrix3d drifted = rotation_matrix(a0);
  drifted(0, 1) += 1e-6;
  CHECK(orthonormality_error(drifted) > 1e-7);
  CHECK(orthonormality_error(retract(drifted, Vector3d::Zero())) < 1e-11);
}

TEST_CASE("rotation_vector inverts the rotation of retract up to pi", "[giraffe][rotation]") {
  for (double theta : {1e-8, 0.3, 2.0, 3.1, 3.14159}) {
    const Vector3d e = Vector3d(1, 2, 3).normalized();
    const Vector3d alpha = 2.0 * std::tan(0.5 * theta) * e;  // Rodrigues parameters
    CHECK((rotation_vector(retract(Matrix3d::Identity(), alpha)) - theta * e).norm() < 1e-9 * std::max(1.0, theta));
  }
}

TEST_CASE("rotation_vector_of_rodrigues is the log map of Q(alpha), 2 atan(|alpha|/2) e", "[giraffe][rotation]") {
  const Vector3d e = Vector3d(-2, 1, 0.5).normalized();
  for (double theta : {0.0, 1e-9, 5e-5, 1e-3, 0.3, 2.0, 3.1}) {
    const Vector3d alpha = 2.0 * std::tan(0.5 * theta) * e;
    // against the closed form and against the matrix path it replaces (the ledger's increments)
    CHECK((rotation_vector_of_rodrigues(alpha) - theta * e).norm() <= 1e-14 * std::max(1.0, theta));
    CHECK((rotation_vector_of_rodrigues(alpha) - rotation_vector(rotation_matrix(alpha))).norm() <=
          1e-12 * std::max(1.0, theta));
  }
}
