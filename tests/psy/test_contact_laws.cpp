// Unit tests of the pair laws, one law at a time against hand-evaluated formulas.
#include <catch2/catch.hpp>
#include <cmath>

#include "body_forces.hpp"  // psy/src: internal
#include "psy/contact_laws.hpp"

using namespace psy;

namespace {
PairProperties steel_pair() {
  PairProperties p;
  p.radius = effective_radius(0.01, 0.02);                // 1/150 m
  p.modulus = effective_modulus(210e9, 0.3, 70e9, 0.25);  // steel-aluminium
  p.shear_modulus = effective_shear_modulus(210e9, 0.3, 70e9, 0.25);
  p.mass = effective_mass(0.1, 0.3);
  p.damping_ratio = 0.2;
  p.friction = 0.3;
  return p;
}
}  // namespace

TEST_CASE("effective pair properties follow Eq. 8, 11 and 12", "[psy][laws]") {
  CHECK(effective_radius(0.01, 0.02) == Approx(0.02 / 3.0).epsilon(1e-14));
  CHECK(effective_mass(0.1, 0.3) == Approx(0.075).epsilon(1e-14));
  // Same material twice: E* = E / (2 (1 - nu^2)).
  CHECK(effective_modulus(1e7, 0.3, 1e7, 0.3) == Approx(1e7 / (2.0 * 0.91)).epsilon(1e-14));
  // Rigid wall (errata): the E_j -> infinity limit of Eq. (8).
  CHECK(rigid_wall_modulus(1e7, 0.3) == Approx(effective_modulus(1e7, 0.3, 1e30, 0.3)).epsilon(1e-12));
  CHECK(rigid_wall_shear_modulus(1e7, 0.3) ==
        Approx(effective_shear_modulus(1e7, 0.3, 1e30, 0.3)).epsilon(1e-12));
}

TEST_CASE("Hertz normal force and the damping of Eq. 10", "[psy][laws]") {
  const PairProperties p = steel_pair();
  ContactKinematics k;
  k.overlap = 1e-5;
  k.overlap_rate = 0.0;
  const double elastic = 4.0 / 3.0 * std::sqrt(p.radius) * p.modulus * std::pow(1e-5, 1.5);
  CHECK(hertz_normal_force(k, p) == Approx(elastic).epsilon(1e-13));
  k.overlap_rate = 0.5;
  const double d = 2.0 * 0.2 * std::sqrt(2.0 * std::sqrt(p.radius) * p.modulus * p.mass) *
                   std::pow(1e-5, 0.25);
  CHECK(hertz_damping(p, 1e-5) == Approx(d).epsilon(1e-13));
  CHECK(hertz_normal_force(k, p) == Approx(elastic + 0.5 * d).epsilon(1e-13));
  // d* is xi times the critical damping of the tangent stiffness 2 sqrt(r*) E* delta^1/2.
  const double k_tan = 2.0 * std::sqrt(p.radius) * p.modulus * std::sqrt(1e-5);
  CHECK(d == Approx(0.2 * 2.0 * std::sqrt(k_tan * p.mass)).epsilon(1e-13));
  // The tensile part is kept while separating fast.
  k.overlap_rate = -1e3;
  CHECK(hertz_normal_force(k, p) < 0.0);
  k.overlap = 0.0;
  CHECK(hertz_normal_force(k, p) == 0.0);
  // Energy is the integral of the elastic force: central difference.
  const double h = 1e-9;
  CHECK((hertz_energy(p, 1e-5 + h) - hertz_energy(p, 1e-5 - h)) / (2 * h) ==
        Approx(elastic).epsilon(1e-6));
}

TEST_CASE("restitution <-> damping ratio relation of the errata", "[psy][laws]") {
  CHECK(damping_ratio_for_restitution(0.5) == Approx(0.1967).margin(5e-5));
  CHECK(damping_ratio_for_restitution(1.0) == 0.0);
}

TEST_CASE("near-field force law, Eq. 5", "[psy][laws]") {
  NearFieldDef nf;
  nf.kappa1 = 2e-6;
  nf.lambda1 = 2.0;
  nf.kappa2 = 1e-12;
  nf.lambda2 = 6.0;
  nf.cutoff = 0.05;
  const double d = 0.02;
  CHECK(near_field_force(d, nf) == Approx(2e-6 / (d * d) - 1e-12 / std::pow(d, 6)).epsilon(1e-13));
  // Balance point of the two parts: (kappa2/kappa1)^(1/(lambda2-lambda1)).
  const double d0 = std::pow(1e-12 / 2e-6, 0.25);
  CHECK(near_field_force(d0, nf) == Approx(0.0).margin(1e-12 * 2e-6 / (d0 * d0)));
  CHECK(near_field_force(0.9 * d0, nf) < 0.0);  // repulsive inside
  CHECK(near_field_force(0.05, nf) == 0.0);      // cut off
  CHECK(near_field_force(0.1, nf) == 0.0);
}

