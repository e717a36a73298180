// RodModel::rigid: the support reactions against hand calculations (one clamp: unique; four
// pinned corners: the least-norm split shares a symmetric load equally), a shaken rod that
// follows its supports' sine to round-off without a factorisation and balances its energy, the
// static analysis, the checkpoint, and the input errors.
#include "giraffe/model.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

constexpr double kD = 0.01, kL = 0.4, kRho = 7850.0, kG = 9.81;
const double kRhoA = kRho * std::numbers::pi * kD * kD / 4.0;

RodDef steel_rod(const char* name, const Vector3d& from, const Vector3d& to, RodModel model = RodModel::rigid) {
  RodDef rod;
  rod.name = name;
  rod.material = 0;
  rod.diameter = kD;
  rod.nodes = straight_nodes(from, to, 8, ElementType::quadratic);
  rod.model = model;
  return rod;
}

ModelDef steel() {
  ModelDef d;
  d.materials.push_back({"steel", 210e9, 0.3, kRho});
  return d;
}

SupportDef pinned(int node) {
  SupportDef s;
  s.node = node;
  s.fix = {true, true, true, false, false, false};
  return s;
}

// A fixed physical force on one node, through the coupling hook (a grain resting there).
class PointForce final : public ExternalContribution {
 public:
  PointForce(int node, const Vector3d& force) : node_(node), force_(force) {}
  void assemble(const TrialState& s, ContributionSink& sink) override {
    if (s.solves(node_)) sink.add_force(node_, -force_);  // internal-like: minus the physical force
  }

 private:
  int node_;
  Vector3d force_;
};

Vector3d force(const SupportReaction& r) { return r.values.head<3>(); }
Vector3d moment(const SupportReaction& r) { return r.values.tail<3>(); }

}  // namespace

TEST_CASE("rigid cantilever: the clamp carries the weight, the grain and the tip load at their lever arms",
          "[giraffe][rigid]") {
  ModelDef d = steel();
  d.rods.push_back(steel_rod("arm", Vector3d::Zero(), Vector3d(kL, 0, 0)));
  d.rods[0].supports.push_back(SupportDef{});  // node 0 clamped
  d.gravity = {0, 0, -kG};
  const double P = 3.0, W = 2.0;  // [N] tip load along y, grain weight at node 5 (x = 5 L / 16)
  d.loads.push_back({0, 16, Vector3d(0, P, 0), Vector3d::Zero(), {}});
  Model m(d);
  PointForce grain(5, Vector3d(0, 0, -W));
  const double x5 = 5.0 * kL / 16.0, weight = kRhoA * kL * kG;
  for (int k = 0; k < 3; ++k) {
    const StepStatus st = m.step(1e-3, &grain);
    REQUIRE(st.converged);
    CHECK(st.iterations == 0);
    CHECK(st.factorizations == 0);
    CHECK(st.rigid_steps == 1);
  }
  for (int n = 0; n < m.node_count(); ++n) CHECK((m.position(n) - d.rods[0].nodes[static_cast<std::size_t>(n)]).norm() == 0.0);
  const SupportReaction& r = m.reactions().at(0);
  // on the rod by the clamp: -(sum of the forces), -(sum of their moments about the clamp)
  CHECK((force(r) - Vector3d(0, -P, weight + W)).norm() < 1e-12 * weight);
  CHECK((moment(r) - Vector3d(0, -(weight * kL / 2.0 + W * x5), -P * kL)).norm() < 1e-12 * weight * kL);
}

TEST_CASE("rigid frame on four pinned corners: the least-norm split shares the weight equally, and "
          "any load is in equilibrium", "[giraffe][rigid]") {
  ModelDef d = steel();
  const Vector3d c[4] = {{0, 0, 0}, {kL, 0, 0}, {kL, kL, 0}, {0, kL, 0}};
  for (int i = 0; i < 4; ++i) {
    d.rods.push_back(steel_rod(("side" + std::to_string(i)).c_str(), c[i], c[(i + 1) % 4]));
    d.rods.back().supports.push_back(pinned(0));
    d.joints.push_back({{{i, 16}, {(i + 1) % 4, 0}}});
  }
  d.gravity = {0, 0, -kG};
  const double weight = 4.0 * kRhoA * kL * kG;
  {
    Model m(d);
    REQUIRE(m.step(1e-3).converged);
    REQUIRE(m.reactions().size() == 4);
    for (const SupportReaction& r : m.reactions()) {
      CHECK((force(r) - Vector3d(0, 0, weight / 4.0)).norm() < 1e-12 * weight);
      CHECK(moment(r).norm() == 0.0);  // pins: no moment
    }
  }
  // an eccentric grain: the reactions balance it, forces and moments (statically indeterminate)
  Model m(d);
  const Vector3d F(0.5, -0.2, -4.0);
  PointForce grain(3, F);  // side0, x = 3 L / 16
  REQUIRE(m.step(1e-3, &grain).converged);
  Vector3d sum_f = Vector3d::Zero(), sum_m = Vector3d::Zero();
  for (std::size_t s = 0; s < 4; ++s) {
    sum_f += force(m.reactions()[s]);
    sum_m += c[s].cross(force(m.reactions()[s]));
  }
  const Vector3d g(0, 0, -weight);
  CHECK((sum_f + F + g).norm() < 1e-12 * weight);
  CHECK((sum_m + Vector3d(3.0 * kL / 16.0, 0, 0).cross(F) + Vector3d(kL / 2, kL / 2, 0).cross(g)).norm() <
        1e-12 * weight * kL);
}

