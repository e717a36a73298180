// Error-controlled steps (giraffe/src/step_error.cpp): the Zienkiewicz-Xie estimate's order on
// a smooth free vibration, and a return to a StateCopy that leaves no trace in later steps.
#include "giraffe/model.hpp"
#include "section_beam.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// A smooth free vibration: a cantilever of 2 quadratic elements (EI = 1, EA = GA = 10, rhoA = 1,
// rho I = 0.1, L = 1: T1 = 1.8 s) started without shear rate, v(s) = 1e-3 s^2 (0, 1, 0.6) and
// omega = v'(s) as rotation rates, after 0.2 s of steps of 1e-3 s. Every mode it excites is
// resolved by the steps below (a stiffer section or an initial shear rate excites modes that no
// step here resolves: their accelerations jump by O(1) in any step, and the estimate goes as h^2).
ModelDef free_vibration() {
  ModelDef d;
  RodDef rod = test::section_beam(Vector3d::Zero(), Vector3d(1, 0, 0), 2, 1.0, 0.0, 0.1, ElementType::quadratic, 10.0);
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  return d;
}

void start(Model& m) {
  for (int i = 0; i < m.node_count(); ++i) {
    const double x = m.position(i).x();
    m.set_velocity(i, 1e-3 * x * x * Vector3d(0, 1, 0.6), 2e-3 * x * Vector3d(0, -0.6, 1));
  }
  for (int k = 0; k < 200; ++k) REQUIRE(m.step(1e-3).converged);
}

}  // namespace

TEST_CASE("the Zienkiewicz-Xie estimate of a smooth free vibration scales as h^3", "[giraffe][step_error]") {
  Model m(free_vibration());
  start(m);
  StateCopy before;
  m.keep_state(before);
  std::vector<double> u, theta;
  for (double h : {0.02, 0.01, 0.005, 0.0025}) {
    REQUIRE(m.step(h).converged);
    u.push_back(m.step_error(before).displacement);
    theta.push_back(m.step_error(before).rotation);
    m.return_to(before);
  }
  // measured: displacement orders 2.71, 2.91, 2.97; the first halving is not yet asymptotic
  for (std::size_t k = 2; k < u.size(); ++k) {
    const double order_u = std::log2(u[k - 1] / u[k]), order_theta = std::log2(theta[k - 1] / theta[k]);
    INFO("h = " << 0.02 / std::pow(2.0, static_cast<double>(k)) << ": estimate " << u[k] << " m, " << theta[k]
                << " rad, observed orders " << order_u << ", " << order_theta);
    CHECK(order_u == Approx(3.0).margin(0.2));
    CHECK(order_theta == Approx(3.0).margin(0.2));
  }
}

TEST_CASE("a model returned to a StateCopy steps as if the step since had not been taken", "[giraffe][step_error]") {
  Model straight(free_vibration()), detour(free_vibration());
  start(straight);
  start(detour);
  StateCopy before;
  detour.keep_state(before);
  REQUIRE(detour.step(0.03).converged);
  detour.return_to(before);
  CHECK(detour.time() == straight.time());
  for (int k = 0; k < 5; ++k) {
    REQUIRE(straight.step(0.01).converged);
    REQUIRE(detour.step(0.01).converged);
  }
  for (int i = 0; i < straight.node_count(); ++i) {
    CHECK(detour.position(i) == straight.position(i));  // to the bit
    CHECK(detour.velocity(i) == straight.velocity(i));
    CHECK(detour.angular_velocity(i) == straight.angular_velocity(i));
  }
  CHECK(detour.energies().strain == straight.energies().strain);
  CHECK(detour.energies().kinetic == straight.energies().kinetic);
}
