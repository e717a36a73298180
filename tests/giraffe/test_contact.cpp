// Rod-rod contact (Sect. 3.2): FD check of the pair tangent (interior, tip-clamped, damped),
// two crossing rods pressed together vs a hand calculation, a rod tip sliding over another.
#include "giraffe/model.hpp"
#include "central_difference.hpp"
#include "rod_contact.hpp"
#include "section_beam.hpp"

#include <Eigen/Geometry>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

Vector12d pair_residual(const Vector12d& xv, const Vector12d& xdot, const SegmentTips& tips, double c) {
  return pair_response(segment_gap(test::points(xv), 0.3, tips), xdot, 100.0, c, 7.0).r;
}

// FD check of the pair tangent, with v = c_v x + const along the difference (c_v = 7).
void check_pair(const Vector12d& xv, const SegmentTips& tips, double c) {
  const Vector12d xdot = test::pair_velocity();
  const SegmentGap g = segment_gap(test::points(xv), 0.3, tips);
  REQUIRE(g.valid);
  const PairResponse p = pair_response(g, xdot, 100.0, c, 7.0);
  REQUIRE(p.active);
  const Matrix12d kfd = test::central_jacobian<12>(
      xv, [&](const Vector12d& x) { return pair_residual(x, xdot + 7.0 * (x - xv), tips, c); }, 1e-7);
  CHECK((p.k - kfd).norm() / p.k.norm() < 1e-6);
}

// Straight rod of 8 quadratic elements with EI and a contact radius (section_beam.hpp).
RodDef beam(const Vector3d& from, const Vector3d& to, double ei, double radius) {
  return test::section_beam(from, to, 8, ei, radius, 1e-3);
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
  SECTION("closest point at the (non-tip) upper end of segment 1: point-to-segment") {
    x << -1, 0, 0, 1, 0, 0, 1.15, -0.8, 0.05, 1.1, 1.0, 0.12;
    check_pair(x, {}, 3.0);
  }
  SECTION("coplanar segments whose lines meet outside them: end-to-end") {
    x << -1, 0, 0, 1, 0, 0, 1.1, 0.1, 0, 2.0, 0.9, 0;
    check_pair(x, {false, false, true, false}, 0.0);
  }
}

TEST_CASE("closed-segment closest points: a node contact is reported once", "[giraffe][contact]") {
  const double rs = 0.3;
  // point above the shared node of two collinear elements: the upper end of the first element
  // (projection at its end, sliding linearisation) and not the lower end of the second
  const std::array<Vector3d, 4> a{Vector3d(-1, 0, 0), Vector3d(0, 0, 0), Vector3d(0, -1, 0.2), Vector3d(0, 1, 0.2)};
  const std::array<Vector3d, 4> b{Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, -1, 0.2), Vector3d(0, 1, 0.2)};
  const Vector3d next_a(1, 0, 0);
  const SegmentGap ga = segment_gap(a, rs, {}, &next_a, nullptr);
  const SegmentGap gb = segment_gap(b, rs, {}, nullptr, nullptr);
  CHECK(ga.valid + gb.valid == 1);
  CHECK(ga.valid);
  CHECK(ga.gap == Approx(0.2 - rs));
  // upper end of segment 1 where the following element comes closer: left to that element
  const std::array<Vector3d, 4> c{Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(1.15, -0.8, 0.05), Vector3d(1.1, 1.0, 0.12)};
  const Vector3d on(2, 0, 0), away(1.5, 0, -1);
  CHECK_FALSE(segment_gap(c, rs, {}, &on, nullptr).valid);
  CHECK(segment_gap(c, rs, {}, &away, nullptr).valid);
  // the same at a kink seen from the other side: node contact at a local minimum
  CHECK(segment_gap(c, rs, {}, nullptr, nullptr).valid);
}

