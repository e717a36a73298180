// Dynamics: natural frequencies vs Euler-Bernoulli, energy conservation of trapezoidal Newmark,
// Rayleigh calibration of the paper (Sect. 6.1, Fig. 9), prescribed sine motion.
#include "giraffe/damping_calibration.hpp"
#include "giraffe/model.hpp"
#include "section_beam.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// The paper's nylon rod (Sect. 6.1): d = 5 mm, L = 50 mm, E = 1 GPa, nu = 0.45, rho = 1300.
ModelDef nylon_rod(int elements) {
  ModelDef d;
  d.materials.push_back({"nylon", 1e9, 0.45, 1300.0});
  RodDef rod;
  rod.name = "post";
  rod.material = 0;
  rod.diameter = 0.005;
  rod.nodes = straight_nodes(Vector3d::Zero(), Vector3d(0, 0, 0.05), elements, ElementType::quadratic);
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  return d;
}

}  // namespace

TEST_CASE("cantilever natural frequencies match Euler-Bernoulli", "[giraffe][dynamics]") {
  ModelDef d = nylon_rod(10);
  d.rods[0].nodes = straight_nodes(Vector3d::Zero(), Vector3d(0, 0, 0.5), 10, ElementType::quadratic);  // L/d = 100
  const double area = std::numbers::pi * 0.005 * 0.005 / 4, inertia = std::numbers::pi * std::pow(0.005, 4) / 64;
  const double c = std::sqrt(1e9 * inertia / (1300 * area)) / (0.5 * 0.5);
  const std::vector<double> w = Model(d).natural_frequencies(6);
  // bending modes come in pairs (t1, t2); beta_n L = 1.87510, 4.69409, 7.85476
  const double bl[3] = {1.87510, 4.69409, 7.85476};
  for (int k = 0; k < 3; ++k) {
    INFO("mode " << k << " omega " << w[2 * k] << " EB " << bl[k] * bl[k] * c);
    CHECK(w[2 * k] == Approx(bl[k] * bl[k] * c).epsilon(k == 0 ? 1e-3 : 5e-3));
    CHECK(w[2 * k + 1] == Approx(w[2 * k]).epsilon(1e-7));
  }
}

TEST_CASE("natural_frequencies leaves the model's state and its next steps unchanged", "[giraffe][dynamics]") {
  // a loaded, damped, moving rod: the steps after the modal solve are bitwise those without it
  ModelDef d = nylon_rod(4);
  d.rods[0].rayleigh = {2.0, 1e-4};
  d.loads.push_back({0, 8, Vector3d(0.5, 0.2, 0.0), Vector3d::Zero(), {}});
  Model plain(d), probed(d);
  for (Model* m : {&plain, &probed}) REQUIRE(m->step(1e-4).converged);
  const std::vector<double> w = probed.natural_frequencies(2);
  CHECK(w == probed.natural_frequencies(2));
  for (int s = 0; s < 3; ++s)
    for (Model* m : {&plain, &probed}) REQUIRE(m->step(1e-4).converged);
  for (int n = 0; n < plain.node_count(); ++n) {
    CHECK(plain.position(n) == probed.position(n));
    CHECK(plain.velocity(n) == probed.velocity(n));
  }
  CHECK(plain.energies().dissipated == probed.energies().dissipated);
}

TEST_CASE("undamped free vibration conserves energy with trapezoidal Newmark", "[giraffe][dynamics]") {
  // giraffe/FORMULATION.md §13 (6): 8 x 3-node, EI = 1, EA = GA = 1e4, rhoA = 1, v(s) = 5 s^2 (0, 1, 0.6)
  ModelDef d;
  RodDef rod = test::section_beam(Vector3d::Zero(), Vector3d(1, 0, 0), 8, 1.0, 0.0, 1e-3);
  rod.supports.push_back(SupportDef{});
  d.rods.push_back(rod);
  Model m(d);
  for (int i = 0; i < m.node_count(); ++i) {
    const double x = m.position(i).x();
    m.set_velocity(i, 5 * x * x * Vector3d(0, 1, 0.6), Vector3d::Zero());
  }
  const double e0 = m.energies().kinetic;
  double worst = 0.0, excursion = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const StepStatus st = m.step(0.005);
    REQUIRE(st.converged);
    const Energies e = m.energies();
    worst = std::max(worst, std::abs(e.kinetic + e.strain - e0) / e0);
    excursion = std::max(excursion, (m.position(16) - Vector3d(1, 0, 0)).norm());
  }
  INFO("max |E - E0| / E0 = " << worst << ", tip excursion " << excursion);
  CHECK(excursion > 1.0);  // large motion (note: 1.27 L)
  CHECK(worst < 3e-3);     // giraffe/FORMULATION.md §13 (6): 8.7e-4 (its rotary inertia is not stated)
}

