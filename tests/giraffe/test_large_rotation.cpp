// Rigid multi-turn rotation (zero internal force, giraffe/FORMULATION.md §13 (3)), the 45-degree bend of
// Bathe & Bolourchi (1979), gravity, welds, mesh-convergence rates of both element types.
#include "element.hpp"
#include "giraffe/model.hpp"
#include "section_beam.hpp"
#include "giraffe/reference_geometry.hpp"
#include "rotation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST_CASE("a curved rod rotated rigidly by three turns has zero internal force", "[giraffe][rotation]") {
  std::vector<Vector3d> nodes;
  for (int i = 0; i < 3; ++i) nodes.push_back(Vector3d(std::cos(0.4 * i), std::sin(0.4 * i), 0.2 * i));  // helix
  const auto triads = nodal_triads(nodes, ElementType::quadratic, std::nullopt);
  RodElement<3> el({nodes[0], nodes[1], nodes[2]}, {triads[0], triads[1], triads[2]});
  const LinearElasticSection section((Vector6d() << 1e4, 1e4, 1e4, 1.0, 2.0, 1.5).finished());
  const Vector3d axis = Vector3d(1, 2, 3).normalized();
  const Vector3d alpha = 2.0 * std::tan(std::numbers::pi / 8.0) * axis;  // 45 degrees per step
  const Matrix3d q = rotation_matrix(alpha);
  std::array<Vector3d, 3> x{nodes[0], nodes[1], nodes[2]};
  double worst = 0.0, energy = 0.0;
  for (int step = 0; step < 24; ++step) {
    ElementTrial<3> t;
    for (int a = 0; a < 3; ++a) {
      t.x[a] = x[a];
      t.du[a] = (q - Matrix3d::Identity()) * x[a];
      t.dalpha[a] = alpha;
    }
    RodElement<3>::Vec r = RodElement<3>::Vec::Zero();
    energy = std::max(energy, el.internal(section, t, r, nullptr));
    worst = std::max(worst, r.norm());
    el.commit(t);
    for (int a = 0; a < 3; ++a) x[a] += t.du[a];
  }
  CHECK(worst < 1e-10);
  CHECK(energy < 1e-20);
  CHECK((x[2] - nodes[2]).norm() < 1e-12);  // back after 3 full turns
}

TEST_CASE("45-degree bend of Bathe and Bolourchi", "[giraffe][static]") {
  ModelDef d;
  RodDef rod;
  for (int i = 0; i <= 16; ++i) {
    const double phi = std::numbers::pi / 4.0 * i / 16.0;
    rod.nodes.push_back(Vector3d(100 * std::sin(phi), 100 * (1 - std::cos(phi)), 0));
  }
  rod.element = ElementType::quadratic;
  SectionDef s;  // E = 1e7, G = E / 2, unit square section, J = 1/6, k_s = 5/6
  s.EA = 1e7;
  s.GA1 = s.GA2 = 5.0 / 6.0 * 5e6;
  s.EI1 = s.EI2 = 1e7 / 12.0;
  s.GJ = 5e6 / 6.0;
  s.rhoA = 1.0;
  s.rhoI1 = s.rhoI2 = 1.0 / 12.0;
  rod.section = s;
  rod.triad_hint = Vector3d(0, 0, 1);
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  d.loads.push_back({0, 16, Vector3d(0, 0, 600), Vector3d::Zero(), {}});
  Model m(d);
  const StepStatus st = m.solve_static(10);
  INFO(st.message);
  REQUIRE(st.converged);
  const Vector3d tip = m.position(16);
  INFO("tip " << tip.transpose());
  CHECK(tip.x() == Approx(47.15).margin(0.05));  // giraffe/FORMULATION.md §13 (5), same J, k_s
  CHECK(tip.y() == Approx(15.68).margin(0.05));
  CHECK(tip.z() == Approx(53.47).margin(0.05));
  CHECK((tip - Vector3d(47.2, 15.8, 53.4)).norm() < 0.3);  // published scatter (Simo & Vu-Quoc 1986)
}