TEST_CASE("two crossing rods pressed together: contact force vs hand calculation", "[giraffe][contact]") {
  // Cantilever A (x axis, EI = 1, L = 1) under an upward tip force F; rod B (along y, fixed) touches A
  // at x = a = 0.5. Propped cantilever with a penalty spring: R = F a^2 (3L - a) / (6 EI) / (1/eps + a^3/(3 EI)).
  const double ei = 1.0, eps = 1e4, f = 0.05, a = 0.5, r = 0.01;
  ModelDef d;
  d.rods.push_back(beam(Vector3d::Zero(), Vector3d(1, 0, 0), ei, r));
  d.rods[0].supports.push_back(SupportDef{});
  d.rods.push_back(beam(Vector3d(a, -0.5, 2 * r), Vector3d(a, 0.5, 2 * r), ei, r));
  d.rods[1].supports.push_back(test::all_nodes_held());
  d.loads.push_back({0, 16, Vector3d(0, 0, f), Vector3d::Zero(), {}});
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const StepStatus st = m.solve_static(4);
  INFO(st.message);
  REQUIRE(st.converged);
  const double reaction = test::reaction_sum(m, 1, 2);  // contact force carried by B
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
  d.rods[1].supports.push_back(test::all_nodes_held());
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const double expected = delta / (1.0 / eps + 1.0 / 1e3);
  const StepStatus st = m.solve_static(5);
  INFO(st.message);
  REQUIRE(st.converged);
  const double fz = test::reaction_sum(m, 1, 2);
  CHECK(m.position(16).x() == Approx(0.5).margin(1e-6));
  CHECK(fz == Approx(expected).epsilon(0.01));
}

// Centre line of a rod that leaves the origin along x, loops back through four quarter circles
// (radius 0.25) while rising to height h, and crosses its first straight leg at x = 0.5 at right
// angles, ending at (0.5, -0.5, h). Quadratic elements of about 0.05 m (mid-nodes included).
std::vector<Vector3d> crossing_loop(double h) {
  struct Piece {
    Vector3d a, b;    // straight piece from a to b, or arc with centre a, b = (start angle, end angle, -)
    bool arc = false;
    int elements = 0;
  };
  const double q = std::numbers::pi / 2;
  const std::vector<Piece> pieces{{Vector3d(0, 0, 0), Vector3d(1, 0, 0), false, 20},
                                  {Vector3d(1, 0.25, 0), Vector3d(-q, 0, 0), true, 8},
                                  {Vector3d(1.25, 0.25, 0), Vector3d(1.25, 0.5, 0), false, 5},
                                  {Vector3d(1, 0.5, 0), Vector3d(0, q, 0), true, 8},
                                  {Vector3d(1, 0.75, 0), Vector3d(0.75, 0.75, 0), false, 5},
                                  {Vector3d(0.75, 0.5, 0), Vector3d(q, 2 * q, 0), true, 8},
                                  {Vector3d(0.5, 0.5, 0), Vector3d(0.5, -0.5, 0), false, 20}};
  const double rise = 3 * (0.25 * q) + 2 * 0.25;  // arc length of pieces 2-6, over which z goes 0 -> h
  std::vector<Vector3d> nodes{Vector3d::Zero()};
  double s = 0.0;  // arc length from the start of piece 2
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const Piece& c = pieces[p];
    const int n = 2 * c.elements;
    const double len = c.arc ? 0.25 * q : (c.b - c.a).norm();
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      Vector3d x = c.arc ? Vector3d(c.a.x() + 0.25 * std::cos(c.b.x() + f * (c.b.y() - c.b.x())),
                                    c.a.y() + 0.25 * std::sin(c.b.x() + f * (c.b.y() - c.b.x())), 0)
                         : Vector3d(c.a + f * (c.b - c.a));
      const double sk = p == 0 ? 0.0 : s + f * len;
      x.z() = h * std::min(1.0, sk / rise);
      nodes.push_back(x);
    }
    if (p > 0) s += len;
  }
  return nodes;
}

