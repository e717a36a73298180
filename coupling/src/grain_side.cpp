#include "coupling/grain_side.hpp"

#include <algorithm>
#include <iostream>

namespace coupling {

GrainSide build_grain_side(const psy::ResolvedScene& scene, bool quiet) {
  GrainSide side;
  side.world = std::make_unique<psy::World>(scene);
  psy::World& world = *side.world;
  world.keep_step_sums(true);  // the health check's and the guard's sums, in the step's pass
  if (!quiet) std::cerr << "psy: " << world.skin_reason() << "\npsy: " << world.sleep_thresholds().reason << "\n";
  world.snapshot_field(&psy::ParticleStore::radius, side.radius);
  world.snapshot_field(&psy::ParticleStore::inv_mass, side.inv_mass);
  for (double r : side.radius) side.radius_max = std::max(side.radius_max, r);
  side.books.initial_potential = world.potential_energy();
  return side;
}

}  // namespace coupling
