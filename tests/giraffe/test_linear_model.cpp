// RodModel::linear against the exact rod: agreement to the linearisation order (the error of a
// small load P grows as P^2), the Timoshenko tip deflection, one factorisation and one solve per
// step, the rigid translation without strain, and the linear_limit notice.
#include "giraffe/model.hpp"
#include "giraffe/rod_model_choice.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// The paper's nylon rod (Sect. 6.1): d = 5 mm, L = 50 mm, E = 1 GPa, nu = 0.45, rho = 1300,
// clamped at z = 0.
constexpr double kE = 1e9, kNu = 0.45, kD = 0.005, kL = 0.05;
const double kEI = kE * std::numbers::pi * std::pow(kD, 4) / 64.0;

ModelDef nylon_rod(RodModel model, int elements = 10) {
  ModelDef d;
  d.materials.push_back({"nylon", kE, kNu, 1300.0});
  RodDef rod;
  rod.name = "post";
  rod.material = 0;
  rod.diameter = kD;
  rod.nodes = straight_nodes(Vector3d::Zero(), Vector3d(0, 0, kL), elements, ElementType::quadratic);
  rod.supports.push_back(SupportDef{});
  rod.model = model;
  d.rods.push_back(rod);
  return d;
}

// Static tip displacement under a tip force P x (P L^2 / EI = load).
Vector3d static_tip(RodModel model, double load, StepStatus* status = nullptr) {
  ModelDef d = nylon_rod(model);
  d.solver.analysis = Analysis::static_analysis;
  const int tip = 20;
  d.loads.push_back({0, tip, Vector3d(load * kEI / (kL * kL), 0, 0), Vector3d::Zero(), {}});
  Model m(d);
  const StepStatus st = m.solve_static(model == RodModel::exact ? 4 : 1);
  REQUIRE(st.converged);
  if (status != nullptr) *status = st;
  return m.position(tip) - Vector3d(0, 0, kL);
}

// Tip x displacement history under a suddenly applied tip force, dt = 2e-5 s, `steps` steps.
std::vector<double> dynamic_tip(RodModel model, double load, int steps, StepStatus& total) {
  ModelDef d = nylon_rod(model, 6);
  d.rods[0].rayleigh = {0.0, 2e-5};
  d.loads.push_back({0, 12, Vector3d(load * kEI / (kL * kL), 0, 0), Vector3d::Zero(), {}});
  Model m(d);
  std::vector<double> x;
  for (int s = 0; s < steps; ++s) {
    const StepStatus st = m.step(2e-5);
    REQUIRE(st.converged);
    total.add(st);
    x.push_back(m.position(12).x());
  }
  return x;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) e = std::max(e, std::abs(a[k] - b[k]));
  return e;
}

}  // namespace

TEST_CASE("linear rod: static tip deflection of Timoshenko theory in one solve", "[giraffe][linear]") {
  const double load = 0.02;
  StepStatus st;
  const Vector3d tip = static_tip(RodModel::linear, load, &st);
  const double p = load * kEI / (kL * kL);
  const double ga = kE / (2.0 * (1.0 + kNu)) * std::numbers::pi * kD * kD / 4.0;
  CHECK(tip.x() == Approx(p * kL * kL * kL / (3.0 * kEI) + p * kL / ga).epsilon(1e-6));
  CHECK(std::abs(tip.z()) < 1e-14);  // no shortening: translations only to first order
  CHECK(st.iterations == 1);
  CHECK(st.factorizations == 1);
}

TEST_CASE("linear rod against exact: the error of a small static load grows as its square", "[giraffe][linear]") {
  // the exact tip shortens by ~ w'^2 L / 2 ~ P^2 (the linear one does not) and deflects less by
  // ~ P^3: |tip_linear - tip_exact| ~ P^2
  double previous = 0.0;
  for (double load : {0.01, 0.02, 0.04}) {
    const Vector3d lin = static_tip(RodModel::linear, load), ex = static_tip(RodModel::exact, load);
    const double error = (lin - ex).norm();
    INFO("P L^2/EI = " << load << ": |linear - exact| = " << error << " of " << ex.norm());
    CHECK(error < 0.5 * load * ex.norm());  // relative error ~ 3/8 of P L^2 / EI
    if (previous > 0.0) CHECK(error / previous == Approx(4.0).epsilon(0.03));
    previous = error;
  }
}

TEST_CASE("linear rod in dynamics: one factorisation for the run, one solve per step, error ~ P^2", "[giraffe][linear]") {
  const int steps = 150;
  double previous = 0.0;
  for (double load : {0.02, 0.04}) {
    StepStatus lin_st, ex_st;
    const std::vector<double> lin = dynamic_tip(RodModel::linear, load, steps, lin_st);
    const std::vector<double> ex = dynamic_tip(RodModel::exact, load, steps, ex_st);
    double amplitude = 0.0;
    for (double v : ex) amplitude = std::max(amplitude, std::abs(v));
    // the deflection is odd in P: its relative error is even, ~ P^2
    const double error = max_abs_difference(lin, ex) / amplitude;
    INFO("P L^2/EI = " << load << ": max |linear - exact| = " << error << " of the amplitude " << amplitude);
    CHECK(error < 0.1 * load);
    if (previous > 0.0) CHECK(error / previous == Approx(4.0).epsilon(0.1));
    previous = error;
    CHECK(lin_st.factorizations == 1);
    CHECK(lin_st.iterations == steps);
    CHECK(ex_st.iterations > steps);
  }
}

