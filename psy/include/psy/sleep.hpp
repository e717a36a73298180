#pragma once
// Sleeping grains: a connected cluster of touching grains at rest leaves integration, and the
// contacts among its members are frozen (Box2D's islands, Chrono's sleeping bodies), until
// something disturbs it. The rules are World's (psy/src/sleep_stage.cpp); this file holds the
// definition and the automatic thresholds.
//
// A grain is at rest at a check (every `check_steps`) when |v| < speed, r |omega| < speed, its
// mean net force over the last check interval, m |dv| / interval, is below m * acceleration, and
// it has stayed within `distance` of where it came to rest. A displacement criterion and not a
// velocity one alone: under the regularised Coulomb law (Eq. 13-14) a contact holds a static
// friction load F only while sliding at 2 F dt / m_t, so a bed at rest creeps at a speed set by
// the step and the load; a grain at rest for `time` whose interacting partners (the neighbour
// list's pairs) are all at rest for it too, or asleep, falls asleep, so a cluster of them
// together; none with a moving wall or an external load on it. Asleep: v = omega = 0 and x
// fixed; the loads of its contacts with sleepers and static walls are kept as they were (frozen:
// the pair's load at the moment it froze, Eq. 5, 7, 10, 13-14). It wakes when
//   - an awake grain faster than `speed` comes within reach (a listed pair: the skin),
//   - a moving wall touches it, or an external load (a rod) acts on it, or an applied force on
//     it changes,
//   - its frozen loads and the live ones of its awake neighbours no longer balance: their sum
//     over a check interval exceeds m * wake_acceleration on the mean (a neighbour left, or
//     pushes for longer than the friction noise of a creeping neighbour lasts).
// The error admitted: the kinetic energy below 1/2 m speed^2 per grain, dropped (booked as
// dissipated); the creep of the frozen grains stopped (at most `distance` per window); a mean
// residual force below m * wake_acceleration that a frozen grain does not follow (it would move
// it by that force over its contacts' stiffness), and one above it for at most one interval.
#include <string>

namespace psy {

struct SleepDef {
  enum class Mode { automatic, off, on };
  // Off by default: on the settling column (cases/02) a bed at rest still creeps under the
  // regularised friction of Eq. 13-14 and presses on its sleeping neighbours, so the sleepers
  // at its edge keep waking and the bed sleeps in part only (psy/README.md "Sleeping grains").
  Mode mode = Mode::off;
  // Thresholds; 0: chosen from the scene's scales (choose_sleep_thresholds).
  double speed = 0.0;         // [m/s]
  double acceleration = 0.0;  // [m/s^2]
  double time = 0.0;          // the window [s]
};

struct SleepThresholds {
  bool enabled = false;
  double speed = 0.0, acceleration = 0.0, time = 0.0;  // as in SleepDef, all set
  double wake_acceleration = 0.0;  // mean unbalance per mass that wakes a sleeper [m/s^2]
  double distance = 0.0;           // per mean radius: the most a grain at rest moves [-]
  long check_steps = 1;  // steps between two rest checks (a tenth of the window)
  std::string reason;    // one line per threshold: value and why
};

// The scene's scales: |g| [m/s^2], the mean grain radius [m], the step dt [s] (Eq. 37), and
// whether every contact law is one whose forces at rest are elastic (the sliding law; the
// stick-slip law's tangential springs are not part of the frozen forces).
struct SleepScales {
  double gravity = 0.0, radius = 0.0, dt = 0.0;
  bool sliding_laws = true;
  long grains = 0;
};

// Automatic: speed = 0.05 sqrt(|g| r) (the kinetic energy dropped at most 1/800 of m |g| r),
// above the creep of a frictional bed at rest under Eq. 13-14; acceleration = 0.1 |g|;
// wake_acceleration = 0.5 |g| (a hysteresis of 5: a sleeper wakes when half its weight is
// unbalanced, not at the friction noise of a creeping neighbour); distance = 0.05 r over the
// window; time = max(2 sqrt(2 r / |g|), 400 dt): twice the time a grain left without support
// takes to fall its radius, and at least 20 contact durations t_c = 20 dt of Eq. (37), so that
// a bed still ringing is not taken for one at rest. Off without gravity (nothing holds a grain
// at rest on a support), with the stick-slip law, or without grains. Given values are kept.
// Throws std::invalid_argument for a negative value or for "on" with the stick-slip law.
SleepThresholds choose_sleep_thresholds(const SleepDef& def, const SleepScales& s);

}  // namespace psy
