// Friction benchmarks: oblique impact in the sliding regime (Chung & Ooi test 6 style) and a
// sphere sliding into rolling on a plane, for both sliding-velocity choices and stick-slip.
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;
using psy_test::particle;

namespace {
constexpr double kR = 0.01, kRho = 2500.0, kE = 1e8, kNu = 0.3;

SceneDef sphere_on_floor(const Vec3& x, const Vec3& v, double mu, double xi,
                         SlidingVelocity sv, TangentialLaw law) {
  SceneDef def;
  def.materials = {psy_test::material(kE, kNu, kRho)};
  def.particles = {particle(x, v, kR)};
  def.walls = {psy_test::floor_wall()};
  def.grain_wall.friction = mu;
  def.grain_wall.damping_ratio = xi;
  def.grain_wall.sliding_velocity = sv;
  def.grain_wall.tangential = law;
  return def;
}
}  // namespace

// Rigid-body impulse theory, gross sliding throughout the contact: the tangential impulse is
// mu times the normal one, m (1 + e) v_n, so v_t' = v_t - mu (1 + e) v_n and
// omega' = r mu m (1 + e) v_n / j = 5/2 mu (1 + e) v_n / r (about the axis n x t).
// Sliding persists while v_t > 7/2 mu (1 + e) v_n. Elastic normal law (e = 1) keeps
// int |f_n| dt = int f_n dt exactly; 2000 steps per contact give 1e-4 accuracy.
TEST_CASE("oblique impact on a wall in the sliding regime", "[psy][friction]") {
  const SlidingVelocity sv = GENERATE(SlidingVelocity::contact_point, SlidingVelocity::centers);
  const double vn = 0.5, vt = 2.0, mu = 0.1;  // 7/2 mu (1+e) vn = 0.35 < vt
  SceneDef def = sphere_on_floor(Vec3(0, 0, kR + 1e-7), Vec3(vt, 0, -vn), mu, 0.0, sv,
                                 TangentialLaw::sliding);
  const double m = psy_test::sphere_mass(kR, kRho);
  const double E = kE / (1 - kNu * kNu);
  const double d = std::pow(15.0 * m * vn * vn / (16.0 * std::sqrt(kR) * E), 0.4);
  const double tc = 2.9432 * d / vn;
  def.dt = tc / 2000;
  World w(def);
  for (int s = 0; s < 3000; ++s) w.step();
  const ParticleStore p = w.particle_snapshot();
  REQUIRE(p.position[0].z() > kR);  // left the wall
  CHECK(p.velocity[0].z() == Approx(vn).epsilon(1e-4));
  CHECK(p.velocity[0].x() == Approx(vt - 2 * mu * vn).epsilon(1e-4));
  CHECK(p.angular_velocity[0].y() == Approx(2.5 * mu * 2 * vn / kR).epsilon(1e-4));
  CHECK(std::abs(p.angular_velocity[0].x()) + std::abs(p.angular_velocity[0].z()) < 1e-12);
}

// Stick-slip law in the same impact: the spring saturates within a few steps and the
// cap mu |f_n| then acts all along, so impulse theory holds to the pre-slip transient.
TEST_CASE("oblique impact, stick-slip law in gross sliding", "[psy][friction]") {
  const double vn = 0.5, vt = 2.0, mu = 0.1;
  SceneDef def = sphere_on_floor(Vec3(0, 0, kR + 1e-7), Vec3(vt, 0, -vn), mu, 0.0,
                                 SlidingVelocity::contact_point, TangentialLaw::stick_slip);
  def.dt = 2e-7;  // ~4000 steps per contact
  World w(def);
  while (w.particle_snapshot().position[0].z() < kR + 2e-7) w.step();  // until it has left the wall
  const ParticleStore p = w.particle_snapshot();
  CHECK(p.velocity[0].x() == Approx(vt - 2 * mu * vn).epsilon(1e-3));
  CHECK(p.angular_velocity[0].y() == Approx(2.5 * mu * 2 * vn / kR).epsilon(1e-3));
}

