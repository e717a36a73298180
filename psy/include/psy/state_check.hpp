#pragma once
// Run-time health of the granular state: what a diverging run looks like before it turns into
// NaN. Explicit contact dynamics is only meaningful while no particle travels more than a
// fraction of its radius per step; past that, contacts are tunnelled through or exploded.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "psy/particle_store.hpp"

namespace psy {

// Describes the first particle whose position or velocity is not finite, or that moved
// farther than its radius in the last step (|v| dt > r); nothing when the state is healthy.
// ids: the id of each slot when the store is not in id order (World::stable_ids), else empty.
std::optional<std::string> find_runaway_particle(const ParticleStore& particles, double dt,
                                                 std::span<const std::uint32_t> ids = {});

}  // namespace psy
