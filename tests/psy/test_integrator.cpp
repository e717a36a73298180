// The time integrator: order (gravity + drag vs closed form), terminal velocity, the
// stability limit of velocity-Verlet, and the rotation-vector update.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "psy/integrator.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {
// Free particle under gravity and linear drag c (Eq. 4), v(0) = 0:
//   v(t) = v_T (1 - exp(-t/tau)),  x(t) = v_T (t - tau (1 - exp(-t/tau))),
// with tau = m / c and v_T = g tau.
SceneDef falling_in_fluid(double c, double dt) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  def.particles = {psy_test::particle(Vec3::Zero(), Vec3::Zero(), 0.01)};
  def.gravity = Vec3(0, 0, -9.81);
  def.drag = c;
  def.dt = dt;
  return def;
}

double position_error(double dt, double c, double tau) {
  World w(falling_in_fluid(c, dt));
  const long n = std::lround(tau / dt);
  for (long s = 0; s < n; ++s) w.step();
  const double t = w.time();
  const double exact = -9.81 * tau * (t - tau * (1 - std::exp(-t / tau)));
  return std::abs(w.particle_snapshot().position[0].z() - exact);
}
}  // namespace

TEST_CASE("terminal velocity under drag", "[psy][integrator]") {
  const double m = psy_test::sphere_mass(0.01, 2500), c = 0.005;
  const double tau = m / c;
  World w(falling_in_fluid(c, tau / 100));
  for (int s = 0; s < 1500; ++s) w.step();  // 15 tau: exp(-15) = 3e-7
  CHECK(w.particle_snapshot().velocity[0].z() == Approx(-m * 9.81 / c).epsilon(1e-5));
}

// Second order: the global error at t = tau scales as dt^2, ratio 4 per halving (3.8-4.2
// allows the O(dt^3) remainder at these step counts).
TEST_CASE("integrator is second order (gravity + drag)", "[psy][integrator]") {
  const double m = psy_test::sphere_mass(0.01, 2500), c = 0.005;
  const double tau = m / c;
  const double e1 = position_error(tau / 20, c, tau);
  const double e2 = position_error(tau / 40, c, tau);
  const double e3 = position_error(tau / 80, c, tau);
  CHECK(e1 / e2 == Approx(4.0).margin(0.2));
  CHECK(e2 / e3 == Approx(4.0).margin(0.2));
}

// Velocity-Verlet on x'' = -w^2 x is stable iff w dt < 2: the amplitude stays bounded by
// A / sqrt(1 - (w dt / 2)^2) below the limit, and grows geometrically above it.
TEST_CASE("velocity-Verlet stability limit w dt < 2", "[psy][integrator]") {
  auto amplitude_after = [](double w_dt) {
    ParticleStore p;
    p.add(Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), 1.0, 1.0, 0);
    const double m = p.mass[0], k = m;  // w = 1 rad/s
    const double dt = w_dt;
    p.force[0] = -k * p.position[0];
    double peak = 0.0;
    for (int s = 0; s < 2000; ++s) {
      kick_half(p, dt, 0, 1);
      drift(p, dt, 0, 1);
      p.force[0] = -k * p.position[0];
      kick_half(p, dt, 0, 1);
      peak = std::max(peak, p.position[0].norm());
    }
    return peak;
  };
  CHECK(amplitude_after(1.9) < 1.0 / std::sqrt(1 - 0.95 * 0.95) * 1.001);
  CHECK(amplitude_after(2.05) > 1e10);
}

TEST_CASE("rotation vector update composes the increments", "[psy][integrator]") {
  // Collinear increments add.
  const Vec3 a(0.3, 0.0, 0.0);
  CHECK(compose_rotation(a, Vec3(0.2, 0, 0)).isApprox(Vec3(0.5, 0, 0), 1e-14));
  // Non-collinear: R(result) = R(increment) R(total).
  const Vec3 b(0.0, 0.4, 0.1);
  const Vec3 c = compose_rotation(a, b);
  auto R = [](const Vec3& v) {
    return Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  };
  CHECK((R(c) - R(b) * R(a)).norm() < 1e-14);
  // A free sphere spinning at constant omega: alpha(t) = omega t (mod 2 pi).
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  def.particles = {psy_test::particle(Vec3::Zero(), Vec3::Zero(), 0.01)};
  def.particles[0].angular_velocity = Vec3(0, 0, 2.0);
  def.dt = 1e-3;
  def.track_orientation = true;
  World w(def);
  for (int s = 0; s < 1000; ++s) w.step();
  CHECK(w.particle_snapshot().rotation(0).z() == Approx(2.0).epsilon(1e-12));
  CHECK(w.particle_snapshot().orientation[0].norm() == Approx(1.0).epsilon(1e-15));
  // Not asked for: not integrated, the trajectory the same.
  def.track_orientation = false;
  World plain(def);
  for (int s = 0; s < 1000; ++s) plain.step();
  CHECK(plain.particle_snapshot().orientation[0].coeffs() == Quat::Identity().coeffs());
  CHECK(plain.particle_snapshot().angular_velocity[0] == w.particle_snapshot().angular_velocity[0]);
}

// Without friction no contact law exerts a moment (Eq. 5, 7-12 act along the centre line), so
// omega stays as given and World skips its update; a host's moment turns the update back on.
TEST_CASE("frictionless grains keep their spin, and a host's moment turns the update on", "[psy]") {
  psy::SceneDef def;
  def.materials.push_back({"glass", 63e9, 0.23, 2500});
  for (int k = 0; k < 2; ++k) {
    psy::ParticleDef p;
    p.position = {0.0, 0.0, 0.0021 + 0.005 * k};
    p.velocity = {0.0, 0.0, -1.0 * k};
    p.angular_velocity = {10.0, -20.0, 30.0};
    p.radius = 0.002;
    def.particles.push_back(p);
  }
  def.walls.push_back(psy::WallDef{});
  def.gravity = {0.0, 0.0, -9.81};
  psy::World world(def);
  REQUIRE(world.spin_free());
  std::size_t contact_steps = 0;
  for (int s = 0; s < 4000; ++s) {
    world.step();
    contact_steps += world.pair_contacts() + world.wall_contacts();
  }
  CHECK(contact_steps > 20);  // both impacts resolved over several steps
  const psy::ParticleStore after = world.particle_snapshot();
  for (const psy::Vec3& w : after.angular_velocity) CHECK(w == psy::Vec3(10.0, -20.0, 30.0));
  const std::vector<psy::Vec3> forces(2, psy::Vec3::Zero());
  std::vector<psy::Vec3> moments(2, psy::Vec3::Zero());
  moments[1] = {0.0, 0.0, 1e-6};
  world.set_external_loads(forces, moments);
  CHECK_FALSE(world.spin_free());
  world.step();
  world.step();
  CHECK(world.particle_snapshot().angular_velocity[1].z() > 30.0);
  def.grain_wall.friction = 0.3;
  CHECK_FALSE(psy::World(def).spin_free());
}
