#include "psy/contact_laws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace psy {

double hertz_damping(const PairProperties& p, double overlap) {
  return 2.0 * p.damping_ratio * std::sqrt(2.0 * std::sqrt(p.radius) * p.modulus * p.mass) *
         std::sqrt(std::sqrt(overlap));
}

double hertz_normal_force(const ContactKinematics& k, const PairProperties& p) {
  if (k.overlap <= 0.0) return 0.0;
  return hertz_normal_force(pair_coefficients(p, k.tangential_mass), k.overlap,
                            overlap_roots(k.overlap), k.overlap_rate);
}

double hertz_energy(const PairProperties& p, double overlap) {
  if (overlap <= 0.0) return 0.0;
  return 8.0 / 15.0 * std::sqrt(p.radius) * p.modulus * overlap * overlap * std::sqrt(overlap);
}

double near_field_force(double distance, const NearFieldDef& def) {
  if (!(distance < def.cutoff)) return 0.0;
  return def.kappa1 * std::pow(distance, -def.lambda1) -
         def.kappa2 * std::pow(distance, -def.lambda2);
}

Vec3 sliding_friction(const ContactKinematics& k, double normal_force, double friction,
                      double dt) {
  return sliding_friction(k.sliding_velocity, normal_force, friction, k.tangential_mass, dt);
}

TangentialResult stick_slip_friction(const ContactKinematics& k, double normal_force,
                                     const PairProperties& p, const Vec3& history, double dt) {
  return stick_slip_friction(k.normal, k.sliding_velocity, normal_force,
                             pair_coefficients(p, k.tangential_mass), overlap_roots(k.overlap),
                             history, dt);
}

double damping_ratio_for_restitution(double e) {
  const double l = std::log(e);
  return std::sqrt(5.0 / 6.0) * std::abs(l) / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

}  // namespace psy
