// Grain-rod contact on the rod's surface (grain_rod_surface.hpp, rod_elements.hpp): the closest
// point on linear and quadratic centrelines, the gap and force independent of where along the
// element and of the mesh, the tangent against central finite differences, ownership at joints
// (no double contact) and the distance to a curved rod converging to the exact arc's.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "coupling/grain_rod_surface.hpp"
#include "coupling/rod_elements.hpp"
#include "giraffe/model.hpp"

using coupling::CurvePoint;
using coupling::ElementCurve;
using coupling::GrainRodLaw;
using coupling::Mat3;
using coupling::SurfacePair;
using coupling::Vec3;

namespace {

ElementCurve quadratic(const Vec3& a, const Vec3& m, const Vec3& b) {
  ElementCurve e;
  e.count = 3;
  e.node = {a, m, b};
  return e;
}

SurfacePair bent_pair() {
  SurfacePair p;
  p.element = quadratic(Vec3(0.0, 0.0, 0.0), Vec3(0.0004, 0.0011, 0.0051), Vec3(-0.0003, 0.0009, 0.0102));
  p.node_velocity = {Vec3(0.1, -0.4, 0.2), Vec3(0.7, -1.3, 0.5), Vec3(0.2, -2.1, 0.9)};
  p.node_angular_velocity = {Vec3(5.0, 1.0, -3.0), Vec3(30.0, -12.0, 55.0), Vec3(-7.0, 9.0, 2.0)};
  p.rod_radius = 0.0025;
  p.grain_position = Vec3(0.0012, 0.0118, 0.0061);
  p.grain_velocity = Vec3(0.1, -3.0, 0.2);
  p.grain_angular_velocity = Vec3(-8.0, 4.0, 21.0);
  p.grain_radius = 0.01;
  return p;
}

// d r_a / d X_b by central differences, the node velocities moving with the Newmark factor a.
Mat3 fd_block(const SurfacePair& p, const GrainRodLaw& law, double a, int row, int col, double h) {
  Mat3 k;
  for (int c = 0; c < 3; ++c) {
    SurfacePair plus = p, minus = p;
    const auto j = static_cast<std::size_t>(col);
    plus.element.node[j][c] += h;
    plus.node_velocity[j][c] += a * h;
    minus.element.node[j][c] -= h;
    minus.node_velocity[j][c] -= a * h;
    const auto i = static_cast<std::size_t>(row);
    k.col(c) = (coupling::grain_rod_surface_contact(plus, law, a).node_force[i] -
                coupling::grain_rod_surface_contact(minus, law, a).node_force[i]) / (2.0 * h);
  }
  return k;
}

// A straight rod along z from 0 to L as `elements` linear or quadratic elements.
giraffe::ModelDef straight(int elements, giraffe::ElementType type, double length) {
  giraffe::ModelDef def;
  def.materials.push_back({});
  def.materials[0].youngs_modulus = 210e9;
  def.materials[0].poisson_ratio = 0.3;
  def.materials[0].density = 8000;
  giraffe::RodDef rod;
  rod.name = "rod";
  rod.material = 0;
  rod.diameter = 0.005;
  rod.element = type;
  rod.nodes = giraffe::straight_nodes(Vec3::Zero(), Vec3(0, 0, length), elements, type);
  def.rods.push_back(rod);
  return def;
}

std::vector<Vec3> positions(const giraffe::Model& m) {
  std::vector<Vec3> x;
  for (int n = 0; n < m.node_count(); ++n) x.push_back(m.position(n));
  return x;
}

// The owned contacts of grain x on a model: (element, closest point).
std::vector<std::pair<int, CurvePoint>> owned(const coupling::RodElements& els, const std::vector<Vec3>& x,
                                              const Vec3& grain, double reach) {
  std::vector<std::pair<int, CurvePoint>> out;
  for (int e = 0; e < els.size(); ++e) {
    const CurvePoint p = coupling::closest_point(els.curve(e, x), grain);
    if ((p.c - grain).norm() < reach && els.owns(e, x, grain, p, reach)) out.push_back({e, p});
  }
  return out;
}

}  // namespace

TEST_CASE("surface contact: the closest point is the stationary point of the distance", "[coupling]") {
  const SurfacePair p = bent_pair();
  const CurvePoint c = coupling::closest_point(p.element, p.grain_position);
  REQUIRE(!c.clamped);
  CHECK(std::abs((c.c - p.grain_position).dot(c.dc)) < 1e-16);
  // a global minimum over the element: no sampled point is closer
  for (int k = 0; k <= 200; ++k) {
    const CurvePoint q = coupling::curve_point(p.element, -1.0 + k / 100.0);
    CHECK((q.c - p.grain_position).norm() >= (c.c - p.grain_position).norm() - 1e-15);
  }
  // beyond the end: clamped to the end node
  const CurvePoint end = coupling::closest_point(p.element, Vec3(0.0, 0.012, 0.02));
  CHECK(end.clamped);
  CHECK(end.xi == 1.0);
}

