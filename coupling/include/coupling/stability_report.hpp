#pragma once
// The step limits of a whole case (psy::StepLimit, printed before the first step by the run
// loop and named by its energy guard):
//   grains:    psy's (Hertz contact time, Hertz stiffness, Rayleigh time), for psy's step;
//   grain-rod: the penalty spring eps_n on the pair's m* (the smallest grain of each material
//              against every rod, m* with the rod element's mass as in auto_parameters.hpp):
//              explicit velocity-Verlet on the grain is stable while omega dt <
//              2 (sqrt(1 + zeta^2) - zeta), omega = sqrt(eps_n / m*), zeta = c_n / (2 sqrt(eps_n
//              m*)), i.e. dt < 2 sqrt(m* / eps_n) undamped (host step);
//              the pass-through speed: the peak penetration of a linear spring, 1/2 m* v^2 =
//              1/2 eps_n delta^2, reaches R_rod + r, i.e. the grain's centre reaches the axis
//              of a head-on hit on a node, at v = (R_rod + r) sqrt(eps_n / m*) (a stability
//              limit: faster grains pass through, what contact_watch.hpp counts), and the rod
//              radius, i.e. the grain's surface reaches the axis, at R_rod sqrt(eps_n / m*) (a
//              resolution scale: the contact no longer resolves the rod's thickness); both
//              compared with the v_rel of Eq. (37). Between nodes the barrier is lower where
//              node spheres overlap less (spacing_check.hpp);
//   rods:      the axial transit time l sqrt(rho / E) over the shortest node spacing (FEM step):
//              implicit Newmark is unconditionally stable for linear dynamics, so this is a
//              resolution scale; without numerical damping (trapezoidal rule) unresolved high
//              frequencies of a nonlinear rod may still gain energy (Simo, Tarnow & Doblare 1995).
// Static analyses: none.
#include <vector>

#include "coupling/resolved_case.hpp"
#include "psy/step_limits.hpp"
#include "psy/world.hpp"

namespace coupling {

// What the limits judge, as the host is built: its step, psy's world (null: no grains) and the
// smallest axial transit time of its rod models (infinite: no rods).
struct HostSteps {
  double dt = 0.0;                 // [s]
  const psy::World* world = nullptr;
  int rod_groups = 0;
  double rod_transit = 0.0;        // [s]
};

std::vector<psy::StepLimit> coupled_step_limits(const ResolvedCase& setup, const HostSteps& host);

}  // namespace coupling
