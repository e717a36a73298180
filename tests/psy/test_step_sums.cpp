// World::keep_step_sums: the closing kick's pass gives the energies and the health flag of
// separate passes to rounding, changes no trajectory bit, and finds the runaway grain.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "psy/integrator.hpp"
#include "psy/scene_setup.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {
// 1500 grains (more than one chunk of 1024) falling into a box with friction and random spins.
SceneDef falling_grains(double drag) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  GenerateDef g = psy_test::generator(Vec3::Zero(), Vec3(0.3, 0.3, 0.3), 0.006, 0.001, 7);
  g.count = 1500;
  def.generate = g;
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3::Zero();
  box.max = Vec3(0.3, 0.3, 0.3);
  def.walls = {box};
  def.gravity = Vec3(0.5, 0, -9.81);
  def.drag = drag;
  def.grain_grain.friction = def.grain_wall.friction = 0.4;
  def = resolve_scene(def).def;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (ParticleDef& p : def.particles) {
    p.velocity = Vec3(u(rng), u(rng), u(rng));
    p.angular_velocity = 30.0 * Vec3(u(rng), u(rng), u(rng));
  }
  return def;
}
}  // namespace

TEST_CASE("step sums: the separate passes' energies to rounding, the same trajectory", "[psy][energy]") {
  for (double drag : {0.0, 0.02}) {
    const SceneDef def = falling_grains(drag);
    World with(def), without(def);
    with.keep_step_sums(true);
    CHECK_FALSE(with.step_sums());  // none before the first step
    for (int s = 0; s < 200; ++s) {
      with.step();
      without.step();
    }
    const std::optional<World::StepSums> sums = with.step_sums();
    REQUIRE(sums);
    CHECK_FALSE(sums->suspect);
    CHECK_FALSE(without.step_sums());
    INFO("drag " << drag);
    // different orders of about 1500 additions of positive terms: relative 1e-13 is ~1000 ulp
    CHECK(sums->kinetic == Approx(with.kinetic_energy()).epsilon(1e-13));
    CHECK(sums->potential == Approx(with.potential_energy()).epsilon(1e-13));
    CHECK(sums->verlet_shadow == Approx(verlet_shadow_term(with.particle_snapshot(), with.dt())).epsilon(1e-13));
    CHECK(sums->kinetic > 0.0);
    CHECK(sums->verlet_shadow > 0.0);
    // kept sums change no bit of the state
    const ParticleStore a = with.particle_snapshot(), b = without.particle_snapshot();
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(a.position[i] == b.position[i]);
      CHECK(a.velocity[i] == b.velocity[i]);
      CHECK(a.angular_velocity[i] == b.angular_velocity[i]);
    }
    CHECK(with.dissipated_energy() == without.dissipated_energy());
    CHECK_FALSE(with.runaway_particle());
  }
}

TEST_CASE("step sums: a grain past its radius per step or a non-finite state is found", "[psy][energy]") {
  SceneDef def = falling_grains(0.0);
  def.dt = 1e-5;
  // grain 1200 (in the second chunk) at r / dt: |v| dt = 1.01 r
  def.particles[1200].velocity = Vec3(0, 1.01 * def.particles[1200].radius / def.dt, 0);
  World w(def);
  w.keep_step_sums(true);
  w.step();
  REQUIRE(w.step_sums());
  CHECK(w.step_sums()->suspect);
  const std::optional<std::string> problem = w.runaway_particle();
  REQUIRE(problem);
  CHECK(problem->find("particle 1200 moved") != std::string::npos);

  def = falling_grains(0.0);
  def.particles[5].angular_velocity.x() = std::numeric_limits<double>::quiet_NaN();
  World nan(def);
  nan.keep_step_sums(true);
  nan.step();
  REQUIRE(nan.step_sums());
  CHECK(nan.step_sums()->suspect);
  REQUIRE(nan.runaway_particle());
  CHECK(nan.runaway_particle()->find("particle 5 has a non-finite") != std::string::npos);
  // without the sums the same scan finds the same grain
  World scan(def);
  scan.step();
  REQUIRE(scan.runaway_particle());
  CHECK(*scan.runaway_particle() == *nan.runaway_particle());
}

TEST_CASE("step sums: energies on the due steps only, the health flag on every step", "[psy][energy]") {
  const SceneDef def = falling_grains(0.0);
  World every(def), sparse(def);
  every.keep_step_sums(true);
  sparse.keep_step_sums(true, 10);
  for (int s = 1; s <= 20; ++s) {
    every.step();
    sparse.step();
    INFO("step " << s);
    REQUIRE(every.step_sums());
    CHECK(sparse.step_sums().has_value() == (s % 10 == 0));
    if (s % 10 == 0) {  // the same pass, so the same bits
      CHECK(sparse.step_sums()->kinetic == every.step_sums()->kinetic);
      CHECK(sparse.step_sums()->potential == every.step_sums()->potential);
      CHECK(sparse.step_sums()->verlet_shadow == every.step_sums()->verlet_shadow);
    }
    CHECK_FALSE(sparse.runaway_particle());
  }
  CHECK(sparse.particle_snapshot().velocity[700] == every.particle_snapshot().velocity[700]);
  CHECK_THROWS_AS(sparse.keep_step_sums(true, 0), std::invalid_argument);

  // a grain past its radius per step between two due steps: flagged, and found
  SceneDef fast = def;
  fast.dt = 1e-5;
  fast.particles[1200].velocity = Vec3(0, 1.01 * fast.particles[1200].radius / fast.dt, 0);
  World w(fast);
  w.keep_step_sums(true, 10);
  w.step();
  CHECK_FALSE(w.step_sums());
  const std::optional<std::string> problem = w.runaway_particle();
  REQUIRE(problem);
  CHECK(problem->find("particle 1200 moved") != std::string::npos);
}
