// Newton solver paths: thread-count independence of the parallel assembly, modified Newton
// (NewtonDef::reuse_factorization) against full Newton, and the starting accelerations
// M a0 = F_ext(0) - R(0) of the first dynamic step (giraffe/FORMULATION.md §8).
#include "giraffe/model.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// Skew cantilever (generic 3D tangent) of 3-node elements, steel, d = 5 mm, with gravity,
// Rayleigh damping and an oblique tip force.
ModelDef skew_cantilever(int elements, double length) {
  ModelDef d;
  d.materials.push_back({"steel", 210e9, 0.3, 8000});
  RodDef rod;
  rod.material = 0;
  rod.diameter = 0.005;
  rod.nodes = straight_nodes(Vector3d::Zero(), length * Vector3d(1, 2, 3).normalized(), elements, ElementType::quadratic);
  rod.supports.push_back(SupportDef{});
  rod.rayleigh = {0.5, 1e-5};
  d.rods.push_back(rod);
  d.loads.push_back({0, 2 * elements, Vector3d(2.0, -1.0, 0.5), Vector3d::Zero(), {}});
  d.gravity = Vector3d(0, 0, -9.81);
  return d;
}

// An unsupported rod of 10 quadratic elements, d = 5 mm, 0.4 m long along (1, 2, 3) off the origin.
ModelDef skew_rod(const MaterialDef& material) {
  ModelDef d;
  d.materials.push_back(material);
  RodDef rod;
  rod.material = 0;
  rod.diameter = 0.005;
  const Vector3d start(0.1, -0.2, 0.3);
  rod.nodes = straight_nodes(start, start + 0.4 * Vector3d(1, 2, 3).normalized(), 10, ElementType::quadratic);
  d.rods.push_back(rod);
  return d;
}

std::vector<Vector3d> run(const ModelDef& d, int steps, double dt, int* factorizations = nullptr, int* iterations = nullptr) {
  Model m(d);
  for (int s = 0; s < steps; ++s) {
    const StepStatus st = m.step(dt);
    INFO(st.message);
    REQUIRE(st.converged);
    if (factorizations != nullptr) *factorizations += st.newton.factorizations;
    if (iterations != nullptr) *iterations += st.newton.iterations;
  }
  std::vector<Vector3d> x;
  for (int i = 0; i < m.node_count(); ++i) x.push_back(m.position(i));
  return x;
}

}  // namespace

TEST_CASE("parallel assembly gives bitwise identical results for any thread count", "[giraffe][solver][determinism]") {
  // 300 elements: each of the two colours has 150 elements, above the serial cut-off of 64
  const ModelDef d = skew_cantilever(300, 1.5);
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<Vector3d> x1 = run(d, 3, 1e-4);
  omp_set_num_threads(3);
  const std::vector<Vector3d> x3 = run(d, 3, 1e-4);
  omp_set_num_threads(threads_before);
  double moved = 0.0;
  for (std::size_t i = 0; i < x1.size(); ++i) {
    CHECK(x1[i].x() == x3[i].x());  // exact: every sum is formed in the same order
    CHECK(x1[i].y() == x3[i].y());
    CHECK(x1[i].z() == x3[i].z());
    moved = std::max(moved, (x1[i] - d.rods[0].nodes[i]).norm());
  }
  CHECK(moved > 1e-6);
}

TEST_CASE("modified Newton reuses the factorisation and reaches the full-Newton solution", "[giraffe][solver]") {
  ModelDef d = skew_cantilever(20, 0.1);
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::never;
  int f_full = 0, i_full = 0, f_mod = 0, i_mod = 0;
  const std::vector<Vector3d> full = run(d, 20, 1e-5, &f_full, &i_full);
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::always;
  const std::vector<Vector3d> mod = run(d, 20, 1e-5, &f_mod, &i_mod);
  INFO("full Newton: " << i_full << " iterations, " << f_full << " LUs; modified: " << i_mod << " iterations, "
                       << f_mod << " LUs");
  CHECK(f_full == i_full);
  CHECK(f_mod < i_mod / 3);
  double err = 0.0, disp = 0.0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    err = std::max(err, (full[i] - mod[i]).norm());
    disp = std::max(disp, (full[i] - d.rods[0].nodes[i]).norm());
  }
  INFO("max difference " << err << " m, max displacement " << disp << " m");
  // both converged to the Newton tolerances (1e-8 on increments and residuals); their difference
  // accumulates over the 20 steps through a = 4 du / h^2 (measured 9e-7 with the zero predictor)
  CHECK(err <= 2e-6 * disp);
}

