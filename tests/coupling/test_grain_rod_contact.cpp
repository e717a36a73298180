// Grain-rod contact law of Sect. 4: values of Eq. (23)-(28), (34) and the tangent of
// Eq. (29)-(33) plus the damping and friction terms against central finite differences.
#include <catch2/catch.hpp>

#include "coupling/grain_rod_contact.hpp"

using coupling::GrainRodLaw;
using coupling::GrainRodPair;
using coupling::Mat3;
using coupling::Vec3;

namespace {

GrainRodPair penetrating_pair() {
  GrainRodPair p;
  p.node_position = Vec3(0.001, 0.0123, 0.0203);
  p.node_velocity = Vec3(0.4, -1.3, 0.7);
  p.node_angular_velocity = Vec3(30.0, -12.0, 55.0);
  p.node_radius = 0.0025;
  p.grain_position = Vec3(0.0, 0.0, 0.02);
  p.grain_velocity = Vec3(0.1, -3.0, 0.2);
  p.grain_angular_velocity = Vec3(-8.0, 4.0, 21.0);
  p.grain_radius = 0.01;
  return p;
}

// d r / d x1 by central differences, moving v1 with the Newmark factor a as giraffe does.
Mat3 fd_stiffness(const GrainRodPair& p, const GrainRodLaw& law, double a, double h) {
  Mat3 k;
  for (int c = 0; c < 3; ++c) {
    GrainRodPair plus = p, minus = p;
    plus.node_position[c] += h;
    plus.node_velocity[c] += a * h;
    minus.node_position[c] -= h;
    minus.node_velocity[c] -= a * h;
    k.col(c) = (coupling::grain_rod_contact(plus, law, a).force -
                coupling::grain_rod_contact(minus, law, a).force) / (2.0 * h);
  }
  return k;
}

}  // namespace

TEST_CASE("grain-rod contact: gap, normal and force follow Eq. (23)-(28)", "[coupling]") {
  GrainRodPair p = penetrating_pair();
  p.node_velocity = p.grain_velocity;  // no relative motion: pure penalty
  const GrainRodLaw law{1.41e7, 0.0, 0.0};
  const auto r = coupling::grain_rod_contact(p, law, 0.0);
  const Vec3 d = p.node_position - p.grain_position;
  const double g = d.norm() - 0.0125;
  REQUIRE(r.active);
  CHECK(r.gap == Approx(g).epsilon(1e-14));
  CHECK((r.normal - d.normalized()).norm() < 1e-15);
  // Eq. (28): force on the grain eps g n, pointing away from the rod node (g < 0).
  CHECK((r.force - 1.41e7 * g * d.normalized()).norm() < 1e-9 * std::abs(1.41e7 * g));
  CHECK(r.force.dot(d) < 0.0);
  CHECK(r.energy == Approx(0.5 * 1.41e7 * g * g).epsilon(1e-14));
  CHECK(r.dissipated_power == 0.0);
  // Eq. (33) exactly: eps [f I + (1 - f) n n^T].
  const double f = g / d.norm();
  const Vec3 n = d.normalized();
  const Mat3 eq33 = 1.41e7 * (f * Mat3::Identity() + (1.0 - f) * n * n.transpose());
  CHECK((r.stiffness - eq33).norm() < 1e-9 * eq33.norm());

  p.node_position = p.grain_position + Vec3(0.0, 0.0126, 0.0);  // 0.1 mm apart: no contact
  CHECK_FALSE(coupling::grain_rod_contact(p, law, 0.0).active);
}

TEST_CASE("grain-rod contact: damping of Eq. (34)-(36) and its dissipation", "[coupling]") {
  const GrainRodPair p = penetrating_pair();
  const GrainRodLaw law{1.46e6, 5.45, 0.0};
  const auto r = coupling::grain_rod_contact(p, law, 0.0);
  const Vec3 n = r.normal;
  const double vn = (p.node_velocity - p.grain_velocity).dot(n);
  CHECK((r.force - (1.46e6 * r.gap + 5.45 * vn) * n).norm() < 1e-12 * r.force.norm());
  CHECK(r.dissipated_power == Approx(5.45 * vn * vn).epsilon(1e-14));
}

