// Shared linearisations (linear_element.hpp LinearForms): elements whose K0 and M0 agree to
// round-off share one form, any real difference keeps its own; the forces of a linear element.
#include "linear_element.hpp"

#include <catch2/catch.hpp>

using namespace giraffe;

namespace {

LinearElement form(double scale, double perturbation) {
  Eigen::MatrixXd k0 = Eigen::MatrixXd::Identity(12, 12) * scale;
  k0(0, 5) = k0(5, 0) = 0.25 * scale;
  k0(3, 3) += perturbation * scale;
  return make_linear_element(k0, Eigen::MatrixXd::Identity(12, 12) * 0.01);
}

// A symmetric K0 and an M0 with the block form of RodElement::mass_matrix (m_ab I on the
// translations, J_ab on the rotations, nothing between them), both with unequal entries.
template <int NN>
LinearElement random_element() {
  constexpr int n = 6 * NN;
  const Eigen::MatrixXd k = Eigen::MatrixXd::Random(n, n) * 1e6;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < NN; ++a)
    for (int b = 0; b < NN; ++b) {
      m.block<3, 3>(6 * a, 6 * b) = (0.1 + 0.01 * (a + 2 * b)) * Eigen::Matrix3d::Identity();
      m.block<3, 3>(6 * a + 3, 6 * b + 3) = Eigen::Matrix3d::Random() * 1e-3;
    }
  return make_linear_element(k + k.transpose(), m);
}

// LinearElement::forces against the dense products K0 d, M0 acc, alpha M0 vel + beta K0 vel.
template <int NN>
void check_forces() {
  using Vec = typename RodElement<NN>::Vec;
  const LinearElement lin = random_element<NN>();
  const Vec d = Vec::Random() * 1e-3, acc = Vec::Random(), vel = Vec::Random() * 0.1;
  const double alpha = 0.7, beta = 2e-4;
  LinearElement::Forces<NN> f;
  lin.forces<NN>(d, acc, vel, alpha, beta, f);
  const Vec internal = lin.k0 * d, inertial = lin.m0 * acc, damping = alpha * lin.m0 * vel + beta * lin.k0 * vel;
  CHECK((f.internal - internal).norm() <= 1e-13 * internal.norm());
  CHECK((f.inertial - inertial).norm() <= 1e-13 * inertial.norm());
  CHECK((f.damping - damping).norm() <= 1e-13 * damping.norm());
}

}  // namespace

TEST_CASE("linear forms: round-off twins share one form, different elements do not", "[giraffe][linear]") {
  LinearForms forms;
  add_linear_form(forms, form(2e8, 0.0));
  add_linear_form(forms, form(2e8, 3e-16));  // the same geometry through other round-off
  add_linear_form(forms, form(2e8, 1e-6));   // a slightly different element
  add_linear_form(forms, form(3e8, 0.0));    // another section
  add_linear_form(forms, form(2e8, 0.0));
  REQUIRE(forms.of_element.size() == 5);
  CHECK(forms.forms.size() == 3);
  CHECK(forms.of_element[1] == forms.of_element[0]);
  CHECK(forms.of_element[2] != forms.of_element[0]);
  CHECK(forms.of_element[3] != forms.of_element[0]);
  CHECK(forms.of_element[3] != forms.of_element[2]);
  CHECK(forms.of_element[4] == forms.of_element[0]);
  add_no_linear_form(forms);
  CHECK(forms.of_element.back() == -1);
}

TEST_CASE("linear element forces: the padded K0 kernel and M0's blocks give the dense products", "[giraffe][linear]") {
  check_forces<2>();
  check_forces<3>();
  CHECK_THROWS_AS(make_linear_element(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Identity(6, 6)), std::invalid_argument);
}
