// "auto" penalty, damping and time step of Sect. 6, and the node-spacing check of Sect. 4.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "coupling/auto_parameters.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/spacing_check.hpp"

namespace {

// The rod of example 6.1: 10 quadratic elements, d 0.005 m, L 0.05 m along z.
giraffe::ModelDef rod_61(double E, double nu, double rho, int elements = 10) {
  giraffe::ModelDef m;
  m.materials.push_back({"rod", E, nu, rho});
  giraffe::RodDef rod;
  rod.name = "post";
  rod.material = 0;
  rod.diameter = 0.005;
  rod.nodes = giraffe::straight_nodes({0, 0, 0}, {0, 0, 0.05}, elements,
                                      giraffe::ElementType::quadratic);
  m.rods.push_back(rod);
  return m;
}

psy::SceneDef grain_61(double E, double nu, double rho) {
  psy::SceneDef s;
  s.materials.push_back({"grain", E, nu, rho});
  psy::ParticleDef p;
  p.position = {0, 0.05, 0.04};
  p.velocity = {0, -60, 0};
  p.radius = 0.01;
  s.particles.push_back(p);
  return s;
}

// derive_grain_rod at the case's impact speed, as resolve_case calls it.
coupling::GrainRodAuto derive(const coupling::GrainRodContactDef& law, const psy::SceneDef& scene,
                              const giraffe::ModelDef& rods) {
  return coupling::derive_grain_rod(law, scene, rods, coupling::case_impact_speed(scene, rods));
}

}  // namespace

TEST_CASE("auto epsilon_n and c_n are Eq. (7) and Eq. (10) at 5 % of r*", "[coupling]") {
  // Example 6.1 (elastic): E* = 1 / ((1 - 0.45^2) / 1e10 + (1 - 0.3^2) / 2.1e11), r* = 0.002 m.
  coupling::GrainRodContactDef law;
  law.damping_auto = true;
  law.damping_ratio = 0.2;
  const auto a = derive(law, grain_61(10e9, 0.45, 1300), rod_61(210e9, 0.3, 8000));
  const double Es = 1.0 / ((1 - 0.45 * 0.45) / 10e9 + (1 - 0.09) / 210e9);
  const double rs = 0.01 * 0.0025 / 0.0125, delta = 0.05 * rs;
  CHECK(a.penalty == Approx(4.0 / 3.0 * std::sqrt(rs) * Es * std::sqrt(delta)).epsilon(1e-12));
  // 7.09e6 N/m: the paper's 1.41e7 is 2.0 times this (r* from diameters gives 1.418e7).
  CHECK(a.penalty == Approx(7.09e6).epsilon(2e-3));
  const double mg = 1300 * 4.0 / 3.0 * std::numbers::pi * 1e-6;
  const double me = 8000 * std::numbers::pi * 0.0025 * 0.0025 * 0.005;
  const double ms = mg * me / (mg + me);
  CHECK(a.damping == Approx(0.4 * std::sqrt(2 * std::sqrt(rs) * Es * ms) * std::pow(delta, 0.25))
                         .epsilon(1e-12));
  // Eq. (37) with v_rel = 2 x 60 m/s (estimate): dt = t_c / 20.
  const double tc = 2.87 * std::pow(ms * ms / (rs * Es * Es * 120.0), 0.2);
  CHECK(a.time_step == Approx(tc / 20).epsilon(1e-12));
  CHECK(a.lines.size() == 3);
}

TEST_CASE("given penalty and damping are kept", "[coupling]") {
  coupling::GrainRodContactDef law;
  law.penalty_auto = false;
  law.penalty = 1.46e6;
  law.damping = 5.45;
  const auto a = derive(law, grain_61(210e9, 0.3, 8000), rod_61(1e9, 0.45, 1300));
  CHECK(a.penalty == 1.46e6);
  CHECK(a.damping == 5.45);
  CHECK(a.time_step > 0.0);
}

TEST_CASE("node spacing check: ridges, pass-through and the spacing that would not", "[coupling]") {
  // 6.1: spacing 2.5 mm, r 2.5 mm, R 10 mm: ridge 6.3e-5 m = 2.5 % of r: no finding.
  CHECK(coupling::check_node_spacing(rod_61(1e9, 0.45, 1300), 0.01).empty());
  CHECK(coupling::ridge_height(0.0025, 0.0025, 0.01) ==
        Approx(0.0125 - std::sqrt(0.0125 * 0.0125 - 0.00125 * 0.00125)).epsilon(1e-12));

  // 2 quadratic elements: spacing 12.5 mm -> ridge 1.6 mm, flagged, with the remedy.
  const auto coarse = coupling::check_node_spacing(rod_61(1e9, 0.45, 1300, 2), 0.01);
  REQUIRE(coarse.size() == 1);
  CHECK_FALSE(coarse[0].passes_through);
  const double limit = coupling::spacing_limit(0.0025, 0.01);
  CHECK(coupling::ridge_height(limit, 0.0025, 0.01) == Approx(0.05 * 0.0025).epsilon(1e-9));
  CHECK(coarse[0].elements_needed == static_cast<int>(std::ceil(0.05 / (2 * limit))));
  CHECK(coupling::ridge_height(0.05 / (2 * coarse[0].elements_needed), 0.0025, 0.01) <=
        0.05 * 0.0025);
  CHECK(coupling::describe(coarse[0]).find("ridges") != std::string::npos);

  // A wire 10 um thick and 1e6 m long in 2 elements, grains of 10 um: far more elements needed
  // than an int holds, counted exactly.
  giraffe::ModelDef long_rod = rod_61(1e9, 0.45, 1300, 2);
  long_rod.rods[0].diameter = 1e-5;
  long_rod.rods[0].nodes = giraffe::straight_nodes({0, 0, 0}, {0, 0, 1e6}, 2, giraffe::ElementType::quadratic);
  const auto far = coupling::check_node_spacing(long_rod, 1e-5);
  REQUIRE(far.size() == 1);
  CHECK(far[0].elements_needed == Approx(std::ceil(1e6 / (2 * coupling::spacing_limit(5e-6, 1e-5)))));
  CHECK(far[0].elements_needed > 2147483647.0);
  CHECK(coupling::describe(far[0]).find("-2147483648") == std::string::npos);

  // 1 linear element of 50 mm with 1 mm grains: 2 (r + R) = 7 mm < 50 mm: grains pass through.
  giraffe::ModelDef one = rod_61(1e9, 0.45, 1300);
  one.rods[0].element = giraffe::ElementType::linear;
  one.rods[0].nodes = giraffe::straight_nodes({0, 0, 0}, {0, 0, 0.05}, 1, giraffe::ElementType::linear);
  const auto gaps = coupling::check_node_spacing(one, 0.001);
  REQUIRE(gaps.size() == 1);
  CHECK(gaps[0].passes_through);
  CHECK(coupling::describe(gaps[0]).find("passes between") != std::string::npos);

  // like rods share one line that names the first three and counts them; another spacing its own
  giraffe::ModelDef screen = rod_61(1e9, 0.45, 1300, 2);
  for (const char* name : {"r1", "r2", "r3", "r4"}) {
    screen.rods.push_back(screen.rods[0]);
    screen.rods.back().name = name;
  }
  screen.rods.push_back(one.rods[0]);
  screen.rods.back().name = "coarse";
  const std::vector<std::string> lines = coupling::describe(coupling::check_node_spacing(screen, 0.001));
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].find("\"r1\", \"r2\" and 2 more (5 rods)") != std::string::npos);
  CHECK(lines[1].find("rod \"coarse\"") != std::string::npos);
}
