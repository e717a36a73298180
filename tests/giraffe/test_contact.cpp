// Rod-rod contact (Sect. 3.2): FD check of the pair tangent (interior, tip-clamped, damped),
// two crossing rods pressed together vs a hand calculation, a rod tip sliding over another.
#include "giraffe/model.hpp"
#include "giraffe/rod_contact.hpp"

#include <catch2/catch.hpp>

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