namespace {

ModelDef straight(int elements, ElementType type, double length) {
  ModelDef d;
  RodDef rod = test::section_beam(Vector3d::Zero(), Vector3d(length, 0, 0), elements, 1.0, 0.0, 1e-3, type, 1e5);
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  return d;
}

double rollup_error(int elements, ElementType type) {
  ModelDef d = straight(elements, type, 1.0);
  const int tip = static_cast<int>(d.rods[0].nodes.size()) - 1;
  const double kappa = std::numbers::pi;  // half circle
  d.loads.push_back({0, tip, Vector3d::Zero(), Vector3d(0, 0, kappa), {}});
  Model m(d);
  REQUIRE(m.solve_static(4).converged);
  return (m.position(tip) - Vector3d(0.0, 2.0 / kappa, 0.0)).norm();
}

}  // namespace

TEST_CASE("mesh convergence: 2-node O(h^2), 3-node faster", "[giraffe][static]") {
  const double l4 = rollup_error(4, ElementType::linear), l8 = rollup_error(8, ElementType::linear),
               l16 = rollup_error(16, ElementType::linear);
  const double q2 = rollup_error(2, ElementType::quadratic), q4 = rollup_error(4, ElementType::quadratic);
  const double rate_l = std::log2(l8 / l16), rate_q = std::log2(q2 / q4);
  INFO("linear errors " << l4 << " " << l8 << " " << l16 << " quadratic " << q2 << " " << q4);
  CHECK(std::log2(l4 / l8) == Approx(2.0).margin(0.2));
  CHECK(rate_l == Approx(2.0).margin(0.2));
  CHECK(rate_q > 3.5);
}

TEST_CASE("gravity on a cantilever: q L^4 / (8 EI)", "[giraffe][static]") {
  ModelDef d = straight(10, ElementType::quadratic, 1.0);
  d.gravity = Vector3d(0, 0, -1e-3);  // q = rhoA g = 1e-3 N/m: linear range
  Model m(d);
  REQUIRE(m.solve_static(1).converged);
  CHECK(m.position(20).z() == Approx(-1e-3 / 8.0 - 1e-3 / (2 * 1e5)).epsilon(1e-3));
  CHECK(m.reactions()[0].values[2] == Approx(1e-3).epsilon(1e-9));
}

TEST_CASE("two collinear rods welded at a node act as one rod", "[giraffe][static][weld]") {
  ModelDef one = straight(10, ElementType::quadratic, 1.0);
  one.loads.push_back({0, 20, Vector3d(0, 2.0, 0), Vector3d::Zero(), {}});
  Model a(one);
  REQUIRE(a.solve_static(5).converged);
  ModelDef two;
  RodDef r1 = one.rods[0], r2 = one.rods[0];
  r1.nodes = straight_nodes(Vector3d::Zero(), Vector3d(0.5, 0, 0), 5, ElementType::quadratic);
  r2.nodes = straight_nodes(Vector3d(0.5, 0, 0), Vector3d(1, 0, 0), 5, ElementType::quadratic);
  r2.supports.clear();
  two.rods = {r1, r2};
  two.joints.push_back({{{0, 10}, {1, 0}}});
  two.loads.push_back({1, 10, Vector3d(0, 2.0, 0), Vector3d::Zero(), {}});
  Model b(two);
  REQUIRE(b.solve_static(5).converged);
  CHECK((b.position(21) - a.position(20)).norm() < 1e-9);
  CHECK((b.position(10) - b.position(11)).norm() < 1e-14);
  CHECK_FALSE(b.rod_at_rest(0, 1.0));  // loaded through the weld
  ModelDef quiet = straight(4, ElementType::linear, 1.0);
  CHECK(Model(quiet).rod_at_rest(0, 1.0));
  quiet.loads.push_back({0, 4, Vector3d(1, 0, 0), Vector3d::Zero(), {HistoryType::ramp, 0.5, 0.0, 0.6, 0, 0, {}, {}}});
  CHECK(Model(quiet).rod_at_rest(0, 0.4));   // load starts after the horizon
  CHECK_FALSE(Model(quiet).rod_at_rest(0, 1.0));
}