TEST_CASE("grain-rod contact: tangent matches finite differences", "[coupling]") {
  const GrainRodPair p = penetrating_pair();
  const double a = 0.5 / (0.25 * 1e-6);  // gamma / (beta dt) for dt = 1 us
  struct Case {
    const char* name;
    GrainRodLaw law;
    double a;
  };
  const Case cases[] = {
      {"penalty only, Eq. (33)", {1.41e7, 0.0, 0.0}, 0.0},
      {"penalty + damping, Eq. (36)", {1.46e6, 5.45, 0.0}, a},
      {"penalty + damping + friction", {1.46e6, 5.45, 0.3, 1e-3}, a},
      {"friction, statics", {1.46e6, 0.0, 0.3, 0.05}, 0.0},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const auto r = coupling::grain_rod_contact(p, c.law, c.a);
    REQUIRE(r.active);
    // Step small against the gap (1e-4 m) and, with a, against v_reg / a.
    const Mat3 fd = fd_stiffness(p, c.law, c.a, c.a > 0.0 ? 1e-12 : 1e-9);
    CHECK((r.stiffness - fd).norm() < 2e-6 * fd.norm());
  }
}

TEST_CASE("grain-rod contact: friction force, moments and dissipation", "[coupling]") {
  const GrainRodPair p = penetrating_pair();
  const GrainRodLaw law{1.46e6, 0.0, 0.3, 1e-6};
  const auto r = coupling::grain_rod_contact(p, law, 0.0);
  const Vec3 n = r.normal;
  const double N = -1.46e6 * r.gap;
  const Vec3 rt = r.force - r.force.dot(n) * n;
  CHECK(rt.norm() == Approx(0.3 * N).epsilon(1e-6));  // |v_t| >> v_reg: full Coulomb force
  // The grain is dragged along the slip of the rod's contact point relative to its own.
  const Vec3 Omega = p.node_radius * p.node_angular_velocity +
                     p.grain_radius * p.grain_angular_velocity;
  Vec3 w = p.node_velocity - p.grain_velocity - Omega.cross(n);
  w -= w.dot(n) * n;
  CHECK(rt.normalized().dot(w.normalized()) == Approx(1.0).epsilon(1e-12));
  CHECK((r.grain_moment - (p.grain_radius * n).cross(rt)).norm() < 1e-12 * rt.norm());
  CHECK(r.dissipated_power == Approx(rt.dot(w)).epsilon(1e-12));
  CHECK(r.dissipated_power > 0.0);
}

TEST_CASE("grain-rod contact: a held damping onset keeps the force continuous in the gap", "[coupling]") {
  GrainRodPair p = penetrating_pair();
  const GrainRodLaw law{1.46e6, 5.45, 0.0};
  using coupling::DampingOnset;
  const auto by_gap = coupling::grain_rod_contact(p, law, 0.0);
  const Vec3 n = by_gap.normal;
  const double vn = (p.node_velocity - p.grain_velocity).dot(n);
  // touching, damping held off: the penalty force alone
  const auto off = coupling::grain_rod_contact(p, law, 0.0, DampingOnset::held_off);
  REQUIRE(off.active);
  CHECK_FALSE(off.damped);
  CHECK((off.force - 1.46e6 * off.gap * n).norm() < 1e-12 * off.force.norm());
  CHECK(off.dissipated_power == 0.0);
  CHECK((coupling::grain_rod_contact(p, law, 0.0, DampingOnset::held_on).force - by_gap.force).norm() == 0.0);
  // 0.1 mm apart, damping held on: the damping force alone, no penalty force, energy or stiffness
  p.node_position = p.grain_position + (0.0125 + 1e-4) * n;
  const auto on = coupling::grain_rod_contact(p, law, 0.0, DampingOnset::held_on);
  REQUIRE(on.active);
  CHECK(on.gap == Approx(1e-4).epsilon(1e-9));
  CHECK((on.force - 5.45 * vn * n).norm() < 1e-12 * std::abs(5.45 * vn));
  CHECK(on.energy == 0.0);
  CHECK(on.dissipated_power == Approx(5.45 * vn * vn).epsilon(1e-12));
  CHECK_FALSE(coupling::grain_rod_contact(p, law, 0.0).active);
  CHECK_FALSE(coupling::grain_rod_contact(p, law, 0.0, DampingOnset::held_off).active);
}
