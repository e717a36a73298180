#pragma once
// A scene resolved once before anything runs: the generated particles listed, the impact speed
// of Eq. (37) and the time step chosen, each with its reason. psy::World runs a resolved scene;
// a host resolves the scene first to learn dt and the particles without building a World.
#include <span>
#include <string>

#include "psy/scene_def.hpp"
#include "psy/time_step.hpp"

namespace psy {

struct ResolvedScene {
  SceneDef def;            // def.generate's particles appended to def.particles; def.dt > 0
  ImpactSpeed impact;      // v_rel of Eq. (37) (time_step.hpp)
  std::string dt_reason;   // how def.dt was chosen (Eq. 37 pair and v_rel, or "given in the case")
};

// Generates def.generate's particles, estimates v_rel (with a host's `other_points` and
// `other_speed`, see impact_speed) and picks dt (def.dt, or t_c/20 of Eq. 37 when def.dt <= 0).
// Throws std::invalid_argument when dt is "auto" without particles or comes out non-positive.
ResolvedScene resolve_scene(const SceneDef& def, std::span<const Vec3> other_points = {},
                            double other_speed = 0.0);

}  // namespace psy
