#include "psy/integrator.hpp"

#include <Eigen/Geometry>

#include "parallel.hpp"

namespace psy {

void kick_half(ParticleStore& p, double dt, std::size_t begin, std::size_t end) {
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (end - begin > detail::min_parallel_items)
  for (std::size_t i = begin; i < end; ++i) {
    p.velocity[i] += h * p.inv_mass[i] * p.force[i];
    p.angular_velocity[i] += h * p.inv_inertia[i] * p.moment[i];
  }
}

void drift(ParticleStore& p, double dt, std::size_t begin, std::size_t end) {
#pragma omp parallel for schedule(static) if (end - begin > detail::min_parallel_items)
  for (std::size_t i = begin; i < end; ++i) {
    p.position[i] += dt * p.velocity[i];
    p.rotation[i] = compose_rotation(p.rotation[i], dt * p.angular_velocity[i]);
  }
}

void kick_half_with_drag(ParticleStore& p, double dt, double c_fluid, const Vec3& v_fluid,
                         std::size_t begin, std::size_t end) {
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (end - begin > detail::min_parallel_items)
  for (std::size_t i = begin; i < end; ++i) {
    // v1 = v + h/m (f - c (v1 - vF))  =>  v1 (1 + h c/m) = v + h/m (f + c vF)
    const double hc = h * c_fluid * p.inv_mass[i];
    p.velocity[i] = (p.velocity[i] + h * p.inv_mass[i] * (p.force[i] + c_fluid * v_fluid)) /
                    (1.0 + hc);
    p.force[i] -= c_fluid * (p.velocity[i] - v_fluid);
    p.angular_velocity[i] += h * p.inv_inertia[i] * p.moment[i];
  }
}

Vec3 compose_rotation(const Vec3& total, const Vec3& increment) {
  const double b = increment.norm();
  if (b == 0.0) return total;
  const double a = total.norm();
  const Eigen::Quaterniond qa =
      a == 0.0 ? Eigen::Quaterniond::Identity()
               : Eigen::Quaterniond(Eigen::AngleAxisd(a, total / a));
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(b, increment / b)) * qa;
  const Eigen::AngleAxisd r(q.normalized());
  return r.angle() * r.axis();
}

}  // namespace psy
