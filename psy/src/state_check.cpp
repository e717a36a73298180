#include "psy/state_check.hpp"

#include <sstream>

namespace psy {

std::optional<std::string> find_runaway_particle(const ParticleStore& p, double dt,
                                                 std::span<const std::uint32_t> ids) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool finite = p.position[i].allFinite() && p.velocity[i].allFinite() &&
                        p.angular_velocity[i].allFinite();
    const double travel = p.velocity[i].norm() * dt;
    if (finite && travel <= p.radius[i]) continue;
    std::ostringstream msg;
    msg << "particle " << (ids.empty() ? i : ids[i]);
    if (!finite)
      msg << " has a non-finite position or velocity";
    else
      msg << " moved " << travel << " m in one step, more than its radius " << p.radius[i]
          << " m (speed " << p.velocity[i].norm() << " m/s)";
    msg << "; the time step " << dt << " s is too large for the stiffest contact";
    return msg.str();
  }
  return std::nullopt;
}

}  // namespace psy
