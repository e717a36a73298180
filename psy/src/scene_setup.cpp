#include "psy/scene_setup.hpp"

#include <stdexcept>

#include "psy/generate.hpp"

namespace psy {

ResolvedScene resolve_scene(const SceneDef& def, std::span<const Vec3> other_points, double other_speed) {
  ResolvedScene r{def, {}, {}};
  if (r.def.generate) {
    const std::vector<ParticleDef> extra = generate_particles(*r.def.generate);
    r.def.particles.insert(r.def.particles.end(), extra.begin(), extra.end());
    r.def.generate.reset();
  }
  r.impact = impact_speed(r.def, other_points, other_speed);
  const TimeStepChoice choice = choose_time_step(r.def, r.impact);
  if (!(choice.dt > 0.0)) throw std::invalid_argument("/time/dt: the step must be positive");
  r.def.dt = choice.dt;
  r.dt_reason = choice.reason;
  return r;
}

}  // namespace psy
