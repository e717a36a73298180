#pragma once
// Run-time health of the granular state: what a diverging run looks like before it turns into
// NaN. Explicit contact dynamics is only meaningful while no particle travels more than a
// fraction of its radius per step; past that, contacts are tunnelled through or exploded.
#include <optional>
#include <string>

#include "psy/particle_store.hpp"

namespace psy {

// Describes the first particle whose position or velocity is not finite, or that moved
// farther than its radius in the last step (|v| dt > r); nothing when the state is healthy.
std::optional<std::string> find_runaway_particle(const ParticleStore& particles, double dt);

}  // namespace psy