TEST_CASE("starting accelerations: a free-falling rod starts at a0 = g and follows x0 + g t^2 / 2",
          "[giraffe][dynamics][solver]") {
  ModelDef d;
  d.materials.push_back({"nylon", 1e9, 0.45, 1300.0});
  RodDef rod;
  rod.material = 0;
  rod.diameter = 0.005;
  rod.nodes = straight_nodes(Vector3d::Zero(), Vector3d(0.05, 0.02, 0.01), 6, ElementType::quadratic);
  d.rods.push_back(rod);  // no support
  const Vector3d g(0.3, -1.0, -9.81);
  d.gravity = g;
  // a rigid translation has round-off rotation increments, so the relative rotation-increment
  // norm (giraffe/FORMULATION.md §10) is noise over noise: convergence is judged on the residual norms here
  d.solver.newton.increment_tolerance = 1.0;
  SECTION("trapezoidal Newmark") {}
  SECTION("generalized-alpha") { d.solver.newmark.rho_inf = 0.5; }
  Model m(d);
  const double dt = 1e-3;
  double worst_x = 0.0, worst_a = 0.0, worst_w = 0.0;
  for (int k = 1; k <= 20; ++k) {
    const StepStatus st = m.step(dt);
    INFO(st.message);
    REQUIRE(st.converged);
    const double t = k * dt;
    for (int i = 0; i < m.node_count(); ++i) {
      const Vector3d exact = d.rods[0].nodes[static_cast<std::size_t>(i)] + 0.5 * g * t * t;
      worst_x = std::max(worst_x, (m.position(i) - exact).norm());
      worst_a = std::max(worst_a, (m.acceleration(i) - g).norm());
      worst_w = std::max(worst_w, m.angular_velocity(i).norm());
    }
  }
  INFO("max |x - x_exact| " << worst_x << " m, max |a - g| " << worst_a << ", max |w| " << worst_w);
  const double drop = 0.5 * g.norm() * std::pow(20 * dt, 2);
  CHECK(worst_x <= 1e-12 * (0.055 + drop));  // round-off of the positions
  // accelerations come from a1 Delta u (a1 = 4 / dt^2): the Newton tolerance (1e-8 of the inertial
  // force) bounds them, not round-off; with a0 = 0 instead the error would be of order g
  CHECK(worst_a <= 1e-6 * g.norm());
  CHECK(worst_w <= 1e-6);
}

namespace {

// Internal-like end moment through the coupling hook: minus the physical moment `m` at `node`.
class EndMoment final : public ExternalContribution {
 public:
  EndMoment(int node, const Vector3d& m) : node_(node), m_(m) {}
  void assemble(const TrialState& s, ContributionSink& sink) override {
    REQUIRE(s.angular_velocity != nullptr);
    sink.add_moment(node_, -s.time * m_);
  }

 private:
  int node_;
  Vector3d m_;
};

}  // namespace

TEST_CASE("ContributionSink::add_moment acts as a moment load with its stiffness", "[giraffe][solver][coupling]") {
  ModelDef d = skew_cantilever(8, 1.0);
  const Vector3d m(0.0, 0.0, 0.5);
  ModelDef loaded = d;
  loaded.loads.push_back({0, static_cast<int>(loaded.rods[0].nodes.size()) - 1, Vector3d::Zero(), m, {}});
  Model a(loaded), b(d);
  const StepStatus sa = a.solve_static(4);
  EndMoment hook(b.node_count() - 1, m);
  const StepStatus sb = b.solve_static(4, &hook);
  REQUIRE(sa.converged);
  REQUIRE(sb.converged);
  CHECK(sb.iterations == sa.iterations);  // same (exact) tangent: same quadratic convergence
  CHECK((b.position(b.node_count() - 1) - a.position(a.node_count() - 1)).norm() < 1e-10);
}

TEST_CASE("round-off acceptance: a clamped rod at rest and unloaded converges at once", "[giraffe][newton]") {
  ModelDef d = skew_rod({"steel", 210e9, 0.3, 8000});
  d.rods[0].supports.push_back(SupportDef{});
  Model m(d);
  for (int k = 0; k < 10; ++k) {
    const StepStatus st = m.step(1e-4);
    INFO("step " << k << ": " << st.message << " iterations " << st.newton.iterations << " R_u " << st.newton.force_residual);
    REQUIRE(st.converged);
    CHECK(st.newton.iterations <= 1);
    CHECK(st.cuts == 0);
  }
}

