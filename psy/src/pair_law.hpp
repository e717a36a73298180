#pragma once
// Damping ratio and friction of a pair of materials: the first matching per-pair override of a
// contact law (scene_def.hpp, ContactLawDef::pairs), else the law's defaults.
#include <utility>

#include "psy/scene_def.hpp"

namespace psy {

// {xi, mu_d} for materials (a, b); `symmetric`: (b, a) matches too (grain-grain; grain-wall
// pairs are ordered grain material, wall material).
inline std::pair<double, double> pair_law(const ContactLawDef& law, int a, int b, bool symmetric) {
  for (const MaterialPairDef& p : law.pairs)
    if ((p.material_a == a && p.material_b == b) ||
        (symmetric && p.material_a == b && p.material_b == a))
      return {p.damping_ratio, p.friction};
  return {law.damping_ratio, law.friction};
}

}  // namespace psy