TEST_CASE("shaken rigid rod: follows its supports' sine to round-off, no factorisation, energy balanced",
          "[giraffe][rigid]") {
  ModelDef d = steel();
  d.rods.push_back(steel_rod("bar", Vector3d::Zero(), Vector3d(kL, 0, 0)));
  MotionDef shake;
  shake.amplitude = {0.02, 0, 0.01};
  shake.history.type = HistoryType::sine;
  shake.history.frequency = 5.0;
  SupportDef clamp;
  clamp.motion = shake;
  SupportDef pin = pinned(16);
  pin.motion = shake;
  d.rods[0].supports = {clamp, pin};
  d.rods[0].rayleigh.alpha = 2.0;
  Model m(d);
  StepStatus total;
  const double dt = 1e-3, w = 2.0 * std::numbers::pi * 5.0;
  for (int k = 0; k < 150; ++k) {
    const StepStatus st = m.step(dt);
    REQUIRE(st.converged);
    total.add(st);
  }
  CHECK(total.factorizations == 0);
  CHECK(total.iterations == 0);
  CHECK(total.rigid_steps == 150);
  const double t = m.time(), s = std::sin(w * t);
  const Vector3d amp = shake.amplitude;
  for (int n = 0; n < m.node_count(); ++n) {
    CHECK((m.position(n) - d.rods[0].nodes[static_cast<std::size_t>(n)] - amp * s).norm() < 1e-15);
    CHECK((m.velocity(n) - amp * w * std::cos(w * t)).norm() < 1e-13);
    CHECK((m.acceleration(n) + amp * w * w * s).norm() < 1e-11);
    CHECK(m.angular_velocity(n).norm() == 0.0);
    CHECK((m.triad(n) - m.triad(0)).norm() < 1e-15);
  }
  // the supports supply m (a + alpha v), shared by least norm
  const double mass = kRhoA * kL;
  Vector3d sum = Vector3d::Zero();
  for (const SupportReaction& r : m.reactions()) sum += force(r);
  CHECK((sum - mass * (-amp * w * w * s + 2.0 * amp * w * std::cos(w * t))).norm() < 1e-10 * mass * amp.norm() * w * w);
  // the rigid part's own ledger closes (the supports do what the motion needs)
  const Energies e = m.energies();
  CHECK(e.kinetic == Approx(0.5 * mass * (amp * w * std::cos(w * t)).squaredNorm()).epsilon(1e-12));
  CHECK(e.strain == 0.0);
  CHECK(e.dissipated > 0.0);
  const double initial = 0.5 * mass * (amp * w).squaredNorm();  // v(0) = u'(0)
  CHECK(std::abs(e.kinetic - (initial + e.external_work + e.external_contribution_work - e.dissipated)) < 1e-12 * initial);
  // ... and the Rayleigh dissipation is that of alpha m |v|^2 (trapezoidal)
  CHECK(e.dissipated == Approx(2.0 * mass * (amp * w).squaredNorm() * 0.5 * t * (1.0 + std::sin(2 * w * t) / (2 * w * t))).epsilon(1e-3));
}