TEST_CASE("round-off acceptance: a free rod flying at constant velocity", "[giraffe][newton]") {
  // the paper's nylon rod; the velocity of a converged step carries the round-off of the positions
  // and of the residual floor (~ eps EA) amplified by 1 / dt, so the 1e-12 check uses dt = 1e-2
  // (1.9e-12 at dt = 1e-4, 1.2e-12 at 1e-3, 1.4e-13 at 1e-2)
  ModelDef d = skew_rod({"nylon", 1e9, 0.45, 1300.0});
  const Vector3d v0(1.5, -0.7, 2.0);
  d.rods[0].initial_velocity = v0;
  Model m(d);
  for (int k = 0; k < 10; ++k) {
    const StepStatus st = m.step(1e-2);
    INFO("step " << k << ": " << st.message << " iterations " << st.newton.iterations);
    REQUIRE(st.converged);
    CHECK(st.newton.iterations <= 2);
    CHECK(st.cuts == 0);
  }
  double worst = 0.0;
  for (int i = 0; i < m.node_count(); ++i) worst = std::max(worst, (m.velocity(i) - v0).norm() / v0.norm());
  INFO("max |v - v0| / |v0| = " << worst);
  CHECK(worst <= 1e-12);
}

TEST_CASE("reuse_factorization auto: modified Newton in dynamics, full Newton in statics, a failing "
          "modified solve redone with full Newton before any cut-back", "[giraffe][solver][modified_newton]") {
  // dynamics: the factorisation is kept across steps
  ModelDef d = skew_cantilever(20, 0.1);
  REQUIRE(d.solver.newton.reuse_factorization == ReuseFactorization::automatic);  // the default
  int f_auto = 0, i_auto = 0;
  run(d, 20, 1e-5, &f_auto, &i_auto);
  INFO("auto, dynamics: " << i_auto << " iterations, " << f_auto << " LUs");
  CHECK(f_auto < i_auto / 3);

  // statics: a fresh tangent every iteration (large load increments change it too much)
  ModelDef s = skew_cantilever(20, 0.1);
  s.solver.analysis = Analysis::static_analysis;
  s.gravity.setZero();
  s.loads[0].force = Vector3d(20.0, -10.0, 5.0);
  Model ms(s);
  const StepStatus sst = ms.solve_static(4);
  REQUIRE(sst.converged);
  CHECK(sst.factorizations == sst.iterations);

  // a Newton budget that modified Newton cannot meet but full Newton can: "always" cuts the step,
  // "auto" redoes the solve with full Newton and takes the step whole
  ModelDef t = skew_cantilever(20, 0.1);
  t.loads[0].force = Vector3d(200.0, -100.0, 50.0);
  t.solver.newton.max_iterations = 4;
  const auto run_cuts = [](const ModelDef& def, int& cuts, int& retries) {
    Model m(def);
    for (int k = 0; k < 10; ++k) {
      const StepStatus st = m.step(2e-5);
      INFO(st.message);
      REQUIRE(st.converged);
      cuts += st.cuts;
      retries += st.full_newton_retries;
    }
  };
  int cuts_auto = 0, retries_auto = 0, cuts_always = 0, retries_always = 0;
  run_cuts(t, cuts_auto, retries_auto);
  t.solver.newton.reuse_factorization = ReuseFactorization::always;
  run_cuts(t, cuts_always, retries_always);
  INFO("auto: " << cuts_auto << " cuts, " << retries_auto << " full-Newton retries; always: " << cuts_always << " cuts");
  CHECK(retries_always == 0);
  CHECK(retries_auto > 0);
  CHECK(cuts_auto < cuts_always);
}

#include "linear_solver.hpp"

TEST_CASE("SparseLu: the symmetric part's LDL' solves (A + A^T)/2, a singular one falls back to the LU", "[giraffe]") {
  // a 3x3 matrix with a symmetric pattern, symmetric part [[4,1,0],[1,5,2],[0,2,6]]
  const Eigen::Matrix3d dense = (Eigen::Matrix3d() << 4, 1.5, 0, 0.5, 5, 2.25, 0, 1.75, 6).finished();
  SparseMatrix a = dense.sparseView();
  a.makeCompressed();
  const Eigen::VectorXd b = Eigen::Vector3d(1.0, -2.0, 3.0);
  Eigen::VectorXd x;
  SparseLu lu(LinearSolverType::klu);
  REQUIRE(lu.factorize(a, SparseLu::Part::symmetric));
  lu.solve(b, x);
  const Eigen::Matrix3d sym = 0.5 * (dense + dense.transpose());
  CHECK((sym * x - b).norm() < 1e-14 * b.norm());
  REQUIRE(lu.factorize(a));  // the whole matrix, same object
  lu.solve(b, x);
  CHECK((dense * x - b).norm() < 1e-14 * b.norm());
  // antisymmetric off-diagonal part only: (A + A^T)/2 = diag(0, 1) is singular, A is not
  const Eigen::Matrix2d skewish = (Eigen::Matrix2d() << 0, 1, -1, 1).finished();
  SparseMatrix s = skewish.sparseView();
  s.makeCompressed();
  REQUIRE(lu.factorize(s, SparseLu::Part::symmetric));
  const Eigen::VectorXd c = Eigen::Vector2d(1.0, 2.0);
  lu.solve(c, x);
  CHECK((skewish * x - c).norm() < 1e-14 * c.norm());
}
