// Static verification: elastica (elliptic integrals), roll-up into a circle, 45-degree bend
// (Bathe & Bolourchi 1979), reactions (giraffe/FORMULATION.md §9), mesh-convergence rates.
#include "giraffe/model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// Cantilever along x from the origin, clamped at x = 0; EI = 1, EA = GA = 1e7 EI / L^2 (giraffe/FORMULATION.md §13 (1)).
ModelDef cantilever(int elements, ElementType type, double length = 1.0) {
  ModelDef d;
  RodDef rod;
  rod.name = "beam";
  rod.nodes = straight_nodes(Vector3d::Zero(), Vector3d(length, 0, 0), elements, type);
  rod.element = type;
  SectionDef s;
  s.EI1 = s.EI2 = s.GJ = 1.0;
  s.EA = s.GA1 = s.GA2 = 1e7 / (length * length);
  s.rhoA = 1.0;
  s.rhoI1 = s.rhoI2 = 1e-4;
  rod.section = s;
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  d.solver.analysis = Analysis::static_analysis;
  return d;
}

// Elastica of a cantilever under a dead tip force P normal to the axis (Bisshopp & Drucker 1945):
// sqrt(P L^2/EI) = K(k) - F(k, phi1), sin(phi1) = 1/(k sqrt 2), k^2 = (1 + sin theta0)/2;
// horizontal projection sqrt(2 sin theta0 / a), deflection 1 - 2 (E(k) - E(k, phi1)) / sqrt(a).
void elastica(double a, double& shortening, double& deflection) {
  double lo = 1.0 / std::sqrt(2.0) + 1e-12, hi = 1.0 - 1e-12;
  auto f = [&](double k) { return std::comp_ellint_1(k) - std::ellint_1(k, std::asin(1.0 / (k * std::sqrt(2.0)))) - std::sqrt(a); };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  const double k = 0.5 * (lo + hi);
  const double phi1 = std::asin(1.0 / (k * std::sqrt(2.0)));
  const double sin_t0 = 2.0 * k * k - 1.0;
  shortening = 1.0 - std::sqrt(2.0 * sin_t0 / a);
  deflection = 1.0 - 2.0 * (std::comp_ellint_2(k) - std::ellint_2(k, phi1)) / std::sqrt(a);
}

}  // namespace

TEST_CASE("elastica: cantilever under a tip force over a range of loads", "[giraffe][static]") {
  double s3, d3;
  elastica(3.0, s3, d3);
  CHECK(s3 == Approx(0.25442).margin(2e-5));  // reference numbers of giraffe/FORMULATION.md §13
  CHECK(d3 == Approx(0.60325).margin(2e-5));
  for (double load : {1.0, 3.0, 10.0}) {
    ModelDef d = cantilever(10, ElementType::quadratic);
    d.loads.push_back({0, 20, Vector3d(0, load, 0), Vector3d::Zero(), {}});
    Model m(d);
    const StepStatus st = m.solve_static(load > 5 ? 10 : 5);
    INFO(st.message);
    REQUIRE(st.converged);
    double s, defl;
    elastica(load, s, defl);
    const Vector3d tip = m.position(20);
    INFO("P L^2/EI = " << load);
    CHECK(1.0 - tip.x() == Approx(s).margin(2e-4));
    CHECK(tip.y() == Approx(defl).margin(2e-4));
    CHECK(std::abs(tip.z()) < 1e-10);
    // clamp reaction balances the load; moment about the clamp = -(x_tip x P)
    const auto& r = m.reactions().at(0).values;
    CHECK(r[1] == Approx(-load).epsilon(1e-6));
    CHECK(r[5] == Approx(-load * tip.x()).epsilon(1e-5));
  }
}

TEST_CASE("roll-up: an end moment 2 pi EI / L bends the cantilever into a full circle", "[giraffe][static]") {
  const double length = 10.0;
  for (double fraction : {0.75, 1.0}) {
    ModelDef d = cantilever(10, ElementType::quadratic, length);
    const double moment = fraction * 2.0 * std::numbers::pi / length;  // EI = 1
    d.loads.push_back({0, 20, Vector3d::Zero(), Vector3d(0, 0, moment), {}});
    Model m(d);
    const StepStatus st = m.solve_static(fraction < 1.0 ? 6 : 8);
    INFO(st.message);
    REQUIRE(st.converged);
    const double kappa = moment;  // curvature M / EI
    const Vector3d exact(std::sin(kappa * length) / kappa, (1.0 - std::cos(kappa * length)) / kappa, 0.0);
    INFO("fraction " << fraction << " tip " << m.position(20).transpose());
    CHECK((m.position(20) - exact).norm() < 2e-3 * length);
    // tip triad rotated by kappa L about z: t3 = (cos, sin, 0)
    CHECK(m.triad(20).col(2).x() == Approx(std::cos(kappa * length)).margin(1e-4));
    if (fraction == 0.75) {
      CHECK(m.position(20).x() == Approx(-2.12204).margin(2e-4));  // giraffe/FORMULATION.md §13 (2)
      CHECK(m.position(20).y() == Approx(2.12204).margin(2e-4));
    }
  }
}