TEST_CASE("generalized-alpha dissipates, trapezoidal does not", "[giraffe][dynamics]") {
  // a tip force pulse over one period (~4 ms) sets the rod vibrating; then 19 periods free
  const auto remaining = [](double rho_inf) {
    ModelDef d = nylon_rod(5);
    d.loads.push_back({0, 10, Vector3d(0.01, 0, 0), Vector3d::Zero(), {HistoryType::triangle, 0, 2e-3, 4e-3, 0, 0, {}, {}}});
    d.solver.newmark.rho_inf = rho_inf;
    Model m(d);
    double e_peak = 0.0;
    for (int k = 0; k < 200; ++k) {
      const StepStatus st = m.step(4e-4);  // coarse: ~10 steps per period
      INFO(st.message);
      REQUIRE(st.converged);
      e_peak = std::max(e_peak, m.energies().kinetic + m.energies().strain);
    }
    REQUIRE(e_peak > 1e-7);  // the pulse did work
    return (m.energies().kinetic + m.energies().strain) / e_peak;
  };
  const double alpha = remaining(0.0), trapezoidal = remaining(1.0);
  INFO("energy left / peak: generalized-alpha (rho_inf 0) " << alpha << ", trapezoidal " << trapezoidal);
  CHECK(alpha < 1e-3);
  CHECK(trapezoidal > 0.5);  // conserves the energy of the free vibration (the peak lies within the pulse)
}

TEST_CASE("Rayleigh calibration of the paper: beta = 2 xi / omega1 and log decrement", "[giraffe][dynamics][damping]") {
  ModelDef d = nylon_rod(10);
  const double omega1 = first_frequency(d);
  const double beta = rayleigh_beta(0.2, omega1);
  INFO("omega1 " << omega1 << " beta " << beta);
  CHECK(beta == Approx(2.55e-4).epsilon(0.03));  // paper: 2.55e-4 s
  d.rods[0].rayleigh.beta = beta;
  // low-intensity triangular impulse at the tip in y (Fig. 9)
  d.loads.push_back({0, 20, Vector3d(0, 0.05, 0), Vector3d::Zero(), {HistoryType::triangle, 0, 5e-5, 1e-4, 0, 0, {}, {}}});
  Model m(d);
  std::vector<double> t, y;
  for (int k = 0; k < 500; ++k) {
    REQUIRE(m.step(2e-5).converged);
    t.push_back(m.time());
    y.push_back(m.position(20).y());
  }
  const double xi = damping_ratio_from_peaks(t, y, 1e-4);
  CHECK(xi == Approx(0.2).margin(0.01));
  const Energies e = m.energies();
  CHECK(e.dissipated > 0.0);
  CHECK(e.kinetic + e.strain + e.dissipated == Approx(e.external_work).epsilon(0.02));
}

TEST_CASE("a rod driven by a sine motion follows it and reports the driving force", "[giraffe][dynamics][supports]") {
  ModelDef d = nylon_rod(4);
  d.rods[0].supports.clear();
  SupportDef all;
  all.node = kAllNodes;
  all.fix = {true, false, false, false, false, false};  // ux of every node driven
  all.motion = MotionDef{Vector3d(0.025, 0, 0), {HistoryType::sine, 0, 0, 0, 4.0, 0.0, {}, {}}};
  d.rods[0].supports.push_back(all);
  SupportDef base;  // base held in y, z and rotations
  base.fix = {false, true, true, true, true, true};
  d.rods[0].supports.push_back(base);
  Model m(d);
  for (int k = 0; k < 50; ++k) REQUIRE(m.step(1e-3).converged);
  const double ux = 0.025 * std::sin(2 * std::numbers::pi * 4.0 * m.time());
  for (int i = 0; i < m.node_count(); ++i) CHECK(m.position(i).x() - 0.0 == Approx(ux).margin(1e-12));
  // total driving force = mass * acceleration of the rigid translation
  double fx = 0.0;
  for (int s = 0; s < m.node_count(); ++s) fx += m.reactions()[static_cast<std::size_t>(s)].values[0];
  const double mass = 1300 * std::numbers::pi * 0.005 * 0.005 / 4 * 0.05;
  double ax = 0.0;
  for (int i = 0; i < m.node_count(); ++i) ax = m.acceleration(i).x();
  CHECK(fx == Approx(mass * ax).epsilon(1e-6));
}

