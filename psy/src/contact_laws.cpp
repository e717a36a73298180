#include "psy/contact_laws.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace psy {

Vec3 sliding_velocity(SlidingVelocity kind, const Vec3& n, const Vec3& vi, const Vec3& wi,
                      double ri, const Vec3& vj, const Vec3& wj, double rj) {
  Vec3 v = vj - vi;
  if (kind == SlidingVelocity::contact_point) v -= (rj * wj + ri * wi).cross(n);
  return v - v.dot(n) * n;
}

double hertz_damping(const PairProperties& p, double overlap) {
  return 2.0 * p.damping_ratio * std::sqrt(2.0 * std::sqrt(p.radius) * p.modulus * p.mass) *
         std::sqrt(std::sqrt(overlap));
}

double hertz_normal_force(const ContactKinematics& k, const PairProperties& p) {
  if (k.overlap <= 0.0) return 0.0;
  // Independent roots (they pipeline): sqrt(r*), sqrt(delta), sqrt(2 E* m*), (r* delta)^(1/4).
  const double sqrt_r = std::sqrt(p.radius);
  const double sqrt_d = std::sqrt(k.overlap);
  const double sqrt_em = std::sqrt(2.0 * p.modulus * p.mass);
  const double quart_rd = std::sqrt(std::sqrt(p.radius * k.overlap));
  const double elastic = 4.0 / 3.0 * sqrt_r * p.modulus * k.overlap * sqrt_d;
  const double damping = 2.0 * p.damping_ratio * sqrt_em * quart_rd;
  return elastic + damping * k.overlap_rate;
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
  const double speed = k.sliding_velocity.norm();
  if (speed == 0.0 || friction == 0.0) return Vec3::Zero();
  const double magnitude =
      std::min(friction * std::abs(normal_force), 0.5 * k.tangential_mass * speed / dt);
  return (magnitude / speed) * k.sliding_velocity;
}

TangentialResult stick_slip_friction(const ContactKinematics& k, double normal_force,
                                     const PairProperties& p, const Vec3& history, double dt) {
  // Rotate the old displacement into the current tangent plane, keeping its length.
  Vec3 h = history;
  const double old2 = history.squaredNorm();
  if (old2 > 0.0) {  // a new contact starts from zero: nothing to rotate
    h -= history.dot(k.normal) * k.normal;
    const double new2 = h.squaredNorm();
    if (new2 > 0.0) h *= std::sqrt(old2 / new2);
  }
  h += dt * k.sliding_velocity;

  const double kt = 8.0 * p.shear_modulus * std::sqrt(p.radius * k.overlap);
  const double gt = 2.0 * p.damping_ratio * std::sqrt(kt * p.mass);
  Vec3 f = kt * h + gt * k.sliding_velocity;
  const double cap = p.friction * std::abs(normal_force);
  const double fn = f.norm();
  if (fn > cap) {
    f *= cap / fn;
    h = f / kt;
  }
  return {f, h};
}

double damping_ratio_for_restitution(double e) {
  const double l = std::log(e);
  return std::sqrt(5.0 / 6.0) * std::abs(l) / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

}  // namespace psy