TEST_CASE("self-contact (Remark 2): a looped rod pressed onto itself does not pass through",
          "[giraffe][contact][self]") {
  // One rod (EI = GJ = 1, d = 0.02, clamped at the origin) whose last leg crosses its first leg
  // 0.002 above contact; a tip force of 20 mN pushes the last leg down. Without self-contact the
  // crossing point sinks 0.48 d into the first leg. With it, the penetration must
  // stay within 1 % of d, and since contact forces are internal, the clamp must carry exactly
  // the tip load: reaction force -F and moment -(x_tip x F) about the clamp.
  const double r = 0.01, d = 2 * r, eps = 1e4;
  const Vector3d f(0, 0, -0.02);
  auto solve = [&](bool self_contact, double& min_gap, double& contact_force, Eigen::Matrix<double, 6, 1>& reaction,
                   Vector3d& tip) {
    ModelDef def;
    RodDef rod = beam(Vector3d::Zero(), Vector3d(1, 0, 0), 1.0, r);
    rod.nodes = crossing_loop(d + 0.002);
    rod.triad_hint = Vector3d(0, 0, 1);
    rod.supports.push_back(SupportDef{});
    def.rods.push_back(rod);
    const int last = static_cast<int>(rod.nodes.size()) - 1;
    def.loads.push_back({0, last, f, Vector3d::Zero(), {}});
    def.rod_rod = {true, eps, 0.0, self_contact};
    Model model(def);
    const StepStatus st = model.solve_static(10);
    INFO(st.message);
    REQUIRE(st.converged);
    min_gap = 1.0;
    contact_force = 0.0;  // sum of the penalty forces eps |g| of the penetrating pairs
    const int ne = model.element_count();
    for (int i = 0; i < ne; ++i)
      for (int j = i + 2; j < ne; ++j) {
        const auto& a = model.element_nodes(i);
        const auto& b = model.element_nodes(j);
        const SegmentTips tips{i == 0, false, false, j == ne - 1};
        const SegmentGap g = segment_gap({model.position(a.front()), model.position(a.back()), model.position(b.front()),
                                          model.position(b.back())},
                                         2 * r, tips);
        if (!g.valid) continue;
        min_gap = std::min(min_gap, g.gap);
        if (g.gap < 0.0) contact_force -= eps * g.gap;
      }
    reaction = model.reactions().front().values;
    tip = model.position(last);
    if (self_contact) CHECK(model.energies().contact > 0.0);
  };
  double gap_free = 0.0, force_free = 0.0, gap = 0.0, force = 0.0;
  Eigen::Matrix<double, 6, 1> reaction;
  Vector3d tip;
  solve(false, gap_free, force_free, reaction, tip);
  INFO("without self-contact: min gap " << gap_free / d << " d");
  CHECK(gap_free < -0.3 * d);  // the set-up really sinks into itself (a gap is >= -d by definition)
  solve(true, gap, force, reaction, tip);
  INFO("with self-contact: min gap " << gap / d << " d, total normal contact force " << force << " N, reaction "
                                     << reaction.transpose());
  CHECK(gap >= -0.01 * d);
  CHECK(force > f.norm());  // the last leg is a lever on the crossing point
  CHECK((reaction.head<3>() + f).norm() <= 1e-6 * f.norm());
  CHECK((reaction.tail<3>() + tip.cross(f)).norm() <= 1e-6 * tip.norm() * f.norm());
}

TEST_CASE("two coplanar cantilevers side by side: pushed together they do not interpenetrate",
          "[giraffe][contact]") {
  // Two vertical rods of 1 m in the x-z plane, 2r + 5 mm apart, clamped at both ends; A is pushed
  // towards B at mid-height and presses on B's side there. The bent rods stay coplanar, so the
  // lines of their elements meet outside the elements: the contact lives on element ends
  // (closed-segment closest points). Before that fix: no contact, 17.8 mm interpenetration.
  const double r = 0.01, eps = 1e4, gap0 = 0.005;
  ModelDef d;
  d.rods.push_back(beam(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.1, r));
  d.rods.push_back(beam(Vector3d(2 * r + gap0, 0, 0), Vector3d(2 * r + gap0, 0, 1), 0.1, r));
  d.rods[0].supports.push_back(SupportDef{});
  d.rods[1].supports.push_back(SupportDef{});
  SupportDef top;
  top.node = 16;
  d.rods[0].supports.push_back(top);  // clamped at both ends: A bends with its largest deflection at mid-height
  d.rods[1].supports.push_back(top);
  d.loads.push_back({0, 8, Vector3d(1.0, 0, 0), Vector3d::Zero(), {}});  // alone: F L^3 / (192 EI) = 52 mm
  d.rod_rod = {true, eps, 0.0, true};
  Model m(d);
  const StepStatus st = m.solve_static(50);  // ~1 mm of travel per increment
  INFO(st.message);
  REQUIRE(st.converged);
  // exact distance of every element chord pair (closed segments, all ends admitted)
  double worst = 1e300;
  const SegmentTips all{true, true, true, true};
  for (int i = 0; i < 16; i += 2)
    for (int j = 17; j < 33; j += 2) {
      const SegmentGap g = segment_gap({m.position(i), m.position(i + 2), m.position(j), m.position(j + 2)}, 2 * r, all);
      if (g.valid) worst = std::min(worst, g.gap);
    }
  INFO("B mid node " << m.position(25).transpose() << ", smallest gap " << worst);
  CHECK(m.position(25).x() > 2 * r + gap0 + 1e-3);  // B is pushed
  CHECK(worst > -0.01 * 2 * r);
}
