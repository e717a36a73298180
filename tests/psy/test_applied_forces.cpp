// World::set_applied_forces: a constant force F on a free grain gives the closed form
//   x(t) = x0 + v0 t + F t^2 / (2 m),   v(t) = v0 + F t / m,
// which velocity-Verlet integrates exactly (the force acts from the moment it is set), its work
// F . (x - x0) equals the change of kinetic energy, and forces that are never set, or set to
// zero, leave the run's bits as they were.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "psy/state_archive.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {

// Two grains far apart (no contact), no gravity, fixed step.
SceneDef free_grains() {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  def.particles = {psy_test::particle(Vec3(0, 0, 0), Vec3(0.3, 0, -0.1), 0.002),
                   psy_test::particle(Vec3(1, 0, 0), Vec3(0, 0.2, 0), 0.003)};
  def.dt = 1e-4;
  return def;
}

}  // namespace

TEST_CASE("a constant applied force follows the closed form and books its work", "[applied_forces]") {
  World world(free_grains());
  const std::vector<Vec3> forces = {Vec3(2e-3, -1e-3, 5e-4), Vec3(0, 0, 0)};
  world.set_applied_forces(forces);
  const ParticleStore p0 = world.particle_snapshot();
  const Vec3 x0 = p0.position[0], v0 = p0.velocity[0];
  const double m = p0.mass[0];
  const double kinetic0 = world.kinetic_energy();
  for (int s = 0; s < 1000; ++s) world.step();
  const double t = world.time();
  const ParticleStore p = world.particle_snapshot();
  const Vec3 x = x0 + v0 * t + 0.5 * forces[0] / m * t * t;
  const Vec3 v = v0 + forces[0] / m * t;
  CHECK((p.position[0] - x).norm() <= 1e-12 * x.norm());
  CHECK((p.velocity[0] - v).norm() <= 1e-12 * v.norm());
  CHECK((p.position[1] - Vec3(1, 0.2 * t, 0)).norm() <= 1e-14);  // the other grain is not pushed
  const double work = forces[0].dot(p.position[0] - x0);
  CHECK(world.applied_work() == Approx(work).epsilon(1e-11));
  CHECK(world.kinetic_energy() - kinetic0 == Approx(work).epsilon(1e-9));
}

TEST_CASE("applied forces removed stop pushing; zero forces change no bit", "[applied_forces]") {
  World pushed(free_grains()), plain(free_grains()), zero(free_grains());
  pushed.set_applied_forces(std::vector<Vec3>{Vec3(1e-3, 0, 0), Vec3(0, 0, 1e-3)});
  zero.set_applied_forces(std::vector<Vec3>(2, Vec3::Zero()));
  for (int s = 0; s < 100; ++s) pushed.step(), plain.step(), zero.step();
  pushed.set_applied_forces({});
  const Vec3 v = pushed.particle_snapshot().velocity[1];
  for (int s = 0; s < 100; ++s) pushed.step(), plain.step(), zero.step();
  CHECK(pushed.particle_snapshot().velocity[1] == v);
  const ParticleStore z = zero.particle_snapshot(), p = plain.particle_snapshot();
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(z.position[i] == p.position[i]);
    CHECK(z.velocity[i] == p.velocity[i]);
  }
  CHECK(zero.applied_work() == 0.0);
}

TEST_CASE("applied forces and their work survive a checkpoint", "[applied_forces]") {
  World a(free_grains()), b(free_grains());
  a.set_applied_forces(std::vector<Vec3>{Vec3(1e-3, 2e-3, 0), Vec3(0, 0, -1e-3)});
  for (int s = 0; s < 50; ++s) a.step();
  StateArchive saved;
  a.save_state(saved);
  b.restore_state(saved);
  for (int s = 0; s < 50; ++s) a.step(), b.step();
  CHECK(b.particle_snapshot().position[0] == a.particle_snapshot().position[0]);
  CHECK(b.particle_snapshot().velocity[1] == a.particle_snapshot().velocity[1]);
  CHECK(b.applied_work() == a.applied_work());
}
