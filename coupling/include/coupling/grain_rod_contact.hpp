#pragma once
// Grain-rod contact of Sect. 4 as one small stateless function.
//
// The rod is a chain of spheres of the cross-section radius centred on its FE nodes (Fig. 5).
// One pair = one rod-node sphere "1" and one grain "2" (the paper's numbering):
//   gap      g = |x1 - x2| - (r1 + r2)                                  Eq. (23)
//   normal   n = (x1 - x2) / |x1 - x2|   (from the grain to the node)    Eq. (27)
//   energy   W = 1/2 eps_n g^2           (g < 0 only)                   Eq. (24)
//   force    r = (eps_n g + c_n (v1 - v2).n) n                          Eq. (25)-(28), (34)-(36)
// r is "internal-like" on the rod node (giraffe's sign convention, external.hpp): the physical
// force on the rod is -r, the force on the grain is +r (Eq. 28, entering f_str of Eq. 2).
//
// Optional dynamic friction (not in the paper, which is frictionless): continuous sliding as in
// Eq. (13)-(16), regularised so the tangent exists at zero slip:
//   r_t = mu N w / sqrt(|w|^2 + v_reg^2),   N = max(0, -(eps_n g + c_n v_n))  [N]
// with w the tangential velocity of the rod's contact point relative to the grain's. The grain
// gets +r_t and the moment (r2 n) x r_t (m_str of Eq. 3); the rod node gets -r_t and the moment
// (-r1 n) x (-r_t).
//
// The stiffness is d r / d x1 along a Newton correction of the rod node, where the node's
// velocity follows the Newmark update, d v1 / d x1 = velocity_factor * I (TrialState). The grain
// is a prescribed point (Sect. 5), so no x2 column exists. The normal part is Eq. (33),
//   eps_n [f I + (1 - f) n (x) n],  f = g / |x1 - x2|                    Eq. (32)
// plus the linearisation of the damping term of Eq. (36) and of the friction force. The partials
// in v1 and omega1 are given apart too, for a contact point that slides over a rod element
// (grain_rod_surface.hpp), whose position, velocity and spin all move with its coordinate.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace coupling {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Parameters of the grain-rod law.
struct GrainRodLaw {
  double penalty = 0.0;   // eps_n [N/m], Eq. (24)
  double damping = 0.0;   // c_n [N s/m], Eq. (34)
  double friction = 0.0;  // mu_d [-]; 0 = frictionless (the paper)
  double slip_regularization = 1e-3;  // v_reg [m/s] of the regularised friction direction
};

// State of one (rod-node sphere, grain) pair at a Newton trial.
struct GrainRodPair {
  Vec3 node_position = Vec3::Zero();          // x1 [m]
  Vec3 node_velocity = Vec3::Zero();          // v1 [m/s]
  Vec3 node_angular_velocity = Vec3::Zero();  // omega1 [rad/s] (friction only)
  double node_radius = 0.0;                   // r1 [m]
  Vec3 grain_position = Vec3::Zero();         // x2 [m]
  Vec3 grain_velocity = Vec3::Zero();         // v2 [m/s]
  Vec3 grain_angular_velocity = Vec3::Zero(); // omega2 [rad/s] (friction only)
  double grain_radius = 0.0;                  // r2 [m]
};

struct GrainRodResponse {
  bool active = false;               // g < 0, or damped while held on (DampingOnset)
  bool damped = false;               // the damping term acts
  double gap = 0.0;                  // g [m], Eq. (23)
  Vec3 normal = Vec3::UnitZ();       // n, Eq. (27)
  Vec3 force = Vec3::Zero();         // r: on the grain; minus the physical force on the rod [N]
  Vec3 grain_moment = Vec3::Zero();  // friction moment on the grain about its centre [N m]
  Vec3 node_moment = Vec3::Zero();   // friction moment on the rod node (physical) [N m]
  Mat3 stiffness = Mat3::Zero();     // d r / d x1 with d v1/d x1 = velocity_factor I [N/m]
  Mat3 stiffness_velocity = Mat3::Zero();  // partial d r / d v1 [N s/m] (its part of `stiffness`)
  Mat3 stiffness_spin = Mat3::Zero();      // partial d r / d omega1 [N s] (friction only)
  double energy = 0.0;               // 1/2 eps_n g^2 [J], Eq. (24)
  double dissipated_power = 0.0;     // c_n v_n^2 + r_t . w >= 0 [W]
};

// Whether the damping term c_n v_n of Eq. (34)-(36) acts: where the gap is negative (the law),
// or held on or off whatever the gap (GrainRodContribution holds it within a Newton solve: at
// the onset of a contact the force jumps by c_n v_n, and a node whose gap sits at zero flips
// that jump at every iteration and stalls the solve). The penalty term eps_n g acts for g < 0
// only in every case, so the force stays continuous in the node's position.
enum class DampingOnset { by_gap, held_on, held_off };

// Evaluates Eq. (23)-(36) (and the friction option) for one pair. `velocity_factor` is
// d v1 / d x1 [1/s] (gamma / (beta dt) for Newmark, 0 in statics).
GrainRodResponse grain_rod_contact(const GrainRodPair& pair, const GrainRodLaw& law,
                                   double velocity_factor,
                                   DampingOnset onset = DampingOnset::by_gap);

}  // namespace coupling
