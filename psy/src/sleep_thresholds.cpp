#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "psy/sleep.hpp"
#include "psy/step_limits.hpp"

namespace psy {

namespace {
constexpr double speed_factor = 0.05;         // of sqrt(|g| r)
constexpr double acceleration_factor = 0.1;   // of |g|
constexpr double wake_factor = 5.0;           // of the acceleration
constexpr double distance_factor = 0.05;      // of r
constexpr double window_contact_steps = 400;  // 20 contact durations of t_c = 20 dt
constexpr long checks_per_window = 10;
}  // namespace

SleepThresholds choose_sleep_thresholds(const SleepDef& def, const SleepScales& s) {
  if (def.speed < 0.0 || def.acceleration < 0.0 || def.time < 0.0)
    throw std::invalid_argument("sleep thresholds must not be negative");
  SleepThresholds t;
  if (def.mode == SleepDef::Mode::off) {
    t.reason = "sleeping grains off (the default; \"auto\", true or thresholds turn them on)";
    return t;
  }
  const char* why_off = nullptr;
  if (s.grains == 0) why_off = "no grains";
  else if (!s.sliding_laws) why_off = "the stick-slip law's tangential springs are not among the frozen forces";
  else if (!(s.gravity > 0.0) && (def.speed == 0.0 || def.acceleration == 0.0 || def.time == 0.0))
    why_off = "no gravity: nothing holds a grain at rest on a support, and no scale for the thresholds";
  if (why_off) {
    if (def.mode == SleepDef::Mode::on && s.grains > 0)
      throw std::invalid_argument(std::string("sleeping grains cannot be on: ") + why_off);
    t.reason = std::string("sleeping grains off (automatic): ") + why_off;
    return t;
  }
  t.enabled = true;
  const double fall_radius = s.gravity > 0.0 ? std::sqrt(2.0 * s.radius / s.gravity) : 0.0;
  t.speed = def.speed > 0.0 ? def.speed : speed_factor * std::sqrt(s.gravity * s.radius);
  t.acceleration = def.acceleration > 0.0 ? def.acceleration : acceleration_factor * s.gravity;
  t.time = def.time > 0.0 ? def.time : std::max(2.0 * fall_radius, window_contact_steps * s.dt);
  t.wake_acceleration = wake_factor * t.acceleration;
  t.distance = distance_factor;
  t.check_steps = std::max(1L, std::lround(t.time / s.dt / checks_per_window));
  const std::string given = "given in the case";
  t.reason = format_text(
      "sleeping grains on: a cluster of touching grains at rest for %.3g s leaves integration, "
      "checked every %ld steps (%s)\n"
      "  speed %.3g mm/s (|v| and r |omega|): %s\n"
      "  acceleration %.3g m/s^2 (mean net force at rest per mass over a check): %s\n"
      "  wake %.3g m/s^2 (mean unbalance per mass of a sleeper over a check): 5 x the "
      "acceleration, a hysteresis: the friction forces of Eq. 13-14 from a creeping neighbour "
      "swing by 0.5 m_t dv / dt, the weight's order for dv ~ 1 mm/s\n"
      "  distance %.3g r_mean (the most a grain at rest moves over the window): a bed at rest "
      "creeps under Eq. 13-14 (a static friction load F slides at 2 F dt / m_t); the creep "
      "stopped is at most this per window\n"
      "  window %.3g s: %s",
      t.time, t.check_steps, def.mode == SleepDef::Mode::on ? "on in the case" : "automatic",
      1e3 * t.speed,
      def.speed > 0.0 ? given.c_str()
                      : format_text("0.05 sqrt(|g| r_mean) (g %.3g m/s^2, r_mean %.3g mm): "
                                    "above a bed's creep under Eq. 13-14, the kinetic energy "
                                    "dropped at most 1/800 m |g| r",
                                    s.gravity, 1e3 * s.radius).c_str(),
      t.acceleration,
      def.acceleration > 0.0 ? given.c_str() : "0.1 |g|: a grain whose velocity drifts by less than this is at rest",
      t.wake_acceleration, t.distance,
      t.time,
      def.time > 0.0
          ? given.c_str()
          : format_text("max(2 sqrt(2 r_mean / |g|) = %.3g s, twice a fall of one radius; "
                        "400 dt = 20 t_c of Eq. 37 = %.3g s)",
                        2.0 * fall_radius, window_contact_steps * s.dt).c_str());
  return t;
}

}  // namespace psy
