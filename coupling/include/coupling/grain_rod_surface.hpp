#pragma once
// Grain-rod contact on the rod's own surface: the tube of the section radius r1 around an
// element's interpolated centreline (rod_centreline.hpp), instead of Sect. 4's spheres on the
// nodes (grain_rod_contact.hpp).
//
// The grain touches the element at the closest point c(xi*) of the centreline to its centre x2.
// There the contact is the one of Sect. 4 with the node sphere replaced by a sphere of radius r1
// centred at c(xi*), which the grain meets exactly where it meets the tube:
//   gap   g = |c(xi*) - x2| - (r1 + r2)                           Eq. (23) on the surface
//   force r = (eps_n g + c_n (v1 - v2).n) n (+ friction)         Eq. (25)-(28), (34)-(36)
// with v1 = sum N_a(xi*) V_a and omega1 = sum N_a(xi*) omega_a, the material point's velocity
// and spin. The force and the friction moment go to the element's nodes with the shape
// functions at xi*: r_a = N_a r, m_a = N_a m (statically equivalent, as sum N_a = 1 and
// sum N_a X_a = c). The energy 1/2 eps_n g^2 is a function of the node positions whose gradient
// is exactly r_a: at an interior minimum (c - x2).c' = 0, so moving xi* changes g only to second
// order.
//
// The tangent d r_a / d X_b holds the variation of the contact point. With d = c - x2, the
// stationarity h = d.c' = 0 gives
//   d xi* / d X_b = -(N_b c' + N_b' d) / H,   H = c'.c' + d.c''
// (zero at a clamped end), and with K, Kv, Kw the point law's d r/d x1 (velocity_factor a
// included), d r/d v1 and d r/d omega1:
//   d r_a / d X_b = N_a N_b K + (N_a q + N_a' r) (d xi*/d X_b)^T,
//   q = (K - a Kv) c' + Kv v' + Kw omega',  v' = sum N_a' V_a, omega' = sum N_a' omega_a.
// The friction moments' own derivatives are left out, as for the node spheres.
#include <array>

#include "coupling/grain_rod_contact.hpp"
#include "coupling/rod_centreline.hpp"

namespace coupling {

// State of one (element, grain) pair at a Newton trial.
struct SurfacePair {
  ElementCurve element;                        // node positions X_a [m]
  std::array<Vec3, 3> node_velocity{};         // V_a [m/s]
  std::array<Vec3, 3> node_angular_velocity{}; // omega_a [rad/s] (friction only)
  double rod_radius = 0.0;                     // r1 [m]
  Vec3 grain_position = Vec3::Zero();          // x2 [m]
  Vec3 grain_velocity = Vec3::Zero();          // v2 [m/s]
  Vec3 grain_angular_velocity = Vec3::Zero();  // omega2 [rad/s] (friction only)
  double grain_radius = 0.0;                   // r2 [m]
};

struct SurfaceResponse {
  GrainRodResponse point;  // the law at the contact point: force on the grain, its moment, energy
  CurvePoint where;        // xi* and the centreline there
  std::array<Vec3, 3> node_force{};   // r_a = N_a r (internal-like, giraffe's convention)
  std::array<Vec3, 3> node_moment{};  // N_a times the physical friction moment on the rod
  std::array<std::array<Mat3, 3>, 3> stiffness{};  // d r_a / d X_b [N/m]
};

// Evaluates the contact of one pair; `velocity_factor` as for grain_rod_contact. Without
// `with_tangent` the stiffness blocks are left zero.
SurfaceResponse grain_rod_surface_contact(const SurfacePair& pair, const GrainRodLaw& law,
                                          double velocity_factor,
                                          DampingOnset onset = DampingOnset::by_gap,
                                          bool with_tangent = true);

}  // namespace coupling
