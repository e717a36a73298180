// Line contact of nearly parallel rod elements (line_contact.hpp): exact derivatives (finite
// differences), continuity as the angle goes to zero, the penalty share of a uniform gap, the
// regression of paper example 6.2 (coplanar parallel elements) and energy conservation of two
// parallel cantilevers colliding without damping.
#include "line_contact.hpp"
#include "giraffe/model.hpp"
#include "central_difference.hpp"
#include "section_beam.hpp"

#include <Eigen/Geometry>

#include <catch2/catch.hpp>

#include <cmath>
#include <utility>

using namespace giraffe;
using Eigen::Vector3d;
using test::points;

namespace {

Vector12d stack(const std::array<Vector3d, 4>& x) {
  Vector12d v;
  for (int k = 0; k < 4; ++k) v.segment<3>(3 * k) = x[static_cast<std::size_t>(k)];
  return v;
}

// Central-difference gradient and Hessian of a scalar function of x, compared with the analytic ones.
template <class F, class G>
void check_scalar(const Vector12d& xv, F value, G analytic, double tol) {
  const Scalar12 s = analytic(xv);
  const double h = 1e-6;
  const Vector12d dfd = test::central_gradient(xv, value, h);
  const Matrix12d hfd = test::central_jacobian<12>(xv, [&](const Vector12d& x) { return Vector12d(analytic(x).d); }, h);
  INFO("value " << s.v << " |d| " << s.d.norm() << " |h| " << s.h.norm());
  CHECK((s.d - dfd).norm() <= tol * std::max(1.0, s.d.norm()));
  CHECK((s.h - hfd).norm() <= tol * std::max(1.0, s.h.norm()));
  CHECK((s.h - s.h.transpose()).norm() <= 1e-12 * std::max(1.0, s.h.norm()));
}

PairResponse response(const Vector12d& xv, const Vector12d& xdot, double c) {
  return rod_pair_contact(points(xv), 0.3, {}, nullptr, nullptr, xdot, 100.0, c, 7.0);
}

// Residual = exact gradient of the energy (undamped) and tangent = derivative of the residual.
void check_pair(const Vector12d& xv, double c) {
  const Vector12d xdot = test::pair_velocity();
  const PairResponse p = response(xv, xdot, c);
  REQUIRE(p.active);
  const double h = 1e-7;
  // v = c_v x + const along the difference (c_v = 7)
  const Matrix12d kfd = test::central_jacobian<12>(
      xv, [&](const Vector12d& x) { return Vector12d(response(x, xdot + 7.0 * (x - xv), c).r); }, h);
  const Vector12d rfd = test::central_gradient(xv, [&](const Vector12d& x) { return response(x, xdot, 0.0).energy; }, h);
  INFO("energy " << p.energy << " |r| " << p.r.norm());
  CHECK((p.k - kfd).norm() / p.k.norm() < 1e-6);
  CHECK((response(xv, xdot, 0.0).r - rfd).norm() / rfd.norm() < 1e-6);
}

// Segment 1 of length 2 along x at height z0, turned by theta about the y axis through its
// midpoint (shifted by s along x); segment 2 of length 2 along x at z = 0.
Vector12d tilted(double theta, double z0, double s) {
  const Vector3d e(std::cos(theta), 0, std::sin(theta)), c(s, 0, z0);
  return stack({c - e, c + e, Vector3d(-1, 0, 0), Vector3d(1, 0, 0)});
}

// Straight rod of `elements` quadratic elements with EI and a contact radius (section_beam.hpp).
RodDef beam(const Vector3d& from, const Vector3d& to, int elements, double ei, double radius) {
  return test::section_beam(from, to, elements, ei, radius, 1e-4);
}

}  // namespace

