// Chung & Ooi (2011) style normal-impact benchmarks: Hertz contact duration, peak overlap and
// peak force for sphere-sphere and sphere-wall, and restitution vs damping ratio.
#include <catch2/catch.hpp>
#include <cmath>

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;
using psy_test::particle;

namespace {

struct ImpactResult {
  double duration = 0.0, peak_overlap = 0.0, peak_force = 0.0, rebound_speed = 0.0;
};

// Hertz theory (Johnson 1985): delta_max = (15 m* v^2 / (16 sqrt(r*) E*))^(2/5),
// F_max = 4/3 sqrt(r*) E* delta_max^(3/2), t_c = 2.9432 delta_max / v.
struct Hertz {
  double overlap, force, duration;
};
Hertz hertz_theory(double m, double r, double E, double v) {
  const double d = std::pow(15.0 * m * v * v / (16.0 * std::sqrt(r) * E), 0.4);
  return {d, 4.0 / 3.0 * std::sqrt(r) * E * std::pow(d, 1.5), 2.9432 * d / v};
}

// Runs the impact with dt = t_c / steps_per_contact and records overlap and force of
// particle 0 against the wall (wall = true) or particle 1.
ImpactResult run_impact(SceneDef def, bool wall, double tc, int steps_per_contact) {
  def.dt = tc / steps_per_contact;
  World w(def);
  ImpactResult out;
  bool touched = false;
  for (int s = 0; s < 4 * steps_per_contact; ++s) {
    w.step();
    const ParticleStore p = w.particle_snapshot();
    const double overlap = wall ? p.radius[0] - p.position[0].z()
                                : p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).norm();
    if (overlap > 0.0) {
      touched = true;
      out.duration += def.dt;
      out.peak_overlap = std::max(out.peak_overlap, overlap);
      out.peak_force = std::max(out.peak_force, p.force[0].norm());
    } else if (touched) {
      break;
    }
  }
  const ParticleStore p = w.particle_snapshot();
  out.rebound_speed = wall ? p.velocity[0].z() : (p.velocity[0] - p.velocity[1]).norm();
  return out;
}

SceneDef two_spheres(double v, double xi) {
  SceneDef def;
  def.materials = {psy_test::material(70e9, 0.3, 2700)};  // aluminium, Chung & Ooi test 2
  def.particles = {particle(Vec3(0, 0, 0), Vec3(0, 0, v / 2), 0.1),
                   particle(Vec3(0, 0, 0.2 + 1e-6), Vec3(0, 0, -v / 2), 0.1)};
  def.grain_grain.damping_ratio = xi;
  return def;
}

SceneDef sphere_on_wall(double v, double xi) {
  SceneDef def;
  def.materials = {psy_test::material(70e9, 0.3, 2700)};
  def.particles = {particle(Vec3(0, 0, 0.1 + 1e-6), Vec3(0, 0, -v), 0.1)};
  def.walls = {psy_test::floor_wall()};
  def.grain_wall.damping_ratio = xi;
  return def;
}

}  // namespace

// Tolerances: with 1000 steps per contact the duration is resolved to 0.1 %, and the sampled
// peaks fall within (pi/1000)^2/8 ~ 1e-6 of the true maxima; 1 % is the benchmark's criterion.
TEST_CASE("Hertz impact of two spheres", "[psy][impact]") {
  const double v = 0.2;  // Chung & Ooi test 2 speed range
  const double m = psy_test::sphere_mass(0.1, 2700);
  const double E = effective_modulus(70e9, 0.3, 70e9, 0.3);
  const Hertz h = hertz_theory(m / 2, 0.05, E, v);
  const ImpactResult r = run_impact(two_spheres(v, 0.0), false, h.duration, 1000);
  CHECK(r.duration == Approx(h.duration).epsilon(0.01));
  CHECK(r.peak_overlap == Approx(h.overlap).epsilon(0.01));
  CHECK(r.peak_force == Approx(h.force).epsilon(0.01));
  CHECK(r.rebound_speed == Approx(v).epsilon(1e-4));  // elastic
}

TEST_CASE("Hertz impact of a sphere on a rigid wall", "[psy][impact]") {
  const double v = 0.2;
  const double m = psy_test::sphere_mass(0.1, 2700);
  const Hertz h = hertz_theory(m, 0.1, rigid_wall_modulus(70e9, 0.3), v);
  const ImpactResult r = run_impact(sphere_on_wall(v, 0.0), true, h.duration, 1000);
  CHECK(r.duration == Approx(h.duration).epsilon(0.01));
  CHECK(r.peak_overlap == Approx(h.overlap).epsilon(0.01));
  CHECK(r.peak_force == Approx(h.force).epsilon(0.01));
  CHECK(r.rebound_speed == Approx(v).epsilon(1e-4));
}

// The delta^1/4 damping of Eq. (10) keeps Hertz's scale invariance: e depends on xi only, and
// with the tensile part kept e(xi) inverts xi = sqrt(5/6)|ln e| / sqrt(ln^2 e + pi^2) (errata).
// An RK4 integration of the same ODE at 2e5 steps per contact reproduces this to 3e-8, so the
// residual here is the integrator's O(dt^2) error at 1000 steps per contact (< 0.2 %).
TEST_CASE("restitution as a function of the damping ratio", "[psy][impact]") {
  const double e = GENERATE(0.3, 0.5, 0.7, 0.9);
  const double xi = damping_ratio_for_restitution(e);
  const double m = psy_test::sphere_mass(0.1, 2700);
  for (double v : {0.05, 2.0}) {  // independent of the impact velocity
    const Hertz h = hertz_theory(m, 0.1, rigid_wall_modulus(70e9, 0.3), v);
    const ImpactResult r = run_impact(sphere_on_wall(v, xi), true, h.duration, 1000);
    CHECK(r.rebound_speed / v == Approx(e).epsilon(0.002));
    const Hertz hp = hertz_theory(m / 2, 0.05, effective_modulus(70e9, 0.3, 70e9, 0.3), v);
    const ImpactResult rp = run_impact(two_spheres(v, xi), false, hp.duration, 1000);
    CHECK(rp.rebound_speed / v == Approx(e).epsilon(0.002));
  }
}
