// The automatic Verlet skin (psy/src/skin_choice.hpp): the cost model's minimiser, its bounds
// and its response to speed; in a World the same choices on 1 and 2 threads, and a given
// skin kept.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <random>

#include "psy/scene_setup.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"
#include "skin_choice.hpp"

using namespace psy;

namespace {

// Counts of a dense bed of 4000 grains of radius 25 mm listed with a 5 mm skin.
detail::SkinCounts dense_bed(double displacement) {
  detail::SkinCounts c;
  c.grains = 4000, c.planes = 5;
  c.r_mean = 0.025, c.r_max = 0.0325;
  c.skin = 0.005, c.pairs = 16000, c.candidates = 150000;
  c.displacement = displacement;
  return c;
}

// 3000 grains of radius 8 mm (RSA) in a closed 0.27 m box, velocities uniform in
// [-speed, speed] per component, under gravity.
SceneDef gas(double speed) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  GenerateDef g;
  g.region_min = Vec3::Zero();
  g.region_max = Vec3(0.27, 0.27, 0.27);
  g.count = 3000;
  g.radius_mean = 0.008;
  g.radius_std = 0.001;
  g.seed = 8;
  def.generate = g;
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3::Zero();
  box.max = Vec3(0.27, 0.27, 0.27);
  def.walls = {box};
  def.gravity = Vec3(0, 0, -9.81);
  def.grain_grain.friction = def.grain_wall.friction = 0.3;
  def.grain_grain.damping_ratio = def.grain_wall.damping_ratio = 0.2;
  def.grain_grain.tangential = def.grain_wall.tangential = TangentialLaw::stick_slip;
  def = resolve_scene(def).def;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-speed, speed);
  for (ParticleDef& p : def.particles) p.velocity = Vec3(u(rng), u(rng), u(rng));
  return def;
}

}  // namespace

TEST_CASE("automatic skin: the cost model and its minimiser", "[psy][neighbours]") {
  const double r = 0.025, lo = 0.1 * r, hi = 1.0 * r;
  // E(s) by hand at s = s0: P0 + [11 N + 0.6 N W + 0.3 K0 + 3 P0] 2 u / s0
  const detail::SkinCounts c = dense_bed(1e-4);
  const double expected = 16000.0 + (11.0 * 4000 + 0.6 * 4000 * 5 + 0.3 * 150000 + 3.0 * 16000) *
                                        2.0 * 1e-4 / 0.005;
  CHECK(detail::skin_cost(c, 0.005) == Approx(expected).epsilon(1e-12));
  // At rest nothing is rebuilt: the smallest skin lists the fewest pairs.
  CHECK(detail::choose_skin(dense_bed(0.0)) == Approx(lo));
  // Faster grains: a skin no smaller, within the bounds, and the minimum of E on the grid.
  double previous = 0.0;
  for (double u : {1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 3e-3}) {
    const detail::SkinCounts cu = dense_bed(u);
    const double s = detail::choose_skin(cu);
    CHECK(s >= lo * (1.0 - 1e-12));
    CHECK(s <= hi * (1.0 + 1e-12));
    CHECK(s >= previous);
    for (double t = lo; t <= hi; t *= 1.01) CHECK(detail::skin_cost(cu, s) <= detail::skin_cost(cu, t) * (1.0 + 0.01));
    previous = s;
  }
  CHECK(detail::choose_skin(dense_bed(1e-6)) < 0.2 * r);  // nearly at rest: small
  CHECK(detail::choose_skin(dense_bed(1e-3)) > 0.4 * r);  // 1 mm per step: large
}

TEST_CASE("automatic skin: the same choices and trajectory on 1 and 2 threads",
          "[psy][neighbours]") {
  const SceneDef def = gas(1.0);
  std::array<std::string, 2> summary;
  std::array<ParticleStore, 2> end;
  const int saved = omp_get_max_threads();
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    World w(def);
    CHECK(w.skin_reason().find("automatic") != std::string::npos);
    for (int s = 0; s < 200; ++s) w.step();
    REQUIRE(w.neighbors().builds() > 5);
    summary[t - 1] = w.neighbor_summary();
    end[t - 1] = w.particle_snapshot();
  }
  omp_set_num_threads(saved);
  CHECK(summary[1] == summary[0]);
  bool same = true;
  for (std::size_t i = 0; i < end[0].size(); ++i)
    same = same && end[1].position[i] == end[0].position[i] &&
           end[1].velocity[i] == end[0].velocity[i];
  CHECK(same);
}

TEST_CASE("automatic skin grows with the grains' speed; a given skin is kept",
          "[psy][neighbours]") {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  World slow(gas(0.01)), fast(gas(2.0));
  const double r_mean = 0.008;
  CHECK(slow.neighbors().skin() >= 0.1 * r_mean * 0.9);
  CHECK(fast.neighbors().skin() <= 1.0 * r_mean * 1.2);
  CHECK(fast.neighbors().skin() > 2.0 * slow.neighbors().skin());
  SceneDef given = gas(2.0);
  given.neighbor_skin = 0.0011;
  World g(given);
  for (int s = 0; s < 100; ++s) g.step();
  omp_set_num_threads(saved);
  REQUIRE(g.neighbors().builds() > 2);
  CHECK(g.neighbors().skin() == 0.0011);
  CHECK(g.skin_reason().find("given") != std::string::npos);
  CHECK(g.neighbor_summary().find("skin 1.1 mm") != std::string::npos);
}
