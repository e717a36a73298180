#pragma once
// Velocity-Verlet (kick-drift-kick) for Eq. (1). Second order in dt for position and velocity,
// symplectic for conservative forces; stable for a contact spring of stiffness k while
// dt < 2 sqrt(m/k). The linear drag of Eq. (4) is taken implicitly in the closing half-kick,
// so the scheme stays second order with drag and is unconditionally stable for it.
// Contact dashpots and friction are evaluated with the half-step velocity v_{n+1/2} (as in
// LAMMPS/LIGGGHTS), which makes those terms first order: e.g. the restitution of the Eq. (10)
// law comes out 0.9 % low at dt = t_c/20 and 0.02 % low at t_c/1000 (tests/psy/test_impact.cpp,
// tests/psy/test_cases.cpp).
#include <cmath>
#include <cstddef>
#include <span>

#include "psy/particle_store.hpp"
#include "psy/quaternion.hpp"

namespace psy {

// v_{n+1/2} = v_n + dt/2 f_n/m ; omega likewise with the moment.
inline void kick_particle(Vec3& v, Vec3& w, const Vec3& f, const Vec3& m, double half_dt,
                          double inv_mass, double inv_inertia) {
  v += half_dt * inv_mass * f;
  w += half_dt * inv_inertia * m;
}
// The half kick of v with the implicit fluid drag of Eq. (4), f_d = -c (v1 - v_fluid):
// v1 = v + h/m (f - c (v1 - vF))  =>  v1 (1 + h c/m) = v + h/m (f + c vF); f gets the drag.
inline void kick_velocity_with_drag(Vec3& v, Vec3& f, double half_dt, double inv_mass, double c_fluid,
                                    const Vec3& v_fluid) {
  const double hc = half_dt * c_fluid * inv_mass;
  v = (v + half_dt * inv_mass * (f + c_fluid * v_fluid)) / (1.0 + hc);
  f -= c_fluid * (v - v_fluid);
}
// spin false: omega is left alone (no moment acts anywhere, so it is constant).
void kick_half(ParticleStore& p, double dt, std::size_t begin, std::size_t end, bool spin = true);

// x_{n+1} = x_n + dt v_{n+1/2}, then rotate() below.
void drift(ParticleStore& p, double dt, std::size_t begin, std::size_t end);

// dt^2/8 sum (|f|^2/m + |m|^2/j) [J]: H - this is the energy velocity-Verlet conserves along its
// trajectory, to O(dt^4) (exactly for a linear spring: 1/2 v^2 + 1/2 omega^2 x^2 (1 - (omega
// dt)^2/4)); H itself oscillates by up to 1/(1 - (omega dt)^2/4) - 1 in a sustained contact
// although the scheme is stable. The energy guard (io/energy_guard.hpp) checks H - this.
double verlet_shadow_term(const ParticleStore& p, double dt);

// The translation part of drift. With `reference` (one position per particle) it also returns
// max |x_{n+1} - reference|^2 over the range, the neighbour list's rebuild test, in the same
// pass; 0 without.
double drift_positions(ParticleStore& p, double dt, std::span<const Vec3> reference,
                       std::size_t begin, std::size_t end);

// The orientation composes the incremental rotation vector alpha^Delta = dt omega_{n+1/2}
// (Sect. 2): q_{n+1} = q(alpha^Delta) q_n, exact for a constant spin over the step, so the
// rotation update is second order like the translation. The unit length is restored to first
// order, q (3 - |q|^2) / 2, which keeps |q| = 1 to round-off.
void rotate(ParticleStore& p, double dt, std::size_t begin, std::size_t end);


// Closing half-kick with the drag -c (v_{n+1} - v_F) solved exactly for v_{n+1};
// on return p.force holds the full force at n+1 (drag included) for the next opening kick.
void kick_half_with_drag(ParticleStore& p, double dt, double c_fluid, const Vec3& v_fluid,
                         std::size_t begin, std::size_t end, bool spin = true);


}  // namespace psy
