// Modified Newton (NewtonDef::reuse_factorization) on a screen-like problem as the coupling drives
// it: a welded grid of steel rods held at its corners, under gravity, pressed by a prescribed
// sphere through a node-diagonal penalty contact (the grain-rod law's form, Sect. 4), stepped to
// t_{n+1} = (n + 1) dt so that successive step sizes differ by round-off. The reuse path must reach
// the full-Newton solution to the Newton tolerances with far fewer factorisations.
#include "giraffe/model.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

using namespace giraffe;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr int kRodsPerDirection = 4;
constexpr double kSpacing = 0.1;              // [m] between parallel rods
constexpr int kElementsPerSpacing = 2;        // quadratic elements between two crossings
constexpr double kSide = kSpacing * (kRodsPerDirection - 1);

// 4 + 4 rods along x and y in the plane z = 0, welded at every crossing, corners held.
ModelDef screen() {
  ModelDef d;
  d.materials.push_back({"steel", 200e9, 0.3, 8000});
  const int elements = kElementsPerSpacing * (kRodsPerDirection - 1);
  const int crossing_stride = 2 * kElementsPerSpacing;  // nodes between crossings (mid-nodes included)
  for (int dir = 0; dir < 2; ++dir)
    for (int k = 0; k < kRodsPerDirection; ++k) {
      RodDef rod;
      rod.material = 0;
      rod.diameter = 0.005;
      const double c = k * kSpacing;
      const Vector3d from = dir == 0 ? Vector3d(0, c, 0) : Vector3d(c, 0, 0);
      const Vector3d to = dir == 0 ? Vector3d(kSide, c, 0) : Vector3d(c, kSide, 0);
      rod.nodes = straight_nodes(from, to, elements, ElementType::quadratic);
      if (dir == 0 && (k == 0 || k == kRodsPerDirection - 1)) {
        SupportDef start, end;
        start.fix = end.fix = {true, true, true, false, false, false};
        end.node = 2 * elements;
        rod.supports = {start, end};
      }
      d.rods.push_back(rod);
    }
  // rod i along x crosses rod j along y at x-rod node j * stride and y-rod node i * stride
  for (int i = 0; i < kRodsPerDirection; ++i)
    for (int j = 0; j < kRodsPerDirection; ++j)
      d.joints.push_back({{{i, j * crossing_stride}, {kRodsPerDirection + j, i * crossing_stride}}});
  d.gravity = Vector3d(0, 0, -9.81);
  return d;
}

// A rigid sphere moving down at constant speed onto the screen; penalty eps_n g on the nodes it
// penetrates (gap g = |x - c| - R - r < 0), with its exact node-diagonal stiffness.
class PressingSphere final : public ExternalContribution {
 public:
  void assemble(const TrialState& s, ContributionSink& sink) override {
    const Vector3d c = center_ + s.time * velocity_;
    for (std::size_t n = 0; n < s.position->size(); ++n) {
      if (!s.solves(static_cast<int>(n))) continue;
      const Vector3d d = (*s.position)[n] - c;
      const double dist = d.norm();
      const double g = dist - radius_ - (*s.contact_radius)[n];
      if (g >= 0.0) continue;
      const Vector3d normal = d / dist;
      // internal-like residual: minus the contact force eps_n (-g) n on the node
      sink.add_force(static_cast<int>(n), penalty_ * g * normal);
      const Matrix3d nn = normal * normal.transpose();
      sink.add_stiffness(static_cast<int>(n), static_cast<int>(n),
                         penalty_ * (nn + (g / dist) * (Matrix3d::Identity() - nn)));
      sink.add_energy(static_cast<int>(n), 0.5 * penalty_ * g * g);
    }
  }

 private:
  double radius_ = 0.05, penalty_ = 50.0;  // [m], [N/m]
  Vector3d center_ = Vector3d(0.1, 0.1, 0.0575);
  Vector3d velocity_ = Vector3d(0.0, 0.0, -0.5);  // [m/s]
};

