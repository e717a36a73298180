#pragma once
// Pair laws of Sect. 2 as small stateless functions of const kinematics:
//   Hertz normal force with the damping of Eq. (7), (10); near-field force, Eq. (5);
//   continuous-sliding friction, Eq. (13)-(16); and a stick-slip (spring-dashpot with
//   Coulomb cap) tangential law. Convention: i is the particle, j its partner (grain or wall),
//   n points from i to j, and every returned force is the force ON i (j gets the opposite).
#include <algorithm>
#include <cmath>

#include "psy/pair_properties.hpp"
#include "psy/scene_def.hpp"
#include "psy/vec.hpp"

namespace psy {

// c ? a : b per component (a select, not a branch, in vectorised loops).
inline Vec3 select(bool c, const Vec3& a, const Vec3& b) {
  return Vec3(c ? a.x() : b.x(), c ? a.y() : b.y(), c ? a.z() : b.z());
}

struct ContactKinematics {
  Vec3 normal = Vec3::UnitZ();  // n_ij of Eq. (6), unit [-]
  double overlap = 0.0;         // delta = r_i + r_j - |x_j - x_i| (positive in contact) [m]
  double overlap_rate = 0.0;    // d delta / dt = -(v_j - v_i).n [m/s]
  Vec3 sliding_velocity = Vec3::Zero();  // tangential velocity of j relative to i [m/s]
  double tangential_mass = 0.0;  // effective mass for a tangential impulse at the contact [kg]
};

// Relative velocity of j with respect to i in the tangent plane of n.
//   centers:       Eq. (14)-(15) literally, v_j,tau - v_i,tau (centre velocities only);
//   contact_point: velocity of the material points at the contact, v + omega x (lever arm),
//                  with lever arms r_i n (on i) and -r_j n (on j); r_j = 0 for a wall.
inline Vec3 sliding_velocity(SlidingVelocity kind, const Vec3& n, const Vec3& relative_velocity,
                             const Vec3& lever_spin) {
  const Vec3 v =
      kind == SlidingVelocity::contact_point ? Vec3(relative_velocity - lever_spin.cross(n))
                                             : relative_velocity;
  return v - v.dot(n) * n;
}
// The same from the two bodies' states: relative_velocity = v_j - v_i, lever_spin =
// r_i omega_i + r_j omega_j.
inline Vec3 sliding_velocity(SlidingVelocity kind, const Vec3& n, const Vec3& vi,
                             const Vec3& wi, double ri, const Vec3& vj, const Vec3& wj,
                             double rj) {
  return sliding_velocity(kind, n, vj - vi, rj * wj + ri * wi);
}

// The overlap-independent factors of the laws below (the contact kernels form them per
// contact from the radii, masses and the table of material pairs). With s = delta^(1/2), q = delta^(1/4):
//   Eq. (7)  elastic part   4/3 sqrt(r*) E* delta^(3/2)          = kn delta s
//   Eq. (10) d*             2 xi sqrt(2 sqrt(r*) E* m*) delta^1/4 = dn q
//   Mindlin  k_t            8 G* sqrt(r* delta)                   = kt s
//   dashpot  g_t            2 xi sqrt(k_t m*)                     = gt q
struct PairCoefficients {
  double kn = 0.0;  // [N/m^(3/2)]
  double dn = 0.0;  // [N s/m^(5/4)]
  double kt = 0.0;  // [N/m^(3/2)]
  double gt = 0.0;  // [N s/m^(5/4)]
  double friction = 0.0;         // mu_d of Eq. (13) [-]
  double tangential_mass = 0.0;  // m_t of ContactKinematics [kg]
};
inline PairCoefficients pair_coefficients(const PairProperties& p, double tangential_mass) {
  const double sqrt_r = std::sqrt(p.radius);
  const double kt = 8.0 * p.shear_modulus * sqrt_r;
  return {4.0 / 3.0 * sqrt_r * p.modulus,
          2.0 * p.damping_ratio * std::sqrt(2.0 * sqrt_r * p.modulus * p.mass),
          kt,
          2.0 * p.damping_ratio * std::sqrt(kt * p.mass),
          p.friction,
          tangential_mass};
}

// Roots of a positive overlap shared by the normal and tangential laws.
struct OverlapRoots {
  double half = 0.0;     // delta^(1/2)
  double quarter = 0.0;  // delta^(1/4)
};
inline OverlapRoots overlap_roots(double overlap) {
  const double s = std::sqrt(overlap);
  return {s, std::sqrt(s)};
}

// Eq. (7) with Eq. (10) for overlap > 0, in the factors above (see hertz_normal_force below).
inline double hertz_normal_force(const PairCoefficients& c, double overlap,
                                 const OverlapRoots& roots, double overlap_rate) {
  return c.kn * overlap * roots.half + c.dn * roots.quarter * overlap_rate;
}

// Eq. (10): d* = 2 xi sqrt(2 sqrt(r*) E* m*) delta^(1/4) [N s/m]. It is xi times the critical
// damping 2 sqrt(k m*) of the tangent Hertz stiffness k = 2 sqrt(r*) E* delta^(1/2).
double hertz_damping(const PairProperties& p, double overlap);

// Eq. (7): normal force magnitude 4/3 sqrt(r*) E* delta^(3/2) + d* d(delta)/dt [N], repulsive
// when positive. The tensile part of the damping term is kept (see the errata on Eq. 10):
// the coefficient of restitution is then e(xi) with xi = sqrt(5/6)|ln e| / sqrt(ln^2 e + pi^2),
// independent of the impact velocity. Zero for delta <= 0.
double hertz_normal_force(const ContactKinematics& k, const PairProperties& p);

// Elastic energy stored in a Hertz contact, the integral of Eq. (7)'s spring: 8/15 sqrt(r*) E*
// delta^(5/2) [J].
double hertz_energy(const PairProperties& p, double overlap);

// Eq. (5): magnitude along n_ij (positive = attraction towards j) of kappa1 d^-lambda1 -
// kappa2 d^-lambda2 for centre distance d < cutoff, zero beyond [N].
double near_field_force(double distance, const NearFieldDef& def);

// Eq. (13)-(14): dynamic friction mu_d |f_con| tau on i, tau the unit sliding velocity.
// Regularised: the magnitude is capped at m_t |v_s| / (2 dt), the force that halves the
// sliding velocity within one step, so a vanishing sliding velocity gives a vanishing force
// (no direction flip-flop, no NaN). The cap acts only below v_s = 2 dt mu |f_con| / m_t,
// which tends to zero with dt. The moment on i is (r_i n) x f, Eq. (16).
Vec3 sliding_friction(const ContactKinematics& k, double normal_force, double friction,
                      double dt);

// Stick-slip tangential law: spring k_t = 8 G* sqrt(r* delta) (Mindlin) on the accumulated
// tangential displacement h, dashpot g_t = 2 xi sqrt(k_t m*), Coulomb cap mu |f_n|.
// `history` (io) is h from the previous step: it is first rotated into the current tangent
// plane (magnitude kept), then advanced by v_s dt. When the cap is hit, the force is scaled
// onto it and h reset to f / k_t so the spring alone carries the capped force.
struct TangentialResult {
  Vec3 force;    // on i [N]
  Vec3 history;  // h for the next step [m]
};
TangentialResult stick_slip_friction(const ContactKinematics& k, double normal_force,
                                     const PairProperties& p, const Vec3& history, double dt);

// The same law in the per-pair factors (overlap > 0): n the unit normal, vs the sliding
// velocity. Branch-free (every quantity is computed and the cases are selected), so that the
// batched contact kernel (psy/src/contact_batch.cpp) vectorises over contacts.
inline TangentialResult stick_slip_friction(const Vec3& n, const Vec3& vs, double normal_force,
                                            const PairCoefficients& c, const OverlapRoots& roots,
                                            const Vec3& history, double dt) {
  // Rotated into the tangent plane, magnitude kept; a zero (new) history stays zero.
  const double old2 = history.squaredNorm();
  const Vec3 projected = history - history.dot(n) * n;
  const double new2 = projected.squaredNorm();
  const double keep = std::sqrt(old2 / new2);
  Vec3 h = projected * (new2 > 0.0 ? keep : 1.0) + dt * vs;
  const double kt = c.kt * roots.half;
  const Vec3 f = kt * h + (c.gt * roots.quarter) * vs;
  const double cap = c.friction * std::abs(normal_force);
  const double f2 = f.squaredNorm();
  const bool slips = f2 > cap * cap;
  const Vec3 capped = (cap / std::sqrt(f2)) * f;
  const Vec3 spring = capped / kt;  // h such that the spring alone carries the capped force
  return {select(slips, capped, f), select(slips, spring, h)};
}

// Eq. (13)-(14) in plain arguments (see sliding_friction above), branch-free: a zero sliding
// velocity or friction gives a zero force.
inline Vec3 sliding_friction(const Vec3& vs, double normal_force, double friction,
                             double tangential_mass, double dt) {
  const double speed = vs.norm();
  const double magnitude =
      std::min(friction * std::abs(normal_force), 0.5 * tangential_mass * speed / dt);
  return (speed > 0.0 ? magnitude / speed : 0.0) * vs;
}

// Coefficient of restitution <-> damping ratio of the law above (errata on Eq. 10).
double damping_ratio_for_restitution(double e);

}  // namespace psy