TEST_CASE("high-intensity impulse of the paper (Fig. 10): overdamped large motion, then xi = 0.2",
          "[giraffe][dynamics][damping]") {
  // Same rod and beta as the calibration above, tip force 10^4 x larger (0.05 N -> 500 N; 50 N
  // of the case 13 README stays within 7 % of L, still linear): the tip swings out 0.39 L. beta K_t is re-formed at the deformed
  // state each step (giraffe/FORMULATION.md §8), and the large-amplitude motion is damped harder than xi = 0.2 (the
  // paper: "overdamping ... approximately until 0.01 s"). Once the motion is small again the log
  // decrement must give back the calibrated ratio.
  ModelDef d = nylon_rod(10);
  const double omega1 = first_frequency(d);
  d.rods[0].rayleigh.beta = rayleigh_beta(0.2, omega1);
  d.loads.push_back({0, 20, Vector3d(0, 500.0, 0), Vector3d::Zero(), {HistoryType::triangle, 0, 5e-5, 1e-4, 0, 0, {}, {}}});
  Model m(d);
  std::vector<double> t, y;
  double y_max = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const StepStatus st = m.step(2e-5);
    INFO(st.message);
    REQUIRE(st.converged);
    t.push_back(m.time());
    y.push_back(m.position(20).y());
    y_max = std::max(y_max, std::abs(y.back()));
  }
  std::vector<double> tp, yp;  // positive peaks
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    if (y[i] > 0.0 && y[i] >= y[i - 1] && y[i] > y[i + 1]) {
      tp.push_back(t[i]);
      yp.push_back(y[i]);
    }
  std::ostringstream peaks;
  for (std::size_t i = 0; i < tp.size(); ++i) peaks << " (" << tp[i] << ", " << yp[i] << ")";
  INFO("max |y| " << y_max << " m; positive peaks (t, y):" << peaks.str());
  REQUIRE(tp.size() >= 5);
  CHECK(y_max > 0.3 * 0.05);  // large deflection: over 30 % of the rod length
  const double xi_late = damping_ratio_from_peaks(t, y, 0.012);
  // early: log decrement between the first two positive peaks
  const double d01 = std::log(yp[0] / yp[1]);
  const double xi_early = d01 / std::sqrt(4 * std::numbers::pi * std::numbers::pi + d01 * d01);
  INFO("xi early " << xi_early << ", xi late " << xi_late);
  // late window (t > 0.012 s, |y| < 0.6 % L): geometrically linear again, so the same +-0.01 as
  // the low-impulse calibration (discrete omega1 used for beta; higher modes, damped at
  // beta omega_n / 2 >> 0.2, are gone; Newmark period error at omega1 dt = 0.03 is ~1e-4)
  CHECK(xi_late == Approx(0.2).margin(0.01));
  CHECK(xi_early > xi_late + 0.05);
}

TEST_CASE("Newton predictors reach the same solution; auto extrapolates only below 3 axial transit times", "[giraffe][dynamics][newton]") {
  // the nylon rod swinging after a tip push, Rayleigh-damped as in 6.1; node spacing 2.5 mm,
  // axial wave 877 m/s: transit time 2.85e-6 s
  const auto run = [](Predictor predictor, double dt, int steps, int& iterations) {
    ModelDef d = nylon_rod(10);
    d.rods[0].rayleigh.beta = 2.55e-4;
    d.solver.predictor = predictor;
    Model m(d);
    for (int i = 0; i < m.node_count(); ++i) {
      const double z = m.position(i).z() / 0.05;
      m.set_velocity(i, Vector3d(0, 10.0 * z * z, 0), Vector3d::Zero());
    }
    iterations = 0;
    for (int k = 0; k < steps; ++k) {
      const StepStatus st = m.step(dt);
      REQUIRE(st.converged);
      iterations += st.iterations;
    }
    return m.position(m.node_count() - 1);
  };
  for (const double dt : {1e-6, 1e-5}) {
    const int steps = static_cast<int>(std::lround(4e-3 / dt));
    int zero = 0, extrapolated = 0, automatic = 0;
    const Vector3d a = run(Predictor::zero, dt, steps, zero);
    const Vector3d b = run(Predictor::extrapolated, dt, steps, extrapolated);
    const Vector3d c = run(Predictor::automatic, dt, steps, automatic);
    INFO("dt " << dt << ": tip " << a.transpose() << " / " << b.transpose() << "; iterations zero " << zero
               << ", extrapolated " << extrapolated << ", auto " << automatic);
    CHECK((a - b).norm() < 1e-8 * 0.05);  // the Newton tolerance (1e-8 relative increments)
    CHECK((a - c).norm() < 1e-8 * 0.05);
    CHECK(automatic == (dt < 3 * 2.85e-6 ? extrapolated : zero));
    CHECK(automatic <= zero);
  }
}
