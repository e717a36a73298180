// Rod-rod contact (Sect. 3.2): FD check of the pair tangent (interior, tip-clamped, damped),
// two crossing rods pressed together vs a hand calculation, a rod tip sliding over another.
#include "giraffe/model.hpp"
#include "giraffe/rod_contact.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

Vector12d pair_residual(const Vector12d& xv, const Vector12d& xdot, const SegmentTips& tips, double c) {
  std::array<Vector3d, 4> x;
  for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(k)] = xv.segment<3>(3 * k);
  return pair_response(segment_gap(x, 0.3, tips), xdot, 100.0, c, 7.0).r;
}

void check_pair(const Vector12d& xv, const SegmentTips& tips, double c) {
  std::array<Vector3d, 4> x;
  for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(k)] = xv.segment<3>(3 * k);
  Vector12d xdot;
  for (int i = 0; i < 12; ++i) xdot[i] = 0.1 * std::sin(1.0 + i);
  const SegmentGap g = segment_gap(x, 0.3, tips);
  REQUIRE(g.valid);
  const PairResponse p = pair_response(g, xdot, 100.0, c, 7.0);
  REQUIRE(p.active);
  Matrix12d kfd;
  const double h = 1e-7;
  for (int j = 0; j < 12; ++j) {
    Vector12d a = xv, b = xv, va = xdot, vb = xdot;
    a[j] += h;
    b[j] -= h;
    va[j] += 7.0 * h;  // v = c_v x + const
    vb[j] -= 7.0 * h;
    kfd.col(j) = (pair_residual(a, va, tips, c) - pair_residual(b, vb, tips, c)) / (2 * h);
  }
  CHECK((p.k - kfd).norm() / p.k.norm() < 1e-6);
}

// Straight rod of 8 quadratic elements with EI, EA = GA = 1e4 EI and a contact radius.
RodDef beam(const Vector3d& from, const Vector3d& to, double ei, double radius) {
  RodDef r;
  r.nodes = straight_nodes(from, to, 8, ElementType::quadratic);
  SectionDef s;
  s.EI1 = s.EI2 = s.GJ = ei;
  s.EA = s.GA1 = s.GA2 = 1e4 * ei;
  s.rhoA = 1.0;
  s.rhoI1 = s.rhoI2 = 1e-3;
  s.radius = radius;
  r.section = s;
  return r;
}

}  // namespace

TEST_CASE("rod-rod contact tangent matches finite differences", "[giraffe][tangent][contact]") {
  Vector12d x;
  SECTION("interior crossing, with damping") {
    x << -1, 0.1, 0, 1, -0.1, 0.05, 0.2, -1, 0.25, -0.1, 1, 0.2;
    check_pair(x, {}, 3.0);
  }
  SECTION("tip of segment 1 beyond segment 2 (Remark 1)") {
    x << 0, 0, 1.5, 0.05, 0.02, 0.2, -1, 0, 0, 1, 0.1, 0;
    check_pair(x, {false, true, false, false}, 0.0);
  }
  SECTION("near-parallel segments") {
    x << -1, 0, 0.2, 1, 0, 0.2, -1, 0, 0, 1, 0, 0;
    check_pair(x, {}, 0.0);
  }
}

TEST_CASE("two crossing rods pressed together: contact force vs hand calculation", "[giraffe][contact]") {
  // Cantilever A (x axis, EI = 1, L = 1) under an upward tip force F; rod B (along y, fixed) touches A
  // at x = a = 0.5. Propped cantilever with a penalty spring: R = F a^2 (3L - a) / (6 EI) / (1/eps + a^3/(3 EI)).
  const double ei = 1.0, eps = 1e4, f = 0.05, a = 0.5, r = 0.01;
  ModelDef d;
  d.rods.push_back(beam(Vector3d::Zero(), Vector3d(1, 0, 0), ei, r));
  d.rods[0].supports.push_back(SupportDef{});
  d.rods.push_back(beam(Vector3d(a, -0.5, 2 * r), Vector3d(a, 0.5, 2 * r), ei, r));
  SupportDef all;
  all.node = kAllNodes;
  d.rods[1].supports.push_back(all);
  d.loads.push_back({0, 16, Vector3d(0, 0, f), Vector3d::Zero(), {}});
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const StepStatus st = m.solve_static(4);
  INFO(st.message);
  REQUIRE(st.converged);
  double reaction = 0.0;  // contact force carried by B = sum of its support z-reactions
  for (const SupportReaction& s : m.reactions())
    if (s.rod == 1) reaction += s.values[2];
  const double shear = 1.0 / (1e4 * ei);  // Timoshenko shear compliance per length (small)
  const double wf = f * a * a * (3 - a) / (6 * ei) + f * a * shear;
  const double wr = a * a * a / (3 * ei) + a * shear;
  const double expected = wf / (1.0 / eps + wr);
  CHECK(-reaction == Approx(expected).epsilon(0.01));  // A pushes B up: the supports pull B down
  CHECK(m.energies().contact > 0.0);
}

