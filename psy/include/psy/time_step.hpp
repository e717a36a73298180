#pragma once
// Time step selection, Sect. 6, Eq. (37): dt = t_c / 20 with the Hertz contact duration t_c of
// the stiffest contacting pair of the case.
#include <span>
#include <string>

#include "psy/pair_properties.hpp"
#include "psy/scene_def.hpp"

namespace psy {

// Eq. (37): t_c = 2.87 [(m*)^2 / (r* (E*)^2 v_rel)]^(1/5) [s] (2.868 exactly, see the errata).
double hertz_contact_time(double m_eff, double r_eff, double E_eff, double v_rel);

// v_rel of Eq. (37): the closing speed every "auto" choice of a case uses (psy's dt, and the
// host's grain-rod penalty and step), estimated once per case.
struct ImpactSpeed {
  double value = 0.0;  // [m/s]
  std::string reason;  // where it came from
};
// def.impact_velocity when positive, else the estimate
//   2 max|v| + max wall speed + sqrt(2 |g| H),  H = extent along g of the particles, the walls
// and `other_points` (a host's other bodies, e.g. rod nodes); max|v| includes `other_speed`,
// i.e. the closing speed of two of the fastest bodies after falling through the whole scene.
ImpactSpeed impact_speed(const SceneDef& def, std::span<const Vec3> other_points = {},
                         double other_speed = 0.0);

struct TimeStepChoice {
  double dt = 0.0;     // [s]
  std::string reason;  // one human-readable line: where dt came from
};

// The pair of Eq. (37) with the shortest Hertz contact time: every pair of materials present
// (each with its smallest particle; a material with a single grain does not pair with itself)
// and every grain-wall pair, at the impact speed v_rel.
struct StiffestPair {
  double contact_time = 0.0;  // t_c of Eq. (37) [s]
  PairProperties pair;        // m*, r*, E* and the damping ratio xi of that pair
  double v_rel = 0.0;         // [m/s]
  std::string pair_text;      // which pair ("grain glass (r = ...) - wall 0, E* = ...")
  std::string v_reason;       // where v_rel came from
  bool possible = true;       // false: a single grain without walls (the pair is the grain and
                              // a copy of it, a scale for dt "auto" only)
};
// Throws std::invalid_argument when no particle exists.
StiffestPair stiffest_pair(const SceneDef& def, const ImpactSpeed& v_rel);

// dt of the case: def.dt when positive, else t_c/20 of Eq. (37) of stiffest_pair at v_rel.
// Uses def.particles as given (generated particles must already be in the list).
// Throws std::invalid_argument when dt is "auto" and no particle exists.
TimeStepChoice choose_time_step(const SceneDef& def, const ImpactSpeed& v_rel);

}  // namespace psy