TEST_CASE("gravity and drag, Eq. 2 and 4", "[psy][laws]") {
  CHECK(gravity_force(2.0, Vec3(0, 0, -9.81)).isApprox(Vec3(0, 0, -19.62)));
  CHECK(drag_force(0.005, Vec3(1, 2, 3), Vec3(1, 0, 0)).isApprox(Vec3(0, -0.01, -0.015)));
}

TEST_CASE("sliding velocity: centres (Eq. 15) and contact point", "[psy][laws]") {
  const Vec3 n = Vec3::UnitZ();
  const Vec3 vi(1, 0, 5), vj(0, 0, -5), wi(0, 2, 0), wj(0, 0, 0);
  // Centres: only the tangential parts of the centre velocities.
  CHECK(sliding_velocity(SlidingVelocity::centers, n, vi, wi, 0.1, vj, wj, 0.2)
            .isApprox(Vec3(-1, 0, 0)));
  // Contact point of i moves with v_i + w_i x (r_i n) = (1 + 0.2, 0, 5).
  CHECK(sliding_velocity(SlidingVelocity::contact_point, n, vi, wi, 0.1, vj, wj, 0.2)
            .isApprox(Vec3(-1.2, 0, 0)));
}

TEST_CASE("sliding friction, Eq. 13-14, regularised at zero velocity", "[psy][laws]") {
  ContactKinematics k;
  k.normal = Vec3::UnitZ();
  k.sliding_velocity = Vec3(3, 4, 0);
  k.tangential_mass = 1.0;
  const double dt = 1e-6;
  // Fast sliding: mu |f_n| along the sliding direction of the partner.
  CHECK(sliding_friction(k, 10.0, 0.3, dt).isApprox(Vec3(0.6 * 3, 0.6 * 4, 0)));
  CHECK(sliding_friction(k, -10.0, 0.3, dt).isApprox(Vec3(1.8, 2.4, 0)));  // |f_con|
  // Slow sliding: capped at m_t |v| / (2 dt), so no reversal within a step.
  k.sliding_velocity = Vec3(1e-7, 0, 0);
  CHECK(sliding_friction(k, 10.0, 0.3, dt).isApprox(Vec3(0.05, 0, 0)));
  k.sliding_velocity = Vec3::Zero();
  const Vec3 f = sliding_friction(k, 10.0, 0.3, dt);
  CHECK(f.allFinite());
  CHECK(f.norm() == 0.0);
}

TEST_CASE("stick-slip tangential law: spring, cap, history rotation", "[psy][laws]") {
  PairProperties p = steel_pair();
  p.damping_ratio = 0.0;
  ContactKinematics k;
  k.normal = Vec3::UnitZ();
  k.overlap = 1e-6;
  k.sliding_velocity = Vec3(0.01, 0, 0);
  const double dt = 1e-6;
  const double kt = 8.0 * p.shear_modulus * std::sqrt(p.radius * 1e-6);
  // Stick: force = k_t h, h advanced by v dt.
  TangentialResult r = stick_slip_friction(k, 1e6, p, Vec3::Zero(), dt);
  CHECK(r.history.isApprox(Vec3(1e-8, 0, 0)));
  CHECK(r.force.isApprox(kt * Vec3(1e-8, 0, 0)));
  // Slip: capped at mu |f_n| and the spring reset to carry the cap.
  r = stick_slip_friction(k, 1.0, p, Vec3(1e-3, 0, 0), dt);
  CHECK(r.force.norm() == Approx(0.3).epsilon(1e-13));
  CHECK((kt * r.history).isApprox(r.force));
  // History rotated into the new tangent plane with its length kept.
  k.sliding_velocity = Vec3::Zero();
  k.normal = Vec3(0, std::sin(0.1), std::cos(0.1));
  const Vec3 h0(0, 1e-8, 0);
  r = stick_slip_friction(k, 1e6, p, h0, dt);
  CHECK(r.history.dot(k.normal) == Approx(0.0).margin(1e-22));
  CHECK(r.history.norm() == Approx(1e-8).epsilon(1e-13));
}