TEST_CASE("line contact: blend weight, projection and share have exact derivatives", "[giraffe][tangent][contact]") {
  SECTION("blend weight inside the blend band") {
    const Vector12d x = tilted(0.15, 0.2, 0.1) + 0.01 * Vector12d::LinSpaced(12, -1, 1);
    const double w = line_weight(points(x)).v;
    REQUIRE(w > 0.05);
    REQUIRE(w < 0.95);
    check_scalar(x, [](const Vector12d& v) { return line_weight(points(v)).v; },
                 [](const Vector12d& v) { return line_weight(points(v)); }, 1e-6);
  }
  SECTION("weight 1 below kLineAngle, 0 above kPointAngle") {
    CHECK(line_weight(points(tilted(0.0, 0.2, 0.0))).v == 1.0);
    CHECK(line_weight(points(tilted(0.99 * kLineAngle, 0.2, 0.0))).v == 1.0);
    CHECK(line_weight(points(tilted(1.01 * kPointAngle, 0.2, 0.0))).v == 0.0);
  }
  SECTION("projection coordinate of a point of segment 1 on the line of segment 2") {
    const Vector12d x = tilted(0.3, 0.2, 0.4) + 0.02 * Vector12d::LinSpaced(12, 1, -1);
    for (double xi : {-0.8, 0.1, 0.7})
      check_scalar(x, [xi](const Vector12d& v) { return point_line_gap(points(v), xi, 10.0).zeta.v; },
                   [xi](const Vector12d& v) { return point_line_gap(points(v), xi, 10.0).zeta; }, 1e-6);
  }
  SECTION("element share: partition of unity across an element end") {
    double d1, d2, e1, e2;
    for (double e : {0.0, 0.05, 0.2, 0.249, 0.3}) {
      const double sum = element_share(1.0 + e, d1, d2) + element_share(1.0 - e, e1, e2);
      CHECK(sum == Approx(1.0).margin(1e-15));
      CHECK(d1 == Approx(e1).margin(1e-12));  // the two ramps have the same slope (sum stays 1)
    }
    CHECK(element_share(0.75, d1, d2) == 1.0);
    CHECK(element_share(-1.25, d1, d2) == 0.0);
  }
}

TEST_CASE("line contact: pair force is the exact gradient of its energy, tangent matches finite differences",
          "[giraffe][tangent][contact]") {
  SECTION("parallel, overlapping by half, with damping") { check_pair(tilted(0.0, 0.2, 0.5), 3.0); }
  SECTION("small angle, points near the end of segment 2 inside the share ramp") {
    check_pair(tilted(0.03, 0.22, 0.3), 0.0);
  }
  SECTION("in the blend band (line and point contact both present), with damping") {
    check_pair(tilted(0.15, 0.2, 0.0) + 0.01 * Vector12d::LinSpaced(12, -1, 1), 2.0);
  }
  SECTION("out-of-plane offset, small angle") {
    Vector12d x = tilted(0.05, 0.1, 0.2);
    x[1] += 0.12;
    x[4] += 0.15;
    check_pair(x, 0.0);
  }
}

TEST_CASE("nearly parallel pair: gap, force and moment are continuous as the angle goes to zero", "[giraffe][contact]") {
  // Before: the single closest point of Eq. 20 jumps from the middle (parallel) to an end of the
  // segments for any angle, so the moment of the contact force jumps by eps |g| L / 2.
  const Vector12d xdot = Vector12d::Zero();
  const PairResponse p0 = response(tilted(0.0, 0.25, 0.0), xdot, 0.0);
  REQUIRE(p0.active);
  // moment about the origin of the forces on segment 1
  const auto moment = [](const Vector12d& x, const PairResponse& p) {
    return Vector3d(x.segment<3>(0).cross(p.r.segment<3>(0)) + x.segment<3>(3).cross(p.r.segment<3>(3)));
  };
  const double f0 = (p0.r.segment<3>(0) + p0.r.segment<3>(3)).norm();
  // a uniform gap g = -0.05 over the pair: Gauss shares inside |zeta| <= 1 - b carry the full
  // penalty, the outer two lie in the ramps (the neighbours of segment 2 would take the rest)
  CHECK(f0 > 0.8 * 100.0 * 0.05);
  CHECK(f0 < 100.0 * 0.05);
  CHECK(moment(tilted(0.0, 0.25, 0.0), p0).norm() < 1e-12);
  for (double theta : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    const Vector12d x = tilted(theta, 0.25, 0.0);
    const PairResponse p = response(x, xdot, 0.0);
    const double f = (p.r.segment<3>(0) + p.r.segment<3>(3)).norm();
    const double m = moment(x, p).norm();
    INFO("theta " << theta << ": force " << f << " (parallel " << f0 << "), moment " << m);
    // the gaps at the Gauss points change by at most theta, so force and moment by O(eps theta)
    CHECK(std::abs(f - f0) <= 100.0 * theta);
    CHECK(m <= 100.0 * 0.6 * theta);
    CHECK(std::abs(p.energy - p0.energy) <= 100.0 * 0.05 * theta);
  }
}

