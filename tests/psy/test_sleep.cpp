// Sleeping grains (psy/sleep.hpp): the automatic thresholds; a small bed that settles falls
// asleep and stays where it was; a grain dropped on it wakes it; the ledger stays balanced;
// checkpoints and thread counts give the same bits; before anything sleeps, sleep on and off
// take the same steps to the bit.
#include "psy/world.hpp"

#include <omp.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "scene_helpers.hpp"

using namespace psy;

namespace {

// 48 grains of two sizes in a 4 x 4 x 3 lattice, dropped 1 mm into an open box; friction and
// damping as the settling column's.
SceneDef small_bed(SleepDef::Mode mode) {
  SceneDef s;
  s.materials.push_back(psy_test::material(1e7, 0.3, 2500));
  s.gravity = Vec3(0, 0, -9.81);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        s.particles.push_back(psy_test::particle(
            Vec3(0.0055 + 0.0102 * i + 0.0004 * k, 0.0055 + 0.0102 * j, 0.006 + 0.0102 * k),
            Vec3::Zero(), (i + j + k) % 2 ? 0.005 : 0.0045));
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3(0, 0, 0);
  box.max = Vec3(0.042, 0.042, 0.2);
  box.open = {"+z"};
  s.walls.push_back(box);
  s.grain_grain.friction = 0.3;
  s.grain_grain.damping_ratio = 0.5;
  s.grain_wall = s.grain_grain;
  s.sleep.mode = mode;
  return s;
}

double ledger(const World& w, double potential0) {
  return w.kinetic_energy() + w.potential_energy() - potential0 + w.contact_energy() +
         w.dissipated_energy() - w.wall_work();
}

bool same_bits(const World& a, const World& b) {
  const ParticleStore p = a.particle_snapshot(), q = b.particle_snapshot();
  return std::memcmp(p.position.data(), q.position.data(), p.size() * sizeof(Vec3)) == 0 &&
         std::memcmp(p.velocity.data(), q.velocity.data(), p.size() * sizeof(Vec3)) == 0;
}

void run_to(World& w, double t) {
  while (w.time() < t) w.step();
}

}  // namespace

TEST_CASE("sleep: automatic thresholds from g, the grain size and dt, with their reasons", "[sleep]") {
  SleepScales s;
  s.gravity = 9.81, s.radius = 0.004, s.dt = 1e-5, s.grains = 100;
  CHECK_FALSE(choose_sleep_thresholds(SleepDef{}, s).enabled);  // off by default
  SleepDef automatic;
  automatic.mode = SleepDef::Mode::automatic;
  const SleepThresholds t = choose_sleep_thresholds(automatic, s);
  CHECK(t.enabled);
  CHECK(t.speed == Approx(0.05 * std::sqrt(9.81 * 0.004)).epsilon(1e-12));
  CHECK(t.acceleration == Approx(0.981).epsilon(1e-12));
  CHECK(t.wake_acceleration == Approx(5.0 * 0.981).epsilon(1e-12));  // the hysteresis
  CHECK(t.distance == 0.05);
  CHECK(t.time == Approx(2.0 * std::sqrt(2.0 * 0.004 / 9.81)).epsilon(1e-12));  // > 400 dt
  CHECK(t.check_steps == std::lround(t.time / 1e-5 / 10));
  CHECK(t.reason.find("0.05 sqrt(|g| r_mean)") != std::string::npos);
  CHECK(t.reason.find("creeps under Eq. 13-14") != std::string::npos);
  s.dt = 1e-3;  // 400 dt is the longer
  CHECK(choose_sleep_thresholds(automatic, s).time == Approx(0.4));
  SleepDef given;
  given.mode = SleepDef::Mode::on, given.speed = 0.5;
  const SleepThresholds g = choose_sleep_thresholds(given, s);
  CHECK(g.speed == 0.5);
  CHECK(g.reason.find("given in the case") != std::string::npos);
  SleepScales weightless = s;
  weightless.gravity = 0.0;
  CHECK_FALSE(choose_sleep_thresholds(automatic, weightless).enabled);
  SleepScales sticky = s;
  sticky.sliding_laws = false;
  CHECK_FALSE(choose_sleep_thresholds(automatic, sticky).enabled);
  given.speed = 0.0;
  CHECK_THROWS_AS(choose_sleep_thresholds(given, sticky), std::invalid_argument);
  SleepDef off;
  off.mode = SleepDef::Mode::off;
  CHECK_FALSE(choose_sleep_thresholds(off, s).enabled);
}