TEST_CASE("rigid rod in statics: at its prescribed translation, the clamp carries the load", "[giraffe][rigid]") {
  ModelDef d = steel();
  d.rods.push_back(steel_rod("arm", Vector3d::Zero(), Vector3d(kL, 0, 0)));
  SupportDef clamp;
  clamp.motion = MotionDef{Vector3d(0, 0, 0.01), {}};
  d.rods[0].supports.push_back(clamp);
  d.loads.push_back({0, 16, Vector3d(0, 0, -5.0), Vector3d(1.0, 0, 0), {}});
  d.solver.analysis = Analysis::static_analysis;
  Model m(d);
  REQUIRE(m.solve_static(2).converged);
  CHECK((m.position(16) - Vector3d(kL, 0, 0.01)).norm() < 1e-15);
  const SupportReaction& r = m.reactions().at(0);
  CHECK((force(r) - Vector3d(0, 0, 5.0)).norm() < 1e-12);
  CHECK((moment(r) - Vector3d(-1.0, -5.0 * kL, 0)).norm() < 1e-12);
}

TEST_CASE("rigid rod: a checkpoint continues to the bit, and refuses a case where the rod is not rigid",
          "[giraffe][rigid]") {
  ModelDef d = steel();
  d.rods.push_back(steel_rod("bar", Vector3d::Zero(), Vector3d(kL, 0, 0)));
  SupportDef clamp;
  clamp.motion = MotionDef{Vector3d(0.02, 0, 0), {HistoryType::sine, 0, 0, 0, 5.0, 0.0, {}, {}}};
  d.rods[0].supports.push_back(clamp);
  d.gravity = {0, 0, -kG};
  Model a(d), b(d);
  for (int k = 0; k < 5; ++k) REQUIRE(a.step(1e-3).converged);
  StateArrays saved;
  a.save_state(saved);
  b.restore_state(saved);
  for (int k = 0; k < 5; ++k) {
    REQUIRE(a.step(1e-3).converged);
    REQUIRE(b.step(1e-3).converged);
  }
  CHECK(a.position(16) == b.position(16));
  CHECK(a.reactions()[0].values == b.reactions()[0].values);
  CHECK(a.energies().external_work == b.energies().external_work);
  d.rods[0].model = RodModel::exact;
  Model exact(d);
  CHECK_THROWS_WITH(exact.restore_state(saved), Catch::Contains("was rigid and this case's is not"));
}

TEST_CASE("rigid rod: input errors name the support, weld or key and say why", "[giraffe][rigid]") {
  using Catch::Contains;
  ModelDef base = steel();
  base.rods.push_back(steel_rod("bar", Vector3d::Zero(), Vector3d(kL, 0, 0)));
  SupportDef moving;
  moving.motion = MotionDef{Vector3d(0.02, 0, 0), {HistoryType::sine, 0, 0, 0, 5.0, 0.0, {}, {}}};
  {  // two supports, two motions
    ModelDef d = base;
    d.rods[0].supports = {moving, pinned(16)};
    CHECK_THROWS_WITH(Model(d), Contains("/rods/0/supports/1: prescribes u_x = 0 where support 0 of rod \"bar\" "
                                         "prescribes u_x = 0.02 m x sin(2 pi 5 t)") &&
                                    Contains("must prescribe the same translation"));
  }
  {  // pinned at both ends: free to spin about its axis
    ModelDef d = base;
    d.rods[0].supports = {pinned(0), pinned(16)};
    CHECK_THROWS_WITH(Model(d), Contains("/rods/0/supports: the supports of rigid rod \"bar\" leave a rotation about [1, 0, 0]"));
  }
  {  // welded to an exact rod
    ModelDef d = base;
    d.rods[0].supports = {SupportDef{}};
    d.rods.push_back(steel_rod("post", Vector3d(kL, 0, 0), Vector3d(kL, 0, kL), RodModel::exact));
    d.joints.push_back({{{0, 16}, {1, 0}}});
    CHECK_THROWS_WITH(Model(d), Contains("/joints/0: welds rigid rod \"bar\" to rod \"post\" of model \"exact\""));
  }
  {  // no support; an initial velocity
    ModelDef d = base;
    CHECK_THROWS_WITH(Model(d), Contains("/rods/0/model: a rigid rod follows its supports' motion"));
    d.rods[0].supports = {SupportDef{}};
    d.rods[0].initial_velocity = {1, 0, 0};
    CHECK_THROWS_WITH(Model(d), Contains("/rods/0/initial_velocity"));
  }
  {  // rod-rod contact with a deformable rod within reach
    ModelDef d = base;
    d.rods[0].supports = {SupportDef{}};
    d.rods.push_back(steel_rod("post", Vector3d(kL / 2, -0.1, 0.05), Vector3d(kL / 2, 0.1, 0.05), RodModel::exact));
    d.rods[1].supports = {SupportDef{}};
    d.rod_rod = {true, 1e6, 0.0, true};
    CHECK_THROWS_WITH(Model(d), Contains("/contact/rod_rod: rigid rod \"bar\" can touch rod \"post\""));
  }
}