TEST_CASE("paper 6.2 regression: coplanar parallel elements at a shared node", "[giraffe][contact]") {
  // State met in example 6.2 (rods g1_0 / g1_1, step 647), all in the plane x = -0.02: element A1
  // of rod 6 (upper end = node N) crosses element B of rod 7 at 0.109 rad, its successor A2 is
  // parallel to B to 1e-8 rad. Before, the pair (A1, B) reported a node contact at N while (A2, B)
  // took the parallel branch with an emulated point at the middle of A2; Newton alternated between
  // the two (force residual 2e3 N at every step size). Now (A2, B) is a line contact and (A1, B)
  // mostly one too (weight of its point contact 1 - w = 0.003); with the node rule of that point
  // contact fixed, as in a Newton solve, force and moment are continuous in the nodes.
  const Vector3d a0(-0.02, -1.856094893193e-02, 6.674224659284e-03), n(-0.02, -2.074997867979e-02, 7.875792193597e-03),
      a2(-0.02, -2.279883335560e-02, 9.311529557957e-03), b0(-0.02, -2.263104309074e-02, 4.109844743909e-03),
      b1(-0.02, -2.471697339202e-02, 5.571562917971e-03);
  const Vector3d a3(-0.02, -2.470110809011e-02, 1.093726587926e-02), b2(-0.02, -2.679425522296e-02, 7.025276029916e-03);
  const double rsum = 0.005, eps = 1.46e6;
  // total force on rod 6 of both pairs, and its moment about the node N; ownership: node-rule
  // decisions of the two pairs (null: the rule decides)
  const auto total = [&](const Vector3d& node, const Vector3d& far, Vector3d& moment, signed char* ownership) {
    Vector3d f = Vector3d::Zero();
    moment.setZero();
    const std::array<std::array<Vector3d, 4>, 2> pairs{{{a0, node, b0, b1}, {node, far, b0, b1}}};
    const std::array<Vector3d, 2> next1{far, a3};
    for (std::size_t k = 0; k < 2; ++k) {
      const PairResponse p = rod_pair_contact(pairs[k], rsum, {}, &next1[k], &b2, Vector12d::Zero(), eps, 0.0, 0.0,
                                              ownership == nullptr ? nullptr : ownership + k);
      for (std::size_t j = 0; j < 2; ++j) {
        const Vector3d fj = p.r.segment<3>(static_cast<Eigen::Index>(3 * j));
        f += fj;
        moment += (pairs[k][j] - n).cross(fj);
      }
    }
    return f;
  };
  CHECK(line_weight({a0, n, b0, b1}).v > 0.99);
  CHECK(line_weight({n, a2, b0, b1}).v == 1.0);
  std::array<signed char, 2> owner{-1, -1};
  Vector3d m0;
  const Vector3d f0 = total(n, a2, m0, owner.data());
  INFO("force " << f0.transpose() << " N, moment " << m0.transpose() << " N m");
  CHECK(f0.norm() > 500.0);  // penetration 0.84 mm: a real contact
  const double h = 1e-9;
  using Shift = std::pair<Vector3d, Vector3d>;  // of N and of the far end of A2
  for (const auto& [dn, da] : {Shift{Vector3d(0, h, -h), Vector3d::Zero()}, Shift{Vector3d::Zero(), Vector3d(0, h, h)},
                               Shift{Vector3d::Zero(), Vector3d(0, -h, 0)}}) {
    Vector3d m1, m2;
    const Vector3d f1 = total(n + dn, a2 + da, m1, owner.data());
    const Vector3d f2 = total(n + dn, a2 + da, m2, nullptr);
    INFO("perturbed: force " << f1.transpose() << ", moment " << m1.transpose() << "; rule re-decided: force "
                             << f2.transpose());
    CHECK((f1 - f0).norm() <= 10.0 * eps * h);  // continuous: ~ stiffness x perturbation
    CHECK((m1 - m0).norm() <= 10.0 * eps * h * 5e-3);
    CHECK((f2 - f0).norm() <= 5e-3 * f0.norm());  // a flip of the rule moves the small point share only
  }
}

