// World::dissipated_energy() and World::wall_work(): with them the grains' energy balance
//   kinetic + potential + contact + dissipated - wall_work = E0
// holds with damping, friction and moving walls. The ledger books the loads of each step at
// the full-step velocities, which makes the kinetic part of the balance exact (integrator.hpp);
// what is left is velocity-Verlet's O(dt^2) error on the Hertz springs, bounded, as in the
// elastic box of test_conservation.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {

double balance(const World& w) {
  return w.kinetic_energy() + w.potential_energy() + w.contact_energy() + w.dissipated_energy() -
         w.wall_work();
}

// Largest |balance - E0| over `steps` steps, relative to `scale`.
double worst_balance_error(World& w, int steps, double scale) {
  const double e0 = balance(w);
  double worst = 0.0;
  for (int s = 0; s < steps; ++s) {
    w.step();
    worst = std::max(worst, std::abs(balance(w) - e0) / scale);
  }
  return worst;
}

// A bead of 5 mm dropped from 2 cm with sideways speed and spin onto a damped, rough floor.
SceneDef bouncing_bead(TangentialLaw law, double dt) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500)};
  def.gravity = Vec3(0, 0, -9.81);
  def.walls = {psy_test::floor_wall()};
  def.grain_wall.damping_ratio = damping_ratio_for_restitution(0.6);
  def.grain_wall.friction = 0.3;
  def.grain_wall.tangential = law;
  ParticleDef p = psy_test::particle(Vec3(0, 0, 0.025), Vec3(0.4, 0.1, 0), 0.005);
  p.angular_velocity = Vec3(0, 30, 5);
  def.particles = {p};
  def.dt = dt;
  return def;
}

}  // namespace

// The bead loses about two thirds of its energy in 0.3 s (several bounces, then rolling).
// Measured error of the balance, relative to the energy dissipated, at dt = 2e-5 s (~t_c/40):
// sliding 6e-4, stick-slip 5e-4; both fall ~4x at dt/2 (O(dt^2)). Asserted: below 3e-3 and
// at least 3x smaller at dt/2. Without the ledger the error would be the dissipated energy.
TEST_CASE("damped rough bouncing bead: energy lost = dissipated", "[psy][energy]") {
  const TangentialLaw law = GENERATE(TangentialLaw::sliding, TangentialLaw::stick_slip);
  const double dt = 2e-5, t_end = 0.3;
  World coarse(bouncing_bead(law, dt)), fine(bouncing_bead(law, dt / 2));
  const double e0 = balance(coarse);
  const double err_coarse = worst_balance_error(coarse, static_cast<int>(t_end / dt), 1.0);
  const double err_fine = worst_balance_error(fine, static_cast<int>(2 * t_end / dt), 1.0);
  const double lost = coarse.dissipated_energy();
  INFO("law " << static_cast<int>(law) << ": E0 " << e0 << " J, dissipated " << lost << " J, error " << err_coarse << " / " << err_fine);
  CHECK(lost > 0.5 * (e0 - coarse.potential_energy()));
  CHECK(coarse.wall_work() == 0.0);
  CHECK(err_coarse < 3e-3 * lost);
  CHECK(err_fine * 3.0 < err_coarse);
}

// A bead resting on a floor that shakes vertically (2 mm at 20 Hz, peak 0.25 m/s, below 1 g
// of acceleration so the bead stays on it) while the bead slides on it: the floor's work goes
// into the bead's energy and the dissipation. Measured: wall work ~1e-5 J per period, error
// of the balance relative to the summed |wall work| + dissipated below 1e-4 at dt = 2e-5 s.
TEST_CASE("bead on a shaken rough floor: wall work closes the balance", "[psy][energy]") {
  SceneDef def = bouncing_bead(TangentialLaw::sliding, 2e-5);
  def.particles[0].position = Vec3(0, 0, 0.005 - 1e-6);
  def.particles[0].velocity = Vec3(0.3, 0, 0);
  def.particles[0].angular_velocity = Vec3::Zero();
  def.walls[0].motion.type = MotionDef::Type::sine;
  def.walls[0].motion.amplitude = Vec3(0, 0, 0.002);
  def.walls[0].motion.frequency = 20.0;
  World w(def);
  const double e0 = balance(w);
  double worst = 0.0, max_work = 0.0;
  for (int s = 0; s < 5000; ++s) {  // 0.1 s: two periods
    w.step();
    worst = std::max(worst, std::abs(balance(w) - e0));
    max_work = std::max(max_work, std::abs(w.wall_work()));
  }
  const double scale = max_work + w.dissipated_energy();
  INFO("wall work up to " << max_work << " J, dissipated " << w.dissipated_energy()
                          << " J, error " << worst << " J");
  CHECK(max_work > 1e-6);
  CHECK(w.dissipated_energy() > 0.0);
  CHECK(worst < 1e-3 * scale);
}
