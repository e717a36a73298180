#include "psy/integrator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "parallel.hpp"

namespace psy {

double verlet_shadow_term(const ParticleStore& p, double dt) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += p.force[i].squaredNorm() * p.inv_mass[i] + p.moment[i].squaredNorm() * p.inv_inertia[i];
  return 0.125 * dt * dt * s;
}

void kick_half(ParticleStore& p, double dt, std::size_t begin, std::size_t end, bool spin) {
  const double h = 0.5 * dt;
  detail::parallel_ranges(begin, end, [&](std::size_t b, std::size_t e) {
    Vec3* v = p.velocity.data();
    Vec3* w = p.angular_velocity.data();
    const Vec3* f = p.force.data();
    const Vec3* m = p.moment.data();
    const double* inv_mass = p.inv_mass.data();
    const double* inv_inertia = p.inv_inertia.data();
    if (!spin) {
      for (std::size_t i = b; i < e; ++i) v[i] += h * inv_mass[i] * f[i];
      return;
    }
    for (std::size_t i = b; i < e; ++i)
      kick_particle(v[i], w[i], f[i], m[i], h, inv_mass[i], inv_inertia[i]);
  });
}

void drift(ParticleStore& p, double dt, std::size_t begin, std::size_t end) {
  drift_positions(p, dt, {}, begin, end);
  rotate(p, dt, begin, end);
}

double drift_positions(ParticleStore& p, double dt, std::span<const Vec3> reference,
                       std::size_t begin, std::size_t end) {
  const bool check = !reference.empty();
  return detail::parallel_ranges_max(begin, end, [&](std::size_t b, std::size_t e) {
    Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    double moved2 = 0.0;
    if (check) {
      const Vec3* x0 = reference.data();
      for (std::size_t i = b; i < e; ++i) {
        x[i] += dt * v[i];
        moved2 = std::max(moved2, (x[i] - x0[i]).squaredNorm());
      }
    } else {
      for (std::size_t i = b; i < e; ++i) x[i] += dt * v[i];
    }
    return moved2;
  });
}

void rotate(ParticleStore& p, double dt, std::size_t begin, std::size_t end) {
  detail::parallel_for(begin, end, [&](std::size_t i) {
    const Vec3 increment = dt * p.angular_velocity[i];
    if (increment.x() == 0.0 && increment.y() == 0.0 && increment.z() == 0.0) return;
    Quat q = quaternion_of(increment) * p.orientation[i];
    q.coeffs() *= 0.5 * (3.0 - q.squaredNorm());
    p.orientation[i] = q;
  });
}

void kick_half_with_drag(ParticleStore& p, double dt, double c_fluid, const Vec3& v_fluid,
                         std::size_t begin, std::size_t end, bool spin) {
  const double h = 0.5 * dt;
  if (c_fluid == 0.0) {  // the same update without drag: dividing by 1 + 0 is exact
    kick_half(p, dt, begin, end, spin);
    return;
  }
  detail::parallel_ranges(begin, end, [&](std::size_t b, std::size_t e) {
    Vec3* v = p.velocity.data();
    Vec3* w = p.angular_velocity.data();
    Vec3* f = p.force.data();
    const Vec3* m = p.moment.data();
    const double* inv_mass = p.inv_mass.data();
    const double* inv_inertia = p.inv_inertia.data();
    for (std::size_t i = b; i < e; ++i) {
      kick_velocity_with_drag(v[i], f[i], h, inv_mass[i], c_fluid, v_fluid);
      if (spin) w[i] += h * inv_inertia[i] * m[i];
    }
  });
}


}  // namespace psy
