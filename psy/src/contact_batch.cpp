#include "contact_batch.hpp"

#include "psy/contact_laws.hpp"

namespace psy::detail {

namespace {

// One law variant over the batch. Every contact runs the same instructions (the cases are
// selected, not branched), so the loop vectorises; Vec3 temporaries are scalarised.
template <ContactKind Kind, TangentialLaw Tangential, SlidingVelocity Sliding>
[[gnu::always_inline]] inline void evaluate(ContactBatch& b, double dt) {
  const int count = b.count;
  for (int q = 0; q < count; ++q) {
    const Vec3 d(b.dx[q], b.dy[q], b.dz[q]);
    Vec3 n;
    double overlap;
    if constexpr (Kind == ContactKind::grain_pair) {
      const double dist = std::sqrt(b.gap[q]);
      n = d * (1.0 / dist);  // n_ij, Eq. (6)
      overlap = b.touch[q] - dist;
    } else {
      n = d;
      overlap = b.gap[q];
    }
    const PairCoefficients c{b.kn[q], b.dn[q],       b.kt[q],
                             b.gt[q], b.friction[q], b.tangential_mass[q]};
    const OverlapRoots roots = overlap_roots(overlap);
    const Vec3 dv(b.vx[q], b.vy[q], b.vz[q]);
    const double fn = hertz_normal_force(c, overlap, roots, -dv.dot(n));  // Eq. (7), (10)
    const Vec3 vs = sliding_velocity(Sliding, n, dv, Vec3(b.sx[q], b.sy[q], b.sz[q]));
    Vec3 ft, h = Vec3::Zero();
    if constexpr (Tangential == TangentialLaw::stick_slip) {
      const TangentialResult r =
          stick_slip_friction(n, vs, fn, c, roots, Vec3(b.hx[q], b.hy[q], b.hz[q]), dt);
      ft = r.force;
      h = r.history;
    } else {
      ft = sliding_friction(vs, fn, c.friction, c.tangential_mass, dt);  // Eq. (13)-(14)
    }
    Vec3 force = ft - fn * n;
    Vec3 nonelastic = ft - (fn - c.kn * overlap * roots.half) * n;
    Vec3 torque = n.cross(ft);  // Eq. (16) without the lever arm
    if constexpr (Kind == ContactKind::grain_pair) {  // a near-field-only pair: no contact load
      const bool touching = b.touching[q] != 0.0;
      force = select(touching, force, Vec3::Zero());
      nonelastic = select(touching, nonelastic, Vec3::Zero());
      torque = select(touching, torque, Vec3::Zero());
      h = select(touching, h, Vec3::Zero());
    }
    b.fx[q] = force.x(), b.fy[q] = force.y(), b.fz[q] = force.z();
    const Vec3 moment_i = b.radius_i[q] * torque;
    b.tx[q] = moment_i.x(), b.ty[q] = moment_i.y(), b.tz[q] = moment_i.z();
    if constexpr (Kind == ContactKind::grain_pair) {
      const Vec3 moment_j = b.radius_j[q] * torque;
      b.ux[q] = moment_j.x(), b.uy[q] = moment_j.y(), b.uz[q] = moment_j.z();
    }
    b.ex[q] = nonelastic.x(), b.ey[q] = nonelastic.y(), b.ez[q] = nonelastic.z();
    b.hx[q] = h.x(), b.hy[q] = h.y(), b.hz[q] = h.z();
  }
}

template <ContactKind Kind, TangentialLaw Tangential>
[[gnu::always_inline]] inline void coefficients(ContactBatch& b, int count) {
  for (int q = 0; q < count; ++q) {
    // Eq. (8), (11); Eq. (12) for a plane: infinite radius and mass
    const double r_eff = Kind == ContactKind::grain_pair
                             ? effective_radius(b.radius_i[q], b.radius_j[q]) : b.radius_i[q];
    const double m_eff = Kind == ContactKind::grain_pair
                             ? effective_mass(b.mass_i[q], b.mass_j[q]) : b.mass_i[q];
    const PairProperties props{r_eff, b.modulus[q], b.shear_modulus[q], m_eff,
                               b.damping_ratio[q], b.friction[q]};
    const double mt = Tangential == TangentialLaw::sliding ? 1.0 / b.inv_mt[q] : 0.0;
    const PairCoefficients c = pair_coefficients(props, mt);
    b.kn[q] = c.kn, b.dn[q] = c.dn, b.kt[q] = c.kt, b.gt[q] = c.gt;
    b.tangential_mass[q] = c.tangential_mass;
  }
}

__attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"))) void
coefficients_of(ContactBatch& b, ContactKind kind, TangentialLaw tangential, int count) {
  const bool sliding = tangential == TangentialLaw::sliding;
  if (kind == ContactKind::grain_pair)
    return sliding ? coefficients<ContactKind::grain_pair, TangentialLaw::sliding>(b, count)
                   : coefficients<ContactKind::grain_pair, TangentialLaw::stick_slip>(b, count);
  sliding ? coefficients<ContactKind::plane, TangentialLaw::sliding>(b, count)
          : coefficients<ContactKind::plane, TangentialLaw::stick_slip>(b, count);
}

// One entry point per law variant, each cloned for the instruction sets below.
#define PSY_CONTACT_VARIANT(name, kind, tangential, sliding)                                 \
  __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"))) void name( \
      ContactBatch& b, double dt) {                                                        \
    evaluate<kind, tangential, sliding>(b, dt);                                            \
  }
PSY_CONTACT_VARIANT(pair_stick_point, ContactKind::grain_pair, TangentialLaw::stick_slip,
                    SlidingVelocity::contact_point)
PSY_CONTACT_VARIANT(pair_stick_centers, ContactKind::grain_pair, TangentialLaw::stick_slip,
                    SlidingVelocity::centers)
PSY_CONTACT_VARIANT(pair_slide_point, ContactKind::grain_pair, TangentialLaw::sliding,
                    SlidingVelocity::contact_point)
PSY_CONTACT_VARIANT(pair_slide_centers, ContactKind::grain_pair, TangentialLaw::sliding,
                    SlidingVelocity::centers)
PSY_CONTACT_VARIANT(plane_stick_point, ContactKind::plane, TangentialLaw::stick_slip,
                    SlidingVelocity::contact_point)
PSY_CONTACT_VARIANT(plane_stick_centers, ContactKind::plane, TangentialLaw::stick_slip,
                    SlidingVelocity::centers)
PSY_CONTACT_VARIANT(plane_slide_point, ContactKind::plane, TangentialLaw::sliding,
                    SlidingVelocity::contact_point)
PSY_CONTACT_VARIANT(plane_slide_centers, ContactKind::plane, TangentialLaw::sliding,
                    SlidingVelocity::centers)
#undef PSY_CONTACT_VARIANT

}  // namespace

void form_coefficients(ContactBatch& b, ContactKind kind, TangentialLaw tangential, int count) {
  coefficients_of(b, kind, tangential, count);
}

void evaluate_contacts(ContactBatch& b, ContactKind kind, const ContactLawDef& law, double dt) {
  const bool stick = law.tangential == TangentialLaw::stick_slip;
  const bool point = law.sliding_velocity == SlidingVelocity::contact_point;
  if (kind == ContactKind::grain_pair) {
    if (stick) return point ? pair_stick_point(b, dt) : pair_stick_centers(b, dt);
    return point ? pair_slide_point(b, dt) : pair_slide_centers(b, dt);
  }
  if (stick) return point ? plane_stick_point(b, dt) : plane_stick_centers(b, dt);
  return point ? plane_slide_point(b, dt) : plane_slide_centers(b, dt);
}

}  // namespace psy::detail
