#pragma once
// What limits the time step of a case, reported before the first step (in the manner of
// LIGGGHTS' check/timestep/gran) and named by the energy guard when a run blows up. Each limit
// is a time scale compared with dt, or a speed compared with the impact speed v_rel.
//
// Explicit velocity-Verlet on a linear spring k with a dashpot of damping ratio xi evaluated at
// the half-step velocity (psy's pair forces see v_(n+1/2)): the amplification matrix of one step
// has the characteristic polynomial
//   lambda^2 - (2 - 2 xi Omega - Omega^2) lambda + (1 - 2 xi Omega) = 0,  Omega = omega dt,
// whose roots stay in the unit circle while Omega <= 2 (sqrt(1 + xi^2) - xi) (2 undamped).
// For Hertz the stiffness grows with the overlap: the limit is set by the largest tangent
// stiffness reached, dF/d delta = 2 sqrt(r*) E* delta_max^(1/2) at the peak overlap of an impact
// at v_rel (Johnson 1985), i.e. dt < 0.496 t_c undamped, t_c of Eq. (37).
#include <string>
#include <vector>

#include "psy/pair_properties.hpp"
#include "psy/scene_def.hpp"
#include "psy/time_step.hpp"

namespace psy {

struct StepLimit {
  std::string key;      // short name for scripts, e.g. "hertz_stiffness"
  std::string name;     // what limits the step, e.g. "grain-grain Hertz stiffness"
  std::string formula;  // how the limit is computed, with its inputs
  double limit = 0.0;   // the limit [unit]
  std::string unit;     // "s": compared with dt; "m/s": compared with v_rel
  double value = 0.0;   // dt [s] or v_rel [m/s]
  bool stability = false;  // true: above it the run is unstable or unphysical (a warning);
                           // false: a resolution scale (how finely dt resolves it)
  std::string consequence;  // what happens above the limit (a resolution scale may have one
                            // too: the energy guard names it when no stability limit is over)
  double ratio() const { return value / limit; }
  bool exceeded() const { return stability && value > limit; }
};

// printf into a std::string (the formula and warning texts of limits, here and in coupling).
std::string format_text(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// One line: "<name>: <formula> = <limit> <unit>; dt/limit = <ratio>".
std::string describe(const StepLimit& limit);
// The warning for an exceeded stability limit (names the limit, its ratio and consequence).
std::string warning(const StepLimit& limit);

// Largest stable omega dt of explicit velocity-Verlet with damping ratio xi (see above).
double verlet_stability_limit(double damping_ratio);
// Peak overlap of an elastic Hertz impact at v_rel: (15 m* v^2 / (16 sqrt(r*) E*))^(2/5) [m].
double hertz_peak_overlap(const PairProperties& pair, double v_rel);
// sqrt(dF/d delta / m*) at the peak overlap of that impact [rad/s].
double hertz_peak_frequency(const PairProperties& pair, double v_rel);
// Rayleigh wave time over a sphere of radius r: pi r sqrt(rho/G) / (0.1631 nu + 0.8766) [s].
double rayleigh_time(double radius, const MaterialDef& material);

// Limits of the granular part of a scene (particles already generated, as World::definition()):
// the Hertz contact time of Eq. (37) and the stability limit at the peak Hertz stiffness, both
// for the pair of time_step.hpp's stiffest_pair, and the Rayleigh time of the smallest grain.
// Empty without particles. dt: psy's step [s]; v_rel: the case's impact speed.
std::vector<StepLimit> granular_step_limits(const SceneDef& def, double dt, const ImpactSpeed& v_rel);

}  // namespace psy
