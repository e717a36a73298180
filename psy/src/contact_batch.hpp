#pragma once
// Batched evaluation of the contact laws of contact_laws.hpp (internal to psy).
// The stages gather up to contact_batch_size touching contacts into a structure of arrays,
// evaluate_contacts() runs the laws over all of them in one branch-free loop that the compiler
// vectorises, and the stages scatter the results in the contacts' order. The loop is compiled
// for several instruction sets and the best one the CPU supports is picked at load time
// (GCC target_clones), so one portable binary uses the machine's vector width. The library is
// built without FMA contraction, so every clone and the scalar remainder of the loop give the
// same bits for the same contact: results depend neither on the CPU nor on where a contact
// falls in a batch.
#include <cstdint>

#include "psy/scene_def.hpp"

namespace psy::detail {

inline constexpr int contact_batch_size = 64;

// Material constants of a pair of materials (grain-grain) or of a material and a plane.
struct PairMaterial {
  double modulus = 0.0, shear_modulus = 0.0, damping_ratio = 0.0, friction = 0.0;
};

struct ContactBatch {
  static constexpr int N = contact_batch_size;
  int count = 0;
  // Filled by the caller, per contact q < count.
  std::uint32_t pair[N], i[N], j[N];  // the caller's own indices (pair or candidate, particles)
  std::uint32_t item[N];  // and where the contact stands in the caller's own list (halo pass)
  // Grain pair: dx = x_j - x_i, gap = |dx|^2 (collect_pairs, pair_collect.hpp), touch =
  // r_i + r_j (the kernel forms n and the overlap). Plane: dx = unit normal from the grain
  // towards the plane, gap = overlap.
  alignas(64) double dx[N], dy[N], dz[N], gap[N], touch[N];
  alignas(64) double vx[N], vy[N], vz[N];  // v_j - v_i (the plane's velocity for j) [m/s]
  alignas(64) double sx[N], sy[N], sz[N];  // r_i omega_i + r_j omega_j (r_j = 0: plane)
  alignas(64) double mass_i[N], mass_j[N];  // grain: m_i, m_j; plane: m_i, unused
  alignas(64) double radius_i[N], radius_j[N];  // likewise [m]
  alignas(64) double inv_mt[N];  // 1/m_t of ContactKinematics (sliding law only)
  alignas(64) double modulus[N], shear_modulus[N], damping_ratio[N], friction[N];
  alignas(64) double touching[N];  // grain pair: 1 when in contact (else near field only)
  alignas(64) double hx[N], hy[N], hz[N];  // stick-slip history h: in, and out for the next step
  // Results: force on i, the moments on i and on j, r_i (n x f_t) and r_j (n x f_t) (Eq. 16;
  // the plane's unused), and the non-elastic part of the force (all but the Hertz spring).
  // Zero for a pair not touching.
  alignas(64) double fx[N], fy[N], fz[N], ex[N], ey[N], ez[N];
  alignas(64) double tx[N], ty[N], tz[N], ux[N], uy[N], uz[N];  // moment on i, on j
  // The factors of the laws (PairCoefficients, contact_laws.hpp) formed from the above by
  // form_coefficients: per contact, or once for the batch's life when every contact has the
  // same constants.
  alignas(64) double kn[N], dn[N], kt[N], gt[N], tangential_mass[N];
};

enum class ContactKind { grain_pair, plane };

// PairCoefficients of contacts [0, count) of b from their radii, masses and material constants
// (Eq. 8, 11, 12): kn, dn, kt, gt, tangential_mass (m_t for the sliding law, else 0).
void form_coefficients(ContactBatch& b, ContactKind kind, TangentialLaw tangential, int count);

// Runs the law over contacts [0, b.count) of b (see ContactBatch), whose coefficients are formed.
void evaluate_contacts(ContactBatch& b, ContactKind kind, const ContactLawDef& law, double dt);

}  // namespace psy::detail