TEST_CASE("a rod tip slides over another rod (Remark 1)", "[giraffe][contact]") {
  // Rod A hangs vertically (EA = 1e4 * 0.1), its tip pressed by delta onto the fixed horizontal rod B;
  // A's clamp is moved 0.5 along B: the frictionless tip slides with a constant axial force
  // F = delta / (1/eps + L/EA).
  const double r = 0.01, delta = 0.002, eps = 1e3;
  ModelDef d;
  d.rods.push_back(beam(Vector3d(0, 0, 1.0 + 2 * r - delta), Vector3d(0, 0, 2 * r - delta), 0.1, r));
  SupportDef clamp;
  clamp.motion = MotionDef{Vector3d(0.5, 0, 0), {}};
  d.rods[0].supports.push_back(clamp);
  d.rods.push_back(beam(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.1, r));
  SupportDef all;
  all.node = kAllNodes;
  d.rods[1].supports.push_back(all);
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const double expected = delta / (1.0 / eps + 1.0 / 1e3);
  const StepStatus st = m.solve_static(5);
  INFO(st.message);
  REQUIRE(st.converged);
  double fz = 0.0;
  for (const SupportReaction& s : m.reactions())
    if (s.rod == 1) fz += s.values[2];
  CHECK(m.position(16).x() == Approx(0.5).margin(1e-6));
  CHECK(fz == Approx(expected).epsilon(0.01));
}

TEST_CASE("self-contact (Remark 2): a rod rolled into a tight helix does not pass through itself",
          "[giraffe][contact][self]") {
  // A clamped rod (L = 1, EI = GJ = 1, d = 0.01) under a fixed-axis tip moment m: with n = 0 the
  // internal moment is m everywhere and the tangent precesses about m at |m| / EI, a helix of axis
  // m. |m| = 1.25 (2 pi EI / L) gives 1.25 turns; tilting m by psi from the plane normal gives the
  // pitch (2 pi EI / |m|) sin psi = d / 2, so the last quarter turn would sink half a diameter into
  // the first one. Self-contact must hold it out to within 1 % of d, and since the contact forces
  // are internal the clamp reaction must balance the applied moment alone.
  const double r = 0.005, d = 2 * r, turns = 1.25, psi = std::asin(0.5 * d * turns);
  const Vector3d m = turns * 2 * std::numbers::pi * Vector3d(std::sin(psi), 0, std::cos(psi));
  auto solve = [&](bool self_contact, double& min_gap, double& contact_force, Eigen::Matrix<double, 6, 1>& reaction) {
    ModelDef def;
    RodDef rod = beam(Vector3d::Zero(), Vector3d(1, 0, 0), 1.0, r);
    rod.nodes = straight_nodes(Vector3d::Zero(), Vector3d(1, 0, 0), 40, ElementType::quadratic);
    rod.supports.push_back(SupportDef{});
    def.rods.push_back(rod);
    def.loads.push_back({0, 80, Vector3d::Zero(), m, {}});
    def.rod_rod = {true, 1e5, 0.0, self_contact};
    Model model(def);
    const StepStatus st = model.solve_static(25);
    INFO(st.message);
    REQUIRE(st.converged);
    min_gap = 1.0;
    contact_force = 0.0;
    for (int i = 0; i < model.element_count(); ++i)
      for (int j = i + 2; j < model.element_count(); ++j) {
        const auto& a = model.element_nodes(i);
        const auto& b = model.element_nodes(j);
        const SegmentTips tips{i == 0, false, false, j == model.element_count() - 1};
        const SegmentGap g = segment_gap({model.position(a.front()), model.position(a.back()), model.position(b.front()),
                                          model.position(b.back())},
                                         2 * r, tips);
        if (!g.valid) continue;
        min_gap = std::min(min_gap, g.gap);
        if (g.gap < 0.0) contact_force -= 1e5 * g.gap;
      }
    reaction = model.reactions().front().values;
    if (self_contact) CHECK(model.energies().contact > 0.0);
  };
  double gap_free = 0.0, force_free = 0.0, gap = 0.0, force = 0.0;
  Eigen::Matrix<double, 6, 1> reaction;
  solve(false, gap_free, force_free, reaction);
  INFO("without self-contact: min gap " << gap_free / d << " d");
  CHECK(gap_free < -0.4 * d);  // the set-up really passes through itself
  solve(true, gap, force, reaction);
  INFO("with self-contact: min gap " << gap / d << " d, total normal contact force " << force << " N, reaction "
                                     << reaction.transpose());
  CHECK(gap >= -0.01 * d);
  CHECK(force > 0.0);
  // balance: the clamp (at the origin) carries no force and exactly -m
  CHECK(reaction.head<3>().norm() <= 1e-6 * force);
  CHECK((reaction.tail<3>() + m).norm() <= 1e-6 * m.norm());
}