struct Run {
  std::vector<Vector3d> x;
  int factorizations = 0, iterations = 0;
};

Run run(const ModelDef& d, int steps, double dt) {
  Model m(d);
  PressingSphere sphere;
  Run r;
  for (int k = 0; k < steps; ++k) {
    const StepStatus st = m.step((k + 1) * dt - m.time(), &sphere);  // as the coupled host steps
    INFO("step " << k << ": " << st.message);
    REQUIRE(st.converged);
    REQUIRE(st.cuts == 0);
    r.factorizations += st.factorizations;
    r.iterations += st.iterations;
  }
  for (int i = 0; i < m.node_count(); ++i) r.x.push_back(m.position(i));
  return r;
}

// The largest node distance between two runs and the largest displacement of the first [m].
std::pair<double, double> compare(const ModelDef& d, const Run& a, const Run& b) {
  double err = 0.0, disp = 0.0;
  std::size_t i = 0;
  for (const RodDef& r : d.rods)
    for (const Vector3d& x0 : r.nodes) {
      err = std::max(err, (a.x[i] - b.x[i]).norm());
      disp = std::max(disp, (a.x[i] - x0).norm());
      ++i;
    }
  return {err, disp};
}

}  // namespace

TEST_CASE("modified Newton on a welded screen: full-Newton solution with few factorisations",
          "[giraffe][solver][modified_newton]") {
  ModelDef d = screen();
  d.solver.newton.force_tolerance = d.solver.newton.moment_tolerance = 1e-8;
  d.solver.newton.increment_tolerance = 1e-6;  // the sieve cases' tolerances
  const int steps = 120;
  const double dt = 1e-3;
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::never;
  const Run full = run(d, steps, dt);
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::always;
  const Run mod = run(d, steps, dt);
  INFO("full Newton: " << full.iterations << " iterations, " << full.factorizations << " LUs; modified: "
                       << mod.iterations << " iterations, " << mod.factorizations << " LUs");
  CHECK(full.factorizations == full.iterations);
  // round-off differences of the step size must not force a factorisation: one at the start and
  // a few refreshes of the aged tangent
  CHECK(mod.factorizations <= steps / 6);  // measured 15 (zero predictor), 12 (extrapolated); full Newton 240
  CHECK(mod.iterations <= 3 * full.iterations);
  const auto [err, disp] = compare(d, full, mod);
  INFO("max difference " << err << " m, max displacement " << disp << " m");
  CHECK(disp > 1e-4);  // the sphere has pressed the screen
  CHECK(err <= 1e-5 * disp);  // both converged to the same state within the Newton tolerances
}

TEST_CASE("linear screen: the Newton shortcut and the symmetric-part LDL' reach the full-Newton solution",
          "[giraffe][solver][modified_newton][linear]") {
  // LinearShortcut: iterations from the contact alone (R = -D delta + E(q + delta) - E(q)), each
  // accepted state confirmed by a full assembly; the factorisation is the LDL' of the symmetric
  // part. Full Newton (reuse "never") takes neither path.
  ModelDef d = screen();
  for (RodDef& r : d.rods) r.model = RodModel::linear;
  d.solver.newton.force_tolerance = d.solver.newton.moment_tolerance = 1e-8;
  d.solver.newton.increment_tolerance = 1e-6;
  const int steps = 120;
  const double dt = 1e-3;
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::never;
  const Run full = run(d, steps, dt);
  d.solver.newton.reuse_factorization = giraffe::ReuseFactorization::automatic;
  const Run cut = run(d, steps, dt);
  INFO("full Newton: " << full.iterations << " iterations, " << full.factorizations << " LUs; shortcut: "
                       << cut.iterations << " iterations, " << cut.factorizations << " factorisations");
  CHECK(cut.factorizations <= steps / 10);
  CHECK(cut.iterations <= 3 * full.iterations);
  const auto [err, disp] = compare(d, full, cut);
  INFO("max difference " << err << " m, max displacement " << disp << " m");
  CHECK(disp > 1e-4);
  CHECK(err <= 1e-5 * disp);
}