TEST_CASE("linear rod: a rigid translation costs no strain", "[giraffe][linear]") {
  // a free rod moving at a uniform velocity: translations are in K0's null space
  ModelDef d = nylon_rod(RodModel::linear, 4);
  d.rods[0].supports.clear();
  d.rods[0].initial_velocity = Vector3d(0.3, -0.2, 0.1);
  Model m(d);
  for (int s = 0; s < 40; ++s) REQUIRE(m.step(1e-4).converged);
  for (int n = 0; n < m.node_count(); ++n)
    CHECK((m.position(n) - d.rods[0].nodes[static_cast<std::size_t>(n)] - 40 * 1e-4 * d.rods[0].initial_velocity).norm() < 1e-14);
  INFO("strain energy " << m.energies().strain << " J");
  CHECK(std::abs(m.energies().strain) < 1e-10 * m.energies().kinetic);  // round-off of K0 d
}

TEST_CASE("linear rod shaken by its support as the sieve screen: the exact rod's motion", "[giraffe][linear]") {
  // a cantilever along y whose clamp translates along x by 0.05 m peak to peak at 5 Hz, starting
  // with the clamp's velocity: a rigid translation (exact in both models) plus a small inertial
  // bending (~ rhoA a L^4 / 8 EI = 2e-5 m) where the two models differ at second order
  const double omega = 2.0 * std::numbers::pi * 5.0, dt = 1e-4;
  std::vector<Vector3d> x[2];
  std::vector<double> strain[2];
  for (int k = 0; k < 2; ++k) {
    ModelDef d = nylon_rod(k == 0 ? RodModel::linear : RodModel::exact, 6);
    d.rods[0].nodes = straight_nodes(Vector3d::Zero(), Vector3d(0, kL, 0), 6, ElementType::quadratic);
    d.rods[0].initial_velocity = Vector3d(0.025 * omega, 0, 0);
    MotionDef motion;
    motion.amplitude = Vector3d(0.025, 0, 0);
    motion.history.type = HistoryType::sine;
    motion.history.frequency = 5.0;
    d.rods[0].supports[0].motion = motion;
    Model m(d);
    for (int s = 0; s < 500; ++s) {
      REQUIRE(m.step(dt).converged);
      strain[k].push_back(m.energies().strain);
    }
    for (int n = 0; n < m.node_count(); ++n) x[k].push_back(m.position(n) - d.rods[0].nodes[static_cast<std::size_t>(n)]);
  }
  const double travel = 0.025 * std::sin(omega * 500 * dt);
  double bending = 0.0, difference = 0.0, strain_max = 0.0, strain_difference = 0.0;
  for (std::size_t n = 0; n < x[0].size(); ++n) {
    bending = std::max(bending, (x[1][n] - Vector3d(travel, 0, 0)).norm());
    difference = std::max(difference, (x[0][n] - x[1][n]).norm());
  }
  for (std::size_t s = 0; s < strain[0].size(); ++s) {
    strain_max = std::max(strain_max, strain[1][s]);
    strain_difference = std::max(strain_difference, std::abs(strain[0][s] - strain[1][s]));
  }
  INFO("bending " << bending << " m, |linear - exact| " << difference << " m; strain energy up to " << strain_max
                  << " J, differing by " << strain_difference << " J");
  CHECK(bending < 1e-4);
  CHECK(difference < 1e-2 * bending);
  CHECK(strain_difference < 1e-2 * strain_max);
}

TEST_CASE("predictor auto: a shaken rod starts Newton at its support's translation, same motion in fewer iterations", "[giraffe][linear]") {
  // the shaken cantilever above at 21 axial transits per step (the automatic predictor does not
  // extrapolate there): started at the clamp's translation the free nodes miss only the small
  // bending, so Newton needs fewer solves for the same converged motion (the exact rod; the
  // linear one, with contact, as the sieve screen)
  const double omega = 2.0 * std::numbers::pi * 5.0, dt = 1e-4;
  for (RodModel model : {RodModel::linear, RodModel::exact}) {
    std::vector<Vector3d> x[2];
    int iterations[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      ModelDef d = nylon_rod(model, 6);
      d.rods[0].nodes = straight_nodes(Vector3d::Zero(), Vector3d(0, kL, 0), 6, ElementType::quadratic);
      d.rods[0].initial_velocity = Vector3d(0.025 * omega, 0, 0);
      d.rods[0].supports[0].motion = MotionDef{Vector3d(0.025, 0, 0), {HistoryType::sine, 0, 0, 0, 5.0, 0.0, {}, {}}};
      d.solver.predictor = k == 0 ? Predictor::zero : Predictor::automatic;
      Model m(d);
      for (int s = 0; s < 200; ++s) {
        const StepStatus st = m.step(dt);
        REQUIRE(st.converged);
        iterations[k] += st.iterations;
      }
      for (int n = 0; n < m.node_count(); ++n) x[k].push_back(m.position(n));
    }
    double difference = 0.0;
    for (std::size_t n = 0; n < x[0].size(); ++n) difference = std::max(difference, (x[0][n] - x[1][n]).norm());
    INFO((model == RodModel::linear ? "linear" : "exact") << ": iterations zero " << iterations[0] << ", auto "
                                                          << iterations[1] << "; |difference| " << difference << " m");
    if (model == RodModel::exact)
      CHECK(2 * iterations[1] <= iterations[0] + 8);  // measured 796 -> 400
    else
      CHECK(iterations[1] == iterations[0]);  // without contact a linear step is one solve from any start
    CHECK(difference < 1e-9);  // both converged to the Newton tolerances: the same motion
  }
}