// Sliding sphere on a plane: v = v0 - mu g t, omega r = 5/2 mu g t, until the contact point
// sticks at t* = 2 v0 / (7 mu g) with v = 5/7 v0; it then rolls on without friction work.
// The regularised law must hold the rolling state without chatter (slip ~ 0, no NaN).
TEST_CASE("sphere sliding then rolling on a plane", "[psy][friction]") {
  const TangentialLaw law = GENERATE(TangentialLaw::sliding, TangentialLaw::stick_slip);
  const double v0 = 1.0, mu = 0.2, g = 9.81;
  const double m = psy_test::sphere_mass(kR, kRho);
  const double E = kE / (1 - kNu * kNu);
  const double rest = std::pow(m * g / (4.0 / 3.0 * std::sqrt(kR) * E), 2.0 / 3.0);
  SceneDef def = sphere_on_floor(Vec3(0, 0, kR - rest), Vec3(v0, 0, 0), mu, 0.7,
                                 SlidingVelocity::contact_point, law);
  def.gravity = Vec3(0, 0, -g);
  def.dt = 2e-5;
  World w(def);
  const double t_star = 2 * v0 / (7 * mu * g);
  while (w.time() < 0.5 * t_star) w.step();
  const ParticleStore p = w.particle_snapshot();
  // Mid-slide: the friction force is mu m g to the vertical oscillation's damping (<0.5 %).
  CHECK(p.velocity[0].x() == Approx(v0 - mu * g * w.time()).epsilon(5e-3));
  while (w.time() < 2.0 * t_star) w.step();
  const ParticleStore rolling = w.particle_snapshot();
  CHECK(rolling.velocity[0].x() == Approx(5.0 / 7.0 * v0).epsilon(2e-3));
  const double slip = rolling.velocity[0].x() - rolling.angular_velocity[0].y() * kR;
  CHECK(std::abs(slip) < 1e-5 * v0);
  CHECK(rolling.angular_velocity[0].allFinite());
}

// The paper's Eq. (15) uses centre velocities only: against a wall at rest it sees the
// centre's speed and never lets the sphere roll; the centre stops at t = v0 / (mu g)
// and the spin gained by then is 5/2 v0 / r.
TEST_CASE("sliding on a plane with the centres' sliding velocity (Eq. 15)", "[psy][friction]") {
  const double v0 = 1.0, mu = 0.2, g = 9.81;
  const double m = psy_test::sphere_mass(kR, kRho);
  const double E = kE / (1 - kNu * kNu);
  const double rest = std::pow(m * g / (4.0 / 3.0 * std::sqrt(kR) * E), 2.0 / 3.0);
  SceneDef def = sphere_on_floor(Vec3(0, 0, kR - rest), Vec3(v0, 0, 0), mu, 0.7,
                                 SlidingVelocity::centers, TangentialLaw::sliding);
  def.gravity = Vec3(0, 0, -g);
  def.dt = 2e-5;
  World w(def);
  const double t_stop = v0 / (mu * g);
  while (w.time() < 0.5 * t_stop) w.step();
  const ParticleStore p = w.particle_snapshot();
  CHECK(p.velocity[0].x() == Approx(v0 - mu * g * w.time()).epsilon(5e-3));
  while (w.time() < 1.5 * t_stop) w.step();
  const ParticleStore stopped = w.particle_snapshot();
  CHECK(std::abs(stopped.velocity[0].x()) < 1e-6);
  CHECK(stopped.angular_velocity[0].y() * kR == Approx(2.5 * v0).epsilon(5e-3));
}

// The stick-slip spring of a grain-wall contact lives with the grain's wall candidates, which
// are rebuilt with the Verlet list: its history must survive the rebuilds. A bead pressed on a
// rough floor (its weight applied as an external load) and pushed sideways with 0.3 m g
// (mu = 0.5; centre sliding velocity, so the friction moment only spins it) sticks. A far grain
// flying by forces a rebuild every ten steps; the bead must move exactly as without it (one
// build). Were the history dropped at a rebuild, the spring would restart from zero there.
TEST_CASE("grain-wall stick-slip history survives neighbour-list rebuilds", "[psy][friction]") {
  const double r = 0.005;
  auto run = [&](bool flyer) {
    SceneDef def = sphere_on_floor(Vec3(0, 0, r - 1e-6), Vec3::Zero(), 0.5, 0.2,
                                   SlidingVelocity::centers, TangentialLaw::stick_slip);
    def.particles[0].radius = r;
    def.particles.push_back(particle(Vec3(1.0, 0, 0.5), Vec3(0, flyer ? 5.0 : 0.0, 0), r));
    def.neighbor_skin = 0.001;
    def.dt = 1e-5;
    World w(def);
    const double m = w.particle_snapshot().mass[0];
    w.set_external_loads(std::vector<Vec3>{Vec3(0.3 * m * 9.81, 0, -m * 9.81), Vec3::Zero()},
                         std::vector<Vec3>(2, Vec3::Zero()));
    for (int s = 0; s < 5000; ++s) w.step();
    CHECK(w.wall_contacts() == 1);
    return std::pair(w.particle_snapshot().position[0], w.neighbors().builds());
  };
  const auto [still, builds_still] = run(false);
  const auto [moved, builds_moved] = run(true);
  INFO("rebuilds " << builds_moved << " and " << builds_still << ", bead at " << moved.x()
                   << " and " << still.x() << " m");
  CHECK(builds_still == 1);
  CHECK(builds_moved > 400);
  CHECK(std::abs(still.x()) < 1e-6);  // sticks: a few elastic displacements F / k_t ~ 0.3 um
  CHECK(moved == still);
}