TEST_CASE("two parallel rods pressed together: line contact carries the penalty of a uniform gap",
          "[giraffe][contact]") {
  // Stiff rod A (8 elements of 0.125) parallel to the fixed rod B (12 elements, longer at both
  // ends), A's end nodes moved by delta towards B: A stays straight, the penetration p = delta -
  // gap0 is uniform, each element of A carries eps p: total N_A eps p.
  const double r = 0.01, eps = 1e2, gap0 = 0.001, delta = 0.003;
  ModelDef d;
  d.rods.push_back(beam(Vector3d(0, 0, 2 * r + gap0), Vector3d(1, 0, 2 * r + gap0), 8, 1e4, r));
  SupportDef lo, hi;
  lo.motion = MotionDef{Vector3d(0, 0, -delta), {}};
  hi.node = 16;
  hi.motion = lo.motion;
  d.rods[0].supports.push_back(lo);
  d.rods[0].supports.push_back(hi);
  d.rods.push_back(beam(Vector3d(-0.25, 0, 0), Vector3d(1.25, 0, 0), 12, 1e3, r));
  d.rods[1].supports.push_back(test::all_nodes_held());
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const StepStatus st = m.solve_static(4);
  INFO(st.message);
  REQUIRE(st.converged);
  const double fz = test::reaction_sum(m, 1, 2);
  const double bow = std::abs(m.position(8).z() - (2 * r + gap0 - delta));
  INFO("B carries " << fz << " N, A bows by " << bow);
  CHECK(bow < 1e-3 * (delta - gap0));
  CHECK(fz == Approx(8 * eps * (delta - gap0)).epsilon(2e-3));
  CHECK(m.energies().contact == Approx(8 * 0.5 * eps * (delta - gap0) * (delta - gap0)).epsilon(5e-3));
}

TEST_CASE("two parallel cantilevers collide in line contact: converges, energy conserved without damping",
          "[giraffe][contact][dynamics]") {
  // Two parallel cantilevers (L = 1, EI = 1, rhoA = 1) 2r + 2 mm apart; A swings into B with
  // v(s) = 0.5 s^2 and bounces off. Trapezoidal Newmark, no damping: T + W + contact conserved.
  const double r = 0.01, eps = 1e3, gap0 = 0.002;
  ModelDef d;
  d.rods.push_back(beam(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 10, 1.0, r));
  d.rods.push_back(beam(Vector3d(2 * r + gap0, 0, 0), Vector3d(2 * r + gap0, 0, 1), 10, 1.0, r));
  d.rods[0].supports.push_back(SupportDef{});
  d.rods[1].supports.push_back(SupportDef{});
  d.rod_rod = {true, eps, 0.0, true};
  // largest |E - E0| / E0 over t in [0, 1] s with step h; peak contact energy / E0; B tip travel
  const auto run = [&](double h, double& peak_contact, double& b_tip) {
    Model m(d);
    for (int i = 0; i <= 20; ++i) {
      const double s = m.position(i).z();
      m.set_velocity(i, Vector3d(0.5 * s * s, 0, 0), Vector3d::Zero());
    }
    const double e0 = m.energies().kinetic;
    double worst = 0.0;
    int cuts = 0;
    peak_contact = b_tip = 0.0;
    const int steps = static_cast<int>(std::lround(1.0 / h));
    for (int k = 0; k < steps; ++k) {
      const StepStatus st = m.step(h);
      INFO("step " << k << ": " << st.message);
      REQUIRE(st.converged);
      cuts += st.cuts;
      const Energies e = m.energies();
      worst = std::max(worst, std::abs(e.kinetic + e.strain + e.contact - e0) / e0);
      peak_contact = std::max(peak_contact, e.contact / e0);
      b_tip = std::max(b_tip, m.position(41).x() - (2 * r + gap0));
    }
    CHECK(cuts == 0);
    return worst;
  };
  double peak = 0.0, tip = 0.0, peak2 = 0.0, tip2 = 0.0;
  const double coarse = run(0.002, peak, tip), fine = run(0.001, peak2, tip2);
  INFO("max |E - E0| / E0 = " << coarse << " (h = 2 ms), " << fine << " (h = 1 ms); peak contact energy " << peak
                              << " E0, B tip travel " << tip);
  CHECK(peak > 0.05);  // a real collision: a good part of the energy passes through the penalty
  CHECK(tip > 0.01);   // and B is pushed
  CHECK(coarse < 1e-2);
  CHECK(fine < 0.3 * coarse);  // second order in h: the error is time integration, the force conservative
}
