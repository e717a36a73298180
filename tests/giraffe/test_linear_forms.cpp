// Shared linearisations (linear_element.hpp LinearForms): elements whose K0 and M0 agree to
// round-off share one form, any real difference keeps its own.
#include "linear_element.hpp"

#include <catch2/catch.hpp>

using namespace giraffe;

namespace {

LinearElement form(double scale, double perturbation) {
  LinearElement lin;
  lin.k0 = Eigen::MatrixXd::Identity(12, 12) * scale;
  lin.k0(0, 5) = lin.k0(5, 0) = 0.25 * scale;
  lin.m0 = Eigen::MatrixXd::Identity(12, 12) * 0.01;
  lin.k0(3, 3) += perturbation * scale;
  return lin;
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
