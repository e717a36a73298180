#pragma once
// Velocity-Verlet (kick-drift-kick) for Eq. (1). Second order in dt for position and velocity,
// symplectic for conservative forces; stable for a contact spring of stiffness k while
// dt < 2 sqrt(m/k). The linear drag of Eq. (4) is taken implicitly in the closing half-kick,
// so the scheme stays second order with drag and is unconditionally stable for it.
#include <cstddef>

#include "psy/particle_store.hpp"

namespace psy {

// v_{n+1/2} = v_n + dt/2 f_n/m ; omega likewise with the moment.
void kick_half(ParticleStore& p, double dt, std::size_t begin, std::size_t end);

// x_{n+1} = x_n + dt v_{n+1/2}; the rotation vector composes the increment dt omega_{n+1/2}.
void drift(ParticleStore& p, double dt, std::size_t begin, std::size_t end);

// Closing half-kick with the drag -c (v_{n+1} - v_F) solved exactly for v_{n+1};
// on return p.force holds the full force at n+1 (drag included) for the next opening kick.
void kick_half_with_drag(ParticleStore& p, double dt, double c_fluid, const Vec3& v_fluid,
                         std::size_t begin, std::size_t end);

// Rotation vector of R(b) R(a): total rotation a followed by increment b (both rotation vectors).
Vec3 compose_rotation(const Vec3& total, const Vec3& increment);

}  // namespace psy
