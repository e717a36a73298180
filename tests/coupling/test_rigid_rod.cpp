// RodModel::rigid in the coupling: a grain resting on a rigid cantilever at its rest compression
// (the clamp carries rod and grain at their lever arms, the grain gets its weight back), and the
// small sieve with a rigid screen: its set-up line, no FEM solve, the screen on its sine.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "coupling/grain_rod_contribution.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/simulation.hpp"
#include "coupling_cases.hpp"
#include "giraffe/model.hpp"

TEST_CASE("a grain resting on a rigid cantilever: the clamp carries rod and grain at their lever arms",
          "[coupling][rigid]") {
  giraffe::ModelDef m;
  m.materials.push_back({"steel", 210e9, 0.3, 8000});
  const double L = 0.3, d = 0.01, r = 0.5 * d, g = 9.81;
  m.rods.push_back(coupling_test::straight_rod("arm", {0, 0, 0}, {L, 0, 0}, 10, d, true));
  m.rods[0].model = giraffe::RodModel::rigid;
  m.gravity = {0, 0, -g};
  giraffe::Model model(m);
  // a glass grain (R 5 mm) on node 14 (x = 0.7 L) at the penetration that carries its weight
  const double R = 0.005, mass = 2500.0 * 4.0 / 3.0 * std::numbers::pi * R * R * R, W = mass * g;
  const double eps = 1e4, delta = W / eps, x = 0.7 * L;
  const std::vector<coupling::Vec3> grain{{x, 0.0, r + R - delta}};
  const std::vector<coupling::Vec3> omega{coupling::Vec3::Zero()};
  const std::vector<double> radius{R};
  const std::vector<coupling::CandidatePair> pairs{{14, 0}};
  const double dt = 1e-4;
  const coupling::GrainMotion motion{0.0, dt, grain, grain, omega, radius};
  coupling::GrainRodContribution contact({eps, 5.0, 0.0}, motion, pairs, {});
  const giraffe::StepStatus st = model.step(dt, &contact);
  REQUIRE(st.converged);
  CHECK(st.factorizations == 0);
  const coupling::GrainRodResponse& resp = contact.responses()[0];
  REQUIRE(resp.active);
  CHECK(resp.force.z() == Approx(W).epsilon(1e-9));  // on the grain: its weight, upwards
  const double rod_weight = 8000.0 * std::numbers::pi * r * r * L * g;
  const Eigen::Matrix<double, 6, 1>& reaction = model.reactions().at(0).values;
  CHECK(reaction[2] == Approx(rod_weight + W).epsilon(1e-9));
  CHECK(reaction[4] == Approx(-(rod_weight * L / 2.0 + W * x)).epsilon(1e-9));
  CHECK(std::abs(reaction[0]) + std::abs(reaction[1]) + std::abs(reaction[3]) + std::abs(reaction[5]) < 1e-9);
}

TEST_CASE("small sieve with a rigid screen: one set-up line, no FEM solve, the screen on its sine, the "
          "grains' forces in its reactions", "[coupling][rigid]") {
  const double end = 0.12;  // the first grains land at 0.079 s
  std::vector<std::string> overrides{"/time/end=0.12"};
  for (int rod = 0; rod < 14; ++rod) overrides.push_back("/rods/" + std::to_string(rod) + "/model=\"rigid\"");
  const coupling::CaseDef c = coupling_test::shipped_case("cases/paper/6.3_sieve_small_shaken_sample1/case.json", overrides);
  const coupling::ResolvedCase resolved = coupling::resolve_case(c);
  int lines = 0;
  for (const std::string& line : resolved.lines)
    if (line.find("rods.model \"rigid\"") != std::string::npos) {
      ++lines;
      CHECK_THAT(line, Catch::Contains("rod \"x00\" (+13 welded) follows the translation its supports prescribe, "
                                       "u_x = 0.025 m x sin(2 pi 4 t)") &&
                           Catch::Contains("4 supported node(s)"));
    }
  CHECK(lines == 1);
  const auto sim = coupling::make_simulation(c, true);
  while (sim->time() < end - 0.5 * sim->dt()) sim->advance();
  CHECK(sim->stats().factorizations == 0);
  CHECK(sim->stats().newton_iterations == 0);
  CHECK(sim->stats().rigid_steps == sim->steps());
  CHECK(sim->stats().active_contacts > 0);
  const double w = 2.0 * std::numbers::pi * 4.0, t = sim->time();
  int node = 0;
  for (const giraffe::RodDef& rod : c.rods.rods)
    for (const Eigen::Vector3d& X : rod.nodes)
      CHECK((sim->rod_position(node++) - X - Eigen::Vector3d(0.025 * std::sin(w * t), 0, 0)).norm() < 1e-15);
  // the corners supply the screen's inertia and weight and the grains' push: m (a - g) + sum of
  // the forces on the grains (the contact evaluated once, at the prescribed state)
  Eigen::Vector3d reactions = Eigen::Vector3d::Zero(), on_grains = Eigen::Vector3d::Zero();
  for (const auto& r : sim->support_reactions()) reactions += r.head<3>();
  for (const Eigen::Vector3d& f : sim->grain_rod_loads().force) on_grains += f;
  const double mass = 8000.0 * std::numbers::pi * 0.025 * 0.025 / 4.0 * 14 * 0.462;
  const Eigen::Vector3d expected = mass * Eigen::Vector3d(-0.025 * w * w * std::sin(w * t), 0, 9.81) + on_grains;
  CHECK(on_grains.norm() > 0.0);
  CHECK((reactions - expected).norm() < 1e-9 * expected.norm());
  // the screen's own ledger closes: what the supports do is what its motion and the grains need
  const giraffe::Energies e = sim->group_model(0).energies();
  const double initial = 0.5 * mass * std::pow(0.025 * w, 2);
  CHECK(std::abs(e.kinetic - (initial + e.external_work + e.external_contribution_work - e.dissipated)) < 1e-10 * initial);
  CHECK(e.external_contribution_work != 0.0);
}