TEST_CASE("surface contact: tangent matches finite differences, sliding point included", "[coupling]") {
  SurfacePair p = bent_pair();
  const double a = 2.0 / 1e-6;  // gamma / (beta dt), trapezoidal rule at dt = 1 us
  for (const GrainRodLaw law : {GrainRodLaw{1.41e7, 0.0, 0.0}, GrainRodLaw{1.41e7, 5.45, 0.0},
                                GrainRodLaw{1.41e7, 5.45, 0.3, 1e-3}}) {
    const auto r = coupling::grain_rod_surface_contact(p, law, a);
    REQUIRE(r.point.active);
    REQUIRE(!r.where.clamped);
    double scale = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) scale = std::max(scale, r.stiffness[i][j].norm());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        // step small against the gap and, with friction, a h against v_reg
        const Mat3 fd = fd_block(p, law, a, i, j, law.friction > 0.0 ? 1e-11 : 1e-9);
        INFO("damping " << law.damping << " friction " << law.friction << " block " << i << j << "\n"
                        << r.stiffness[i][j] << "\nfd\n" << fd);
        CHECK((r.stiffness[i][j] - fd).norm() < 2e-6 * scale);
      }
  }
}

TEST_CASE("surface contact: the node forces are the point force, statically equivalent", "[coupling]") {
  const SurfacePair p = bent_pair();
  const auto r = coupling::grain_rod_surface_contact(p, GrainRodLaw{1.41e7, 5.45, 0.3}, 1e6);
  Vec3 f = Vec3::Zero(), m = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    f += r.node_force[static_cast<std::size_t>(a)];
    m += p.element.node[static_cast<std::size_t>(a)].cross(r.node_force[static_cast<std::size_t>(a)]);
  }
  CHECK((f - r.point.force).norm() < 1e-12 * r.point.force.norm());
  CHECK((m - r.where.c.cross(r.point.force)).norm() < 1e-12 * r.point.force.norm() * 0.01);
}

TEST_CASE("surface contact: on a straight rod the gap does not depend on where or on the mesh", "[coupling]") {
  // A grain of radius 0.01 m at 0.0115 m from the axis of a rod of radius 0.0025 m: gap -1 mm
  // wherever it sits along the rod, on 1 to 12 elements of either order, with one owner.
  for (const auto type : {giraffe::ElementType::linear, giraffe::ElementType::quadratic})
    for (int elements : {1, 3, 6, 12}) {
      const giraffe::Model model(straight(elements, type, 0.3));
      const coupling::RodElements els = coupling::rod_elements(model);
      const std::vector<Vec3> x = positions(model);
      for (int k = 0; k <= 60; ++k) {
        const double z = 0.3 * k / 60.0;
        const Vec3 grain(0.0115 * std::cos(k), 0.0115 * std::sin(k), z);
        const auto hits = owned(els, x, grain, 0.0125);
        INFO(elements << " elements, z = " << z);
        REQUIRE(hits.size() == 1);
        SurfacePair p;
        p.element = els.curve(hits[0].first, x);
        p.rod_radius = 0.0025;
        p.grain_position = grain;
        p.grain_radius = 0.01;
        const auto r = coupling::grain_rod_surface_contact(p, GrainRodLaw{1e5, 0.0, 0.0}, 0.0);
        CHECK(r.point.gap == Approx(-0.001).margin(1e-15));
        CHECK((r.point.force - Vec3(100.0 * std::cos(k), 100.0 * std::sin(k), 0.0)).norm() < 1e-9);
      }
    }
}

TEST_CASE("surface contact: a free end is a hemispherical cap", "[coupling]") {
  const giraffe::Model model(straight(4, giraffe::ElementType::quadratic, 0.2));
  const coupling::RodElements els = coupling::rod_elements(model);
  const std::vector<Vec3> x = positions(model);
  for (double angle : {0.0, 0.4, 0.9, 1.5}) {
    const Vec3 grain = Vec3(0, 0, 0.2) + 0.012 * Vec3(std::sin(angle), 0.0, std::cos(angle));
    const auto hits = owned(els, x, grain, 0.0125);
    REQUIRE(hits.size() == 1);
    CHECK(hits[0].first == 3);
    CHECK((hits[0].second.c - grain).norm() == Approx(0.012).epsilon(1e-12));
  }
}

