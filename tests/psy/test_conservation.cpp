// Conservation: energy of an elastic frictionless many-particle box, momentum in pair
// interactions, and the trajectory's independence of the thread count.
#include <catch2/catch.hpp>
#include <omp.h>

#include <array>
#include <cmath>
#include <random>

#include "psy/scene_setup.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {
// N grains (RSA) in a closed unit-ish box with random velocities of 1 m/s scale.
SceneDef gas_in_box(int count, unsigned seed) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  GenerateDef g;
  g.region_min = Vec3::Zero();
  g.region_max = Vec3(0.2, 0.2, 0.2);
  g.count = count;
  g.radius_mean = 0.008;
  g.radius_std = 0.001;
  g.seed = seed;
  def.generate = g;
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3::Zero();
  box.max = Vec3(0.2, 0.2, 0.2);
  def.walls = {box};
  return def;
}

void randomise_velocities(SceneDef& def, unsigned seed) {
  def = resolve_scene(def).def;  // the generated particles listed
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (ParticleDef& p : def.particles) {
    p.velocity = Vec3(u(rng), u(rng), u(rng));
    p.angular_velocity = Vec3(u(rng), u(rng), u(rng)) * 50.0;
  }
}
}  // namespace

// Elastic, frictionless: E = kinetic + gravity + Hertz elastic energy is conserved up to the
// O(dt^2) error of velocity-Verlet, which is bounded (no drift). Measured at dt = t_c/20
// (Eq. 37): max |E - E0|/E0 = 1.6e-5 over 0.05 s (~25k contact-steps), 2.9e-6 at dt/2,
// 9.2e-7 at dt/4. Asserted: below 1e-4, and at least 3x smaller at dt/2 (4x for O(dt^2);
// single worst samples scatter around that).
TEST_CASE("energy conservation of an elastic frictionless box", "[psy][conservation]") {
  SceneDef def = gas_in_box(300, 3);
  def.gravity = Vec3(0, 0, -9.81);
  def.dt = 0.0;  // auto
  randomise_velocities(def, 5);
  auto max_error = [&](double dt_scale, double& dt_used) {
    SceneDef d = def;
    d.dt = World(def).dt() * dt_scale;
    dt_used = d.dt;
    World w(d);
    const double e0 = w.kinetic_energy() + w.potential_energy() + w.contact_energy();
    double worst = 0.0;
    while (w.time() < 0.05) {
      w.step();
      const double e = w.kinetic_energy() + w.potential_energy() + w.contact_energy();
      worst = std::max(worst, std::abs(e - e0) / e0);
    }
    return worst;
  };
  double dt1 = 0, dt2 = 0;
  const double err1 = max_error(1.0, dt1);
  const double err2 = max_error(0.5, dt2);
  INFO("dt " << dt1 << " error " << err1 << "; dt " << dt2 << " error " << err2);
  CHECK(err1 < 1e-4);
  CHECK(err1 / err2 > 3.0);
}

// Pair forces are applied as +f and -f, so sum m v changes only by round-off even with
// damping, friction and stick-slip history (no walls, no gravity).
TEST_CASE("momentum conservation in pair interactions", "[psy][conservation]") {
  SceneDef def = gas_in_box(300, 4);
  def.walls.clear();
  def.grain_grain.damping_ratio = 0.3;
  def.grain_grain.friction = 0.4;
  def.grain_grain.tangential = GENERATE(TangentialLaw::sliding, TangentialLaw::stick_slip);
  randomise_velocities(def, 6);
  // Point the grains at each other so that many collide.
  for (ParticleDef& p : def.particles) p.velocity += -10.0 * (p.position - Vec3::Constant(0.1));
  World w(def);
  const Vec3 q0 = w.linear_momentum();
  double scale = 0.0;
  const ParticleStore p0 = w.particle_snapshot();
  for (std::size_t i = 0; i < p0.size(); ++i) scale += p0.mass[i] * p0.velocity[i].norm();
  std::size_t contacts = 0;
  for (int s = 0; s < 2000; ++s) {
    w.step();
    contacts = std::max(contacts, w.pair_contacts());
  }
  CHECK(contacts > 50);
  CHECK((w.linear_momentum() - q0).norm() < 1e-13 * scale * 2000);
}

// Every per-pair and per-particle result is computed by one thread with the same arithmetic
// and summed in the fixed pair-list order (pair_blocks.hpp), so 1, 2 and 3 threads agree to the
// bit. The gas is generated in random order: about half its pairs join two blocks (the halo).
TEST_CASE("same trajectory with 1, 2 and 3 threads, to the bit", "[psy][conservation]") {
  SceneDef def = gas_in_box(3000, 8);  // above the serial threshold of every loop
  def.generate->region_max = Vec3(0.27, 0.27, 0.27);  // solid fraction ~0.33
  def.walls[0].max = Vec3(0.27, 0.27, 0.27);
  def.neighbor_skin = 0.004;
  def.gravity = Vec3(0, 0, -9.81);
  def.grain_grain.friction = def.grain_wall.friction = 0.3;
  def.grain_grain.damping_ratio = def.grain_wall.damping_ratio = 0.2;
  def.grain_grain.tangential = def.grain_wall.tangential = TangentialLaw::stick_slip;
  randomise_velocities(def, 9);
  std::size_t pairs = 0;
  std::array<double, 3> dissipated{}, wall_work{};
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    World w(def);
    for (int s = 0; s < 300; ++s) w.step();
    pairs = w.neighbors().size();
    dissipated[threads - 1] = w.dissipated_energy();
    wall_work[threads - 1] = w.wall_work();
    return w.particle_snapshot();
  };
  const int saved = omp_get_max_threads();
  const ParticleStore a = run(1), b = run(2), c = run(3);
  omp_set_num_threads(saved);
  CHECK(dissipated[0] > 0.0);
  CHECK(dissipated[0] == dissipated[1]);
  CHECK(dissipated[0] == dissipated[2]);
  CHECK(wall_work[0] == wall_work[1]);
  CHECK(wall_work[0] == wall_work[2]);
  // Above 2048 pairs the threaded runs take the owner-computes blocks, the 1-thread run the
  // plain loop: the test covers both and their agreement (3 threads: a middle block with halo
  // pairs on both sides).
  REQUIRE(pairs > 2048);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() == c.size());
  bool same = true;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const ParticleStore* o : {&b, &c})
      same = same && a.position[i] == o->position[i] && a.velocity[i] == o->velocity[i] &&
             a.angular_velocity[i] == o->angular_velocity[i];
  CHECK(same);
}
