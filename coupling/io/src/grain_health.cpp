#include "io/grain_health.hpp"

#include <optional>
#include <sstream>
#include <string>

#include "io/errors.hpp"

namespace io {

void check_grains(const psy::World& world, long step, double time) {
  const std::optional<std::string> problem = world.runaway_particle();
  if (!problem) return;
  std::ostringstream msg;
  msg << "diverged at step " << step << ", t = " << time << " s: " << *problem;
  throw RunFailure(msg.str());
}

}  // namespace io