TEST_CASE("linear rod past its linear_limit says so once", "[giraffe][linear]") {
  ModelDef d = nylon_rod(RodModel::linear);
  d.solver.analysis = Analysis::static_analysis;
  d.loads.push_back({0, 20, Vector3d(1.0 * kEI / (kL * kL), 0, 0), Vector3d::Zero(), {}});  // ~0.5 rad at the tip
  Model m(d);
  const StepStatus st = m.solve_static(2);
  REQUIRE(st.converged);
  INFO(st.notice);
  CHECK(st.notice.find("linear rod \"post\" passes its linear_limit 0.05 at t = 0.5") != std::string::npos);
  CHECK(st.notice.find('\n') == st.notice.size() - 1);  // one line
  d.rods[0].model = RodModel::exact;
  Model exact(d);
  CHECK(exact.solve_static(2).notice.empty());
}

TEST_CASE("automatic rod: linear until its linear_limit, then exact to the exact solution", "[giraffe][linear]") {
  // a tip force of P L^2 / EI = 1 in 8 increments: the tip passes 0.05 rad at the first (0.0625 rad)
  ModelDef d = nylon_rod(RodModel::automatic);
  d.solver.analysis = Analysis::static_analysis;
  d.loads.push_back({0, 20, Vector3d(kEI / (kL * kL), 0, 0), Vector3d::Zero(), {}});
  Model m(d);
  std::string notices;
  for (int k = 1; k <= 8; ++k) {
    const StepStatus st = m.solve_static_to(k / 8.0);
    REQUIRE(st.converged);
    notices += st.notice;
  }
  INFO(notices);
  CHECK(notices.find("model \"auto\": rod \"post\" passes its linear_limit 0.05 at t = 0.125") != std::string::npos);
  CHECK(notices.find("1 linear rod(s) solve exact from the next step") != std::string::npos);
  CHECK(std::count(notices.begin(), notices.end(), '\n') == 1);
  CHECK_FALSE(m.solved_linear(0));
  d.rods[0].model = RodModel::exact;
  Model exact(d);
  REQUIRE(exact.solve_static(8).converged);
  // the elastic equilibrium does not depend on the path: the switched rod ends on the exact one
  CHECK((m.position(20) - exact.position(20)).norm() < 1e-9);
  CHECK((m.rotation(20) - exact.rotation(20)).norm() < 1e-7);
}

TEST_CASE("auto choice: linear under small loads, exact under a large impact or without supports", "[giraffe][linear]") {
  ModelDef d = nylon_rod(RodModel::automatic);
  d.gravity = Vector3d(0, 0, -9.81);
  ExpectedContact small;
  small.impact_force = 0.01;  // N: tip rotation ~ F L^2 / 2 EI = 4e-4 rad
  std::vector<std::string> lines = choose_rod_models(d, small);
  REQUIRE(lines.size() == 2);  // the choice, and how linear rods are solved
  INFO(lines[0]);
  CHECK(d.rods[0].model == RodModel::automatic);
  CHECK(lines[0].find("rod \"post\" linear (linear static estimate: largest rotation") != std::string::npos);
  CHECK(lines[1].find("1 linear rod(s): the Newmark matrix") != std::string::npos);
  const LinearEstimate e = estimate_linear_response(d, small);
  CHECK(e.rotation == Approx(0.01 * kL * kL / (2.0 * kEI)).epsilon(0.02));  // gravity acts along the axis
  ExpectedContact hard = small;
  hard.impact_force = 1.0;  // tip rotation F L^2 / 2 EI = 0.041 rad, above a limit of 0.02
  d.rods[0].linear_limit = 0.02;
  lines = choose_rod_models(d, hard);
  INFO(lines[0]);
  CHECK(lines.size() == 1);  // no linear rod left
  CHECK(d.rods[0].model == RodModel::exact);
  CHECK(lines[0].find(">= linear_limit 0.02") != std::string::npos);
  ModelDef free_rod = nylon_rod(RodModel::automatic, 2);
  free_rod.rods[0].supports.clear();
  lines = choose_rod_models(free_rod, small);
  CHECK(free_rod.rods[0].model == RodModel::exact);
  CHECK(lines[0].find("no static equilibrium") != std::string::npos);
}