TEST_CASE("surface contact: one owner at a kink, on both sides", "[coupling]") {
  // Two linear elements meeting at the origin with a 20 degree kink in the x-z plane.
  giraffe::ModelDef def = straight(2, giraffe::ElementType::linear, 0.2);
  const double kink = 20.0 * std::numbers::pi / 180.0;
  def.rods[0].nodes = {Vec3(0, 0, -0.1), Vec3(0, 0, 0), Vec3(0.1 * std::sin(kink), 0, 0.1 * std::cos(kink))};
  const giraffe::Model model(def);
  const coupling::RodElements els = coupling::rod_elements(model);
  const std::vector<Vec3> x = positions(model);
  REQUIRE(els.joint[0][1].element == 1);
  REQUIRE(els.joint[1][0].element == 0);
  // grains on a circle of radius 0.012 m about the joint, in the kink's plane: convex side
  // (x < 0) and concave side (x > 0); always exactly one contact, the gap continuous
  double previous = 0.0;
  for (int k = 0; k <= 360; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 360.0;
    const Vec3 grain = 0.012 * Vec3(std::cos(t), 0.0, std::sin(t));
    const auto hits = owned(els, x, grain, 0.0125);
    INFO("angle " << k);
    REQUIRE(hits.size() == 1);
    const double gap = (hits[0].second.c - grain).norm();
    if (k > 0) CHECK(std::abs(gap - previous) < 0.012 * 2.0 * std::numbers::pi / 360.0 * 1.01);
    previous = gap;
  }
}

TEST_CASE("surface contact: distance to an arc converges at the elements' order", "[coupling]") {
  // A quarter circle of radius R = 0.1 m as N elements with nodes on the arc; a grain centre at
  // 0.1 + 0.008 m from the arc's centre. Exact distance 0.008 m. Linear elements err as h^2,
  // quadratic ones as h^3 or better (nodes on the arc); both measured at the worst point.
  const double R = 0.1, off = 0.008;
  const auto worst = [&](int elements, giraffe::ElementType type) {
    const int per = type == giraffe::ElementType::linear ? 1 : 2;
    giraffe::ModelDef def = straight(elements, type, 0.1);
    def.rods[0].nodes.clear();
    for (int k = 0; k <= per * elements; ++k) {
      const double t = 0.5 * std::numbers::pi * k / (per * elements);
      def.rods[0].nodes.push_back(R * Vec3(std::cos(t), std::sin(t), 0.0));
    }
    const giraffe::Model model(def);
    const coupling::RodElements els = coupling::rod_elements(model);
    const std::vector<Vec3> x = positions(model);
    double err = 0.0;
    for (int k = 1; k < 400; ++k) {
      const double t = 0.5 * std::numbers::pi * k / 400.0;
      const Vec3 grain = (R + off) * Vec3(std::cos(t), std::sin(t), 0.0);
      const auto hits = owned(els, x, grain, 0.02);
      REQUIRE(hits.size() == 1);
      err = std::max(err, std::abs((hits[0].second.c - grain).norm() - off));
    }
    return err;
  };
  // a grain at the arc's centre, the whole arc within its reach: every element's point is a
  // minimum of nearly the same distance, one chain, one contact
  {
    giraffe::ModelDef def = straight(8, giraffe::ElementType::quadratic, 0.1);
    def.rods[0].nodes.clear();
    for (int k = 0; k <= 16; ++k)
      def.rods[0].nodes.push_back(R * Vec3(std::cos(0.5 * std::numbers::pi * k / 16), std::sin(0.5 * std::numbers::pi * k / 16), 0.0));
    const giraffe::Model model(def);
    const coupling::RodElements els = coupling::rod_elements(model);
    CHECK(owned(els, positions(model), Vec3(1e-4, 2e-4, 0.0), 0.11).size() == 1);
  }
  for (const auto type : {giraffe::ElementType::linear, giraffe::ElementType::quadratic}) {
    const double e1 = worst(4, type), e2 = worst(8, type), e3 = worst(16, type);
    const double order = std::log2(e2 / e3);
    INFO((type == giraffe::ElementType::linear ? "linear" : "quadratic") << ": " << e1 << " " << e2 << " " << e3);
    CHECK(std::log2(e1 / e2) > (type == giraffe::ElementType::linear ? 1.9 : 2.9));
    CHECK(order > (type == giraffe::ElementType::linear ? 1.9 : 2.9));
  }
}

TEST_CASE("surface contact: the broad phase's distance bound never exceeds the distance", "[coupling]") {
  const SurfacePair p = bent_pair();
  ElementCurve line = p.element;
  line.count = 2;
  line.node[1] = line.node[2];
  double tightest = 1.0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 x = Vec3(0.0, 0.0, 0.005) + 0.03 * Vec3(std::sin(1.3 * k), std::cos(0.7 * k), std::sin(0.31 * k));
    const double exact = (coupling::closest_point(p.element, x).c - x).norm();
    CHECK(coupling::distance_lower_bound(p.element, x) <= exact + 1e-15);
    tightest = std::min(tightest, exact - coupling::distance_lower_bound(p.element, x));
    CHECK(coupling::distance_lower_bound(line, x) == Approx((coupling::closest_point(line, x).c - x).norm()).epsilon(1e-12));
  }
  CHECK(tightest < 0.0015);  // within the curve's offset from its chord, 1.2 mm here
}
