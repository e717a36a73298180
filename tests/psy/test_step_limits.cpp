// The step limits of the report (psy/step_limits.hpp) and the modified energy the energy guard
// checks (psy::verlet_shadow_term).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "psy/integrator.hpp"
#include "psy/step_limits.hpp"
#include "psy/time_step.hpp"
#include "scene_helpers.hpp"

using namespace psy;

TEST_CASE("damped velocity-Verlet limit 2 (sqrt(1 + xi^2) - xi)", "[psy][step_limits]") {
  CHECK(verlet_stability_limit(0.0) == Approx(2.0));
  CHECK(verlet_stability_limit(0.3) == Approx(1.48806).epsilon(1e-5));
  // Linear oscillator, dashpot at the half-step velocity (as psy's pair forces): bounded just
  // below the limit, growing just above it.
  auto amplitude_after = [](double xi, double w_dt) {
    ParticleStore p;
    p.add(Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), 1.0, 1.0, 0);
    const double m = p.mass[0], k = m, c = 2.0 * xi * std::sqrt(k * m);  // w = 1 rad/s
    p.force[0] = -k * p.position[0];
    double peak = 0.0;
    for (int s = 0; s < 4000; ++s) {
      kick_half(p, w_dt, 0, 1);
      drift(p, w_dt, 0, 1);
      p.force[0] = -k * p.position[0] - c * p.velocity[0];  // v_(n+1/2)
      kick_half(p, w_dt, 0, 1);
      peak = std::max(peak, p.position[0].norm());
    }
    return peak;
  };
  for (double xi : {0.0, 0.3}) {
    const double limit = verlet_stability_limit(xi);
    CHECK(amplitude_after(xi, 0.99 * limit) < 1e3);
    CHECK(amplitude_after(xi, 1.01 * limit) > 1e6);
  }
}

TEST_CASE("Hertz stiffness limit is 0.496 t_c of Eq. (37) undamped", "[psy][step_limits]") {
  SceneDef def;
  def.materials = {psy_test::material(2e10, 0.25, 2500)};
  def.particles = {psy_test::particle(Vec3(-0.0105, 0, 0), Vec3(10, 0, 0), 0.01),
                   psy_test::particle(Vec3(0.0105, 0, 0), Vec3(-10, 0, 0), 0.01)};
  const std::vector<StepLimit> limits = granular_step_limits(def, 3e-5, impact_speed(def));
  REQUIRE(limits.size() == 3);
  const double t_c = limits[0].limit, dt_max = limits[1].limit;
  CHECK(t_c == Approx(5.42338e-5).epsilon(1e-5));  // about 54 us
  // omega_max t_c = 4.032 whatever the pair (Johnson 1985 with Eq. 37's 2.87)
  CHECK(dt_max / t_c == Approx(0.4959).epsilon(1e-3));
  CHECK(limits[1].exceeded());
  CHECK_FALSE(limits[0].exceeded());  // a resolution scale never warns
  // A lone grain without walls meets nothing: no granular limits.
  def.particles.pop_back();
  CHECK(granular_step_limits(def, 3e-5, impact_speed(def)).empty());
}

TEST_CASE("velocity-Verlet conserves H - dt^2/8 |f|^2/m on a linear spring", "[psy][step_limits]") {
  ParticleStore p;
  p.add(Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), 1.0, 1.0, 0);
  const double m = p.mass[0], k = m, dt = 1.9;  // omega dt = 1.9: H swings by 1/(1 - 0.9025) = 10x
  p.force[0] = -k * p.position[0];
  auto energies = [&] {
    const double H = 0.5 * m * p.velocity[0].squaredNorm() + 0.5 * k * p.position[0].squaredNorm();
    return std::pair{H, H - verlet_shadow_term(p, dt)};
  };
  const auto [H0, S0] = energies();
  double h_min = H0;  // started at a turning point, where H is largest
  for (int s = 0; s < 1000; ++s) {
    kick_half(p, dt, 0, 1);
    drift(p, dt, 0, 1);
    p.force[0] = -k * p.position[0];
    kick_half(p, dt, 0, 1);
    const auto [H, S] = energies();
    h_min = std::min(h_min, H);
    REQUIRE(S == Approx(S0).epsilon(1e-9));
  }
  CHECK(h_min < 0.2 * H0);
}