TEST_CASE("sleep: grains of a settling bed fall asleep and stay put, the ledger holds, and sleep on equals off until then", "[sleep]") {
  World on(small_bed(SleepDef::Mode::automatic)), off(small_bed(SleepDef::Mode::off));
  const double p0 = on.potential_energy(), e0 = ledger(on, p0);
  REQUIRE(on.sleep_thresholds().enabled);
  while (on.sleeping_grains() == 0 && on.time() < 1.0) {
    if (on.steps() % 200 == 0) REQUIRE(same_bits(on, off));  // nothing asleep: the same steps
    on.step();
    off.step();
  }
  run_to(on, 1.0);
  run_to(off, 1.0);
  CHECK(on.sleeping_grains() > 0);
  CHECK(on.grain_steps_asleep() > 0.0);
  // Sleepers do not move.
  const std::vector<unsigned char> asleep = on.asleep();
  const std::vector<Vec3> x = on.particle_snapshot().position;
  on.step();
  const std::vector<Vec3> moved = on.particle_snapshot().position;
  const std::vector<unsigned char> still_asleep = on.asleep();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (asleep[i] && still_asleep[i]) CHECK(moved[i] == x[i]);
  // The ledger: the kinetic energy dropped is booked as dissipated; the contact energy of the
  // frozen pairs still counts.
  const double scale = p0 - on.potential_energy();
  CHECK(std::abs(ledger(on, p0) - e0) < 1e-3 * scale);
}

// The bed's response to a grain that falls onto it from 2.5 cm once it has settled (the grain
// hovers until then, held by an applied force): the largest displacement of a bed grain and
// the energy dissipated, with sleep on (the bed asleep when it lands) and off.
struct DropResponse {
  double peak = 0.0, dissipated = 0.0;
  std::size_t asleep_before = 0, asleep_after_impact = 0;
};
DropResponse drop_response(SleepDef::Mode mode, int threads = 1) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  SceneDef s = small_bed(mode);
  s.particles.push_back(psy_test::particle(Vec3(0.0205, 0.0205, 0.065), Vec3::Zero(), 0.005));
  World w(s);
  const ParticleStore start = w.particle_snapshot();
  const std::size_t drop = start.size() - 1;
  std::vector<Vec3> hold(drop + 1, Vec3::Zero());
  hold[drop] = -start.mass[drop] * s.gravity;
  w.set_applied_forces(hold);
  run_to(w, 0.8);
  DropResponse r;
  r.asleep_before = w.sleeping_grains();
  const std::vector<Vec3> x0 = w.particle_snapshot().position;
  const double d0 = w.dissipated_energy();
  std::vector<Vec3> x;
  w.set_applied_forces({});
  while (w.time() < 1.0) {
    w.step();
    w.snapshot_field(&ParticleStore::position, x);
    for (std::size_t i = 0; i < drop; ++i) r.peak = std::max(r.peak, (x[i] - x0[i]).norm());
  }
  r.asleep_after_impact = w.sleeping_grains();
  r.dissipated = w.dissipated_energy() - d0;
  omp_set_num_threads(saved);
  return r;
}

TEST_CASE("sleep: a grain dropped onto the bed wakes the sleepers it reaches", "[sleep]") {
  const DropResponse on = drop_response(SleepDef::Mode::automatic), off = drop_response(SleepDef::Mode::off);
  CHECK(on.asleep_before > 0);
  CHECK(off.asleep_before == 0);
  // The response against sleep off is measured, not asserted here: the study script
  // (scripts/sleep_settling_study.py) gives the figures.
  INFO("peak " << on.peak << " vs " << off.peak << " m; dissipated " << on.dissipated << " vs " << off.dissipated << " J");
  CHECK(on.peak > 1e-4);  // the bed moves: its sleepers woke
  CHECK(off.peak > 1e-4);
}

TEST_CASE("sleep: restart from a checkpoint with sleepers, and 1 or 2 threads, give the same bits", "[sleep]") {
  World a(small_bed(SleepDef::Mode::automatic));
  run_to(a, 0.6);
  REQUIRE(a.sleeping_grains() > 0);
  StateArchive saved;
  a.save_state(saved);
  World b(small_bed(SleepDef::Mode::automatic));
  b.restore_state(saved);
  for (int k = 0; k < 3000; ++k) a.step(), b.step();
  CHECK(same_bits(a, b));
  CHECK(a.sleeping_grains() == b.sleeping_grains());
  CHECK(a.grain_steps_asleep() == b.grain_steps_asleep());
  CHECK(a.dissipated_energy() == b.dissipated_energy());
  // a checkpoint with sleepers is refused by a world with sleep off
  World c(small_bed(SleepDef::Mode::off));
  CHECK_THROWS_AS(c.restore_state(saved), std::invalid_argument);
  // thread counts: the drop scene on 1 and 2 threads
  const DropResponse one = drop_response(SleepDef::Mode::automatic, 1), two = drop_response(SleepDef::Mode::automatic, 2);
  CHECK(one.peak == two.peak);
  CHECK(one.dissipated == two.dissipated);
}
