// A grain held against the tip of a cantilever (static analysis): the penalty force of
// Eq. (28) and the tip deflection against Timoshenko beam theory, and the clamp reaction.
#include <catch2/catch.hpp>

#include <numbers>

#include "coupling/grain_rod_contribution.hpp"
#include "coupling_cases.hpp"
#include "giraffe/model.hpp"

TEST_CASE("grain pressed statically onto a cantilever tip", "[coupling]") {
  giraffe::ModelDef m;
  m.materials.push_back({"steel", 210e9, 0.3, 8000});
  const double L = 0.05, d = 0.005, r = 0.5 * d;
  m.rods.push_back(coupling_test::straight_rod("post", {0, 0, 0}, {0, 0, L}, 10, d, true));
  m.solver.analysis = giraffe::Analysis::static_analysis;
  giraffe::Model model(m);
  const int tip = model.node_count() - 1;

  // The grain (R = 0.01 m) pushed 0.1 mm into the tip sphere from +y.
  const double R = 0.01, eps = 1e6, delta0 = 1e-4;
  const std::vector<coupling::Vec3> grain{{0.0, r + R - delta0, L}};
  const std::vector<coupling::Vec3> omega{coupling::Vec3::Zero()};
  const std::vector<double> radius{R};
  const std::vector<coupling::CandidatePair> pairs{{tip, 0}};
  const coupling::GrainMotion motion{0.0, 0.0, grain, grain, omega, radius};
  coupling::GrainRodContribution contact({eps, 0.0, 0.0}, motion, pairs, {});
  const giraffe::StepStatus st = model.solve_static(4, &contact);
  REQUIRE(st.converged);

  // Beam theory: tip compliance L^3 / (3 EI) + L / (k_s G A) with k_s = 1 (giraffe default).
  const double A = std::numbers::pi * r * r, I = std::numbers::pi * d * d * d * d / 64.0;
  const double compliance = L * L * L / (3.0 * 210e9 * I) + L / (210e9 / 2.6 * A);
  // Series springs: F = eps delta0 / (1 + eps compliance) [N], w = F compliance [m].
  const double F = eps * delta0 / (1.0 + eps * compliance);
  const double w = F * compliance;
  const coupling::GrainRodResponse& resp = contact.responses()[0];
  REQUIRE(resp.active);
  const double w_fe = -model.position(tip).y();
  CHECK(w_fe == Approx(w).epsilon(5e-3));
  CHECK(resp.force.y() == Approx(F).epsilon(5e-3));  // on the grain: along +y
  CHECK(resp.force.y() > 0.0);
  CHECK(-resp.gap == Approx(delta0 - w_fe).epsilon(1e-3));  // penetration left: delta0 - w
  // The clamp carries the grain's push: force -F y and moment F L about x.
  const auto& reaction = model.reactions().at(0).values;
  CHECK(reaction[1] == Approx(resp.force.y()).epsilon(1e-6));
  CHECK(std::abs(reaction[3]) == Approx(F * L).epsilon(1e-2));
}
