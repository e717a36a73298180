// Walls (planes, boxes, prescribed motion), dt "auto" from Eq. (37), particle generation and
// the stage sequence.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "psy/generate.hpp"
#include "psy/time_step.hpp"
#include "psy/walls.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

TEST_CASE("box walls expand to inner planes, open faces left out", "[psy][walls]") {
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3(-1, -2, -3);
  box.max = Vec3(1, 2, 3);
  box.open = {"+z"};
  const std::vector<PlaneWall> planes = expand_walls({box});
  REQUIRE(planes.size() == 5);
  CHECK(plane_distance(planes[0], Vec3(0, 0, 0), 0.0) == Approx(1.0));  // -x face
  CHECK(plane_distance(planes[1], Vec3(0.5, 0, 0), 0.0) == Approx(0.5));  // +x face
  CHECK(planes[4].normal == Vec3(0, 0, 1));  // -z floor points up
  box.open = {"+w"};
  CHECK_THROWS(expand_walls({box}));
}

TEST_CASE("prescribed wall motion: velocity is the derivative of the offset", "[psy][walls]") {
  MotionDef m;
  m.type = MotionDef::Type::sine;
  m.amplitude = Vec3(0, 0, 0.001);
  m.frequency = 50.0;
  const double t = 0.0031, h = 1e-7;
  CHECK(wall_offset(m, t).z() == Approx(0.001 * std::sin(2 * std::numbers::pi * 50 * t)));
  CHECK(wall_velocity(m, t).z() ==
        Approx((wall_offset(m, t + h).z() - wall_offset(m, t - h).z()) / (2 * h)).epsilon(1e-7));
  m.type = MotionDef::Type::linear;
  m.velocity = Vec3(1, 2, 3);
  CHECK(wall_offset(m, 2.0) == Vec3(2, 4, 6));
}

// A floor rising at v_w hits a resting sphere (no gravity, elastic): in the wall's frame the
// sphere arrives at -v_w and leaves at +v_w, so it ends at 2 v_w (wall mass infinite).
TEST_CASE("moving wall launches a sphere at twice its speed", "[psy][walls]") {
  SceneDef def;
  def.materials = {psy_test::material(1e8, 0.3, 2500)};
  def.particles = {psy_test::particle(Vec3(0, 0, 0.011), Vec3::Zero(), 0.01)};
  WallDef floor = psy_test::floor_wall();
  floor.motion.type = MotionDef::Type::linear;
  floor.motion.velocity = Vec3(0, 0, 0.5);
  def.walls = {floor};
  def.dt = 1e-6;  // t_c ~ 2e-4 s at 0.5 m/s: 200 steps per contact
  World w(def);
  while (w.time() < 0.01) w.step();
  CHECK(w.particle_snapshot().velocity[0].z() == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("dt auto is t_c/20 of Eq. 37 for the stiffest pair", "[psy][time_step]") {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500), psy_test::material(2e11, 0.3, 7800)};
  def.materials[1].name = "steel";
  def.particles = {psy_test::particle(Vec3(0, 0, 0.1), Vec3::Zero(), 0.005),
                   psy_test::particle(Vec3(0, 0, 0.2), Vec3::Zero(), 0.002)};
  def.particles[1].material = 1;
  def.walls = {psy_test::floor_wall()};
  def.impact_velocity = 2.0;
  const TimeStepChoice c = choose_time_step(def, impact_speed(def));
  // Stiffest: the small steel grain on the rigid wall.
  const double m = psy_test::sphere_mass(0.002, 7800);
  const double tc = 2.87 * std::pow(m * m / (0.002 * std::pow(2e11 / 0.91, 2) * 2.0), 0.2);
  CHECK(c.dt == Approx(tc / 20).epsilon(1e-12));
  CHECK(c.reason.find("Eq. (37)") != std::string::npos);
  CHECK(c.reason.find("wall") != std::string::npos);
  // Estimated v_rel: free fall over the 0.2 m from the floor to the highest grain.
  def.impact_velocity = 0.0;
  def.gravity = Vec3(0, 0, -9.81);
  const double v = std::sqrt(2 * 9.81 * 0.2);
  CHECK(choose_time_step(def, impact_speed(def)).dt ==
        Approx(2.87 * std::pow(m * m / (0.002 * std::pow(2e11 / 0.91, 2) * v), 0.2) / 20)
            .epsilon(1e-12));
  // Given dt wins, and the world reports the reason.
  def.dt = 1e-6;
  World w(def);
  CHECK(w.dt() == 1e-6);
  CHECK(w.dt_reason().find("given") != std::string::npos);
}

TEST_CASE("random sequential addition: count, no overlap, inside the region", "[psy][generate]") {
  GenerateDef g = psy_test::generator(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.2), 0.004, 0.0008, 42);
  g.packing_fraction = 0.3;
  const std::vector<ParticleDef> ps = generate_particles(g);
  double volume = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const ParticleDef& p = ps[i];
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius, 3);
    REQUIRE(std::abs(p.radius - 0.004) <= 3 * 0.0008 + 1e-15);
    REQUIRE(((p.position.array() - p.radius) >= g.region_min.array()).all());
    REQUIRE(((p.position.array() + p.radius) <= g.region_max.array()).all());
    for (std::size_t j = 0; j < i; ++j)
      REQUIRE((ps[j].position - p.position).norm() >= ps[j].radius + p.radius);
  }
  // Stops at the first particle that reaches the target: within one particle volume.
  CHECK(volume / 0.002 == Approx(0.3).margin(4.0 / 3.0 * std::numbers::pi * 0.0064 * 0.0064 * 0.0064 / 0.002));
  // Deterministic for the seed.
  CHECK(generate_particles(g)[17].position == ps[17].position);
  g.packing_fraction = 0.0;
  g.count = 25;
  CHECK(generate_particles(g).size() == 25);
}

TEST_CASE("a step runs the named stages in their fixed order", "[psy][world]") {
  CHECK(std::string(stage_name(step_stages.front())) == "opening_kick");
  CHECK(std::string(stage_name(step_stages.back())) == "closing_kick");
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  def.particles = {psy_test::particle(Vec3::Zero(), Vec3::Zero(), 0.01)};
  def.dt = 1e-4;
  World w(def);
  w.step();
  for (Stage s : step_stages) CHECK(w.stage_seconds(s) >= 0.0);
  CHECK(w.steps() == 1);
  CHECK(w.time() == 1e-4);
}
