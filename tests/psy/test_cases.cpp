// The documented cases, read from their case.json, checking the metric their README promises.
#include <catch2/catch.hpp>
#include <cmath>

#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

// cases/03_bouncing_particle: first impact at sqrt(2 h / g) = 0.1428 s, rebound apex
// e^2 h = 0.025 m above the touching height (e = 0.5 from xi = 0.1967) in the limit dt -> 0.
// dt "auto" = t_c/20 (Eq. 37) resolves the contact with ~20 steps, which lowers e by ~1 %
// (0.4954 here; 0.2 % at 1000 steps per contact in test_impact.cpp), so the apex is within
// 2 e-error = 2 %; 3 % is asserted.
TEST_CASE("case 03: bouncing particle, first impact and apex", "[psy][cases]") {
  World w(psy_test::shipped_scene("cases/03_bouncing_particle/case.json"));  // dt auto
  double t_impact = 0.0, apex = 0.0;
  bool bounced = false;
  while (w.time() < 0.28) {
    w.step();
    const double z = w.particle_snapshot().position[0].z();
    if (t_impact == 0.0 && z < 0.01) t_impact = w.time();
    if (t_impact > 0.0 && w.particle_snapshot().velocity[0].z() > 0.0) bounced = true;
    if (bounced) apex = std::max(apex, z - 0.01);
  }
  CHECK(t_impact == Approx(std::sqrt(0.2 / 9.81)).epsilon(1e-3));
  CHECK(apex == Approx(0.025).epsilon(0.03));
}
