#include "coupling/grain_rod_surface.hpp"

namespace coupling {

SurfaceResponse grain_rod_surface_contact(const SurfacePair& p, const GrainRodLaw& law,
                                          double velocity_factor, DampingOnset onset,
                                          bool with_tangent) {
  SurfaceResponse out;
  out.where = closest_point(p.element, p.grain_position);
  const CurvePoint& cp = out.where;
  const ShapeValues& s = cp.shape;
  const int count = p.element.count;
  GrainRodPair point;
  point.node_position = cp.c;
  Vec3 dv = Vec3::Zero(), dw = Vec3::Zero();  // v', omega'
  for (int a = 0; a < count; ++a) {
    const auto k = static_cast<std::size_t>(a);
    point.node_velocity += s.n[k] * p.node_velocity[k];
    point.node_angular_velocity += s.n[k] * p.node_angular_velocity[k];
    dv += s.dn[k] * p.node_velocity[k];
    dw += s.dn[k] * p.node_angular_velocity[k];
  }
  point.node_radius = p.rod_radius;
  point.grain_position = p.grain_position;
  point.grain_velocity = p.grain_velocity;
  point.grain_angular_velocity = p.grain_angular_velocity;
  point.grain_radius = p.grain_radius;
  out.point = grain_rod_contact(point, law, velocity_factor, onset);
  const GrainRodResponse& r = out.point;
  if (!r.active) return out;

  for (int a = 0; a < count; ++a) {
    const auto k = static_cast<std::size_t>(a);
    out.node_force[k] = s.n[k] * r.force;
    out.node_moment[k] = s.n[k] * r.node_moment;
  }
  if (!with_tangent) return out;
  // d xi* / d X_b (rows), zero where the minimum is clamped to an end
  std::array<Eigen::RowVector3d, 3> dxi{};
  for (auto& row : dxi) row.setZero();
  const Vec3 d = cp.c - p.grain_position;
  const double H = cp.dc.squaredNorm() + d.dot(cp.ddc);
  const bool slides = !cp.clamped && H > 0.0;
  Vec3 q = Vec3::Zero();
  if (slides) {
    for (int b = 0; b < count; ++b) {
      const auto k = static_cast<std::size_t>(b);
      dxi[k] = -(s.n[k] * cp.dc + s.dn[k] * d).transpose() / H;
    }
    q = (r.stiffness - velocity_factor * r.stiffness_velocity) * cp.dc + r.stiffness_velocity * dv +
        r.stiffness_spin * dw;
  }
  for (int a = 0; a < count; ++a)
    for (int b = 0; b < count; ++b) {
      const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
      out.stiffness[i][j] = s.n[i] * s.n[j] * r.stiffness;
      if (slides) out.stiffness[i][j] += (s.n[i] * q + s.dn[i] * r.force) * dxi[j];
    }
  return out;
}

}  // namespace coupling
