#include "coupling/grain_rod_contact.hpp"

#include <cmath>

namespace coupling {

namespace {

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

}  // namespace

GrainRodResponse grain_rod_contact(const GrainRodPair& p, const GrainRodLaw& law,
                                   double velocity_factor, DampingOnset onset) {
  GrainRodResponse out;
  const Vec3 d = p.node_position - p.grain_position;  // x1 - x2
  const double dist = d.norm();
  const double reach = p.node_radius + p.grain_radius;
  out.gap = dist - reach;  // Eq. (23)
  const bool touching = out.gap < 0.0;
  out.damped = onset == DampingOnset::by_gap ? touching : onset == DampingOnset::held_on;
  if (!(touching || out.damped) || !(dist > 0.0)) return out;
  out.active = true;
  const double penalty = touching ? law.penalty : 0.0;
  const double damping = out.damped ? law.damping : 0.0;

  const double a = velocity_factor;  // d v1 / d x1 [1/s]
  const Vec3 n = d / dist;           // Eq. (27)
  const Mat3 P = Mat3::Identity() - n * n.transpose();
  const Mat3 dn = P / dist;  // d n / d x1 [1/m]
  out.normal = n;

  // Normal force, Eq. (25)-(28) with the damping of Eq. (34)-(36): r_n = F n [N].
  const Vec3 v = p.node_velocity - p.grain_velocity;
  const double vn = v.dot(n);
  const double F = penalty * out.gap + damping * vn;
  // dF/dx1 = eps n^T (Eq. 30) + c (a n^T + v^T dn) (damping, Eq. 36) [N/m]
  const Eigen::RowVector3d dF =
      penalty * n.transpose() + damping * (a * n.transpose() + v.transpose() * dn);
  out.force = F * n;
  // Eq. (33) is n (eps n^T) + eps g dn = eps [f I + (1 - f) n n^T]; damping adds its part.
  out.stiffness = n * dF + F * dn;
  out.stiffness_velocity = damping * n * n.transpose();
  out.energy = 0.5 * penalty * out.gap * out.gap;   // Eq. (24) [J]
  out.dissipated_power = damping * vn * vn;          // Eq. (34) dissipation [W]

  // Regularised continuous sliding (Eq. 13-16 applied to the node sphere).
  const double N = -F;  // compressive normal force magnitude [N]
  if (law.friction > 0.0 && N > 0.0) {
    const Vec3 Omega = p.node_radius * p.node_angular_velocity +
                       p.grain_radius * p.grain_angular_velocity;  // [m/s]
    const Vec3 ws = v - Omega.cross(n);  // rod contact point relative to grain contact point
    const Vec3 w = P * ws;               // tangential slip velocity [m/s]
    const double q = std::sqrt(w.squaredNorm() + law.slip_regularization * law.slip_regularization);
    const Vec3 s = w / q;
    const Vec3 rt = law.friction * N * s;
    // Derivatives along the Newton correction of x1 (omega frozen within the step).
    const Mat3 dws = a * Mat3::Identity() - skew(Omega) * dn;
    const Mat3 dw = P * dws - n.dot(ws) * dn - n * w.transpose() / dist;
    const Mat3 ds = Mat3::Identity() / q - w * w.transpose() / (q * q * q);
    out.stiffness += law.friction * (s * (-dF) + N * ds * dw);
    // d/dv1: dws = I, dF = c n^T; d/domega1: dws = r1 skew(n) (ws = v + skew(n) Omega)
    out.stiffness_velocity += law.friction * (s * (-damping * n.transpose()) + N * ds * P);
    out.stiffness_spin = law.friction * N * ds * P * (p.node_radius * skew(n));
    out.force += rt;
    out.grain_moment = (p.grain_radius * n).cross(rt);
    out.node_moment = (p.node_radius * n).cross(rt);
    out.dissipated_power += rt.dot(w);
  }
  return out;
}

}  // namespace coupling
