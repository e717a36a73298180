#pragma once
// The grains' health check of a run, psy's and a coupled one: the run stops (RunFailure) when
// a grain's state is not finite or it moved farther than its radius in one step
// (psy::World::runaway_particle, from the closing kick's step sums when the world keeps them).
#include "psy/world.hpp"

namespace io {

// `step`, `time`: how the run names the state checked (a coupled run's host step).
void check_grains(const psy::World& world, long step, double time);

}  // namespace io
