#include "skin_choice.hpp"

#include <algorithm>
#include <cmath>

namespace psy::detail {

double skin_cost(const SkinCounts& c, double s) {
  const double d = std::max(2.0 * c.r_mean, c.near_field_cutoff);
  const double h = std::max(2.0 * c.r_max, c.near_field_cutoff);
  const double pairs = static_cast<double>(c.pairs) * std::pow((d + s) / (d + c.skin), 3);
  const double tests = static_cast<double>(c.candidates) * std::pow((h + s) / (h + c.skin), 3);
  const double grains = static_cast<double>(c.grains);
  const double build = skin_cost_grain * grains +
                       skin_cost_plane * grains * static_cast<double>(c.planes) +
                       skin_cost_candidate * tests + skin_cost_pair * pairs;
  // rebuilds per step 1 / T(s) = 2 u / s, at most one per step
  const double rebuilds = std::min(1.0, 2.0 * c.displacement / s);
  return pairs + build * rebuilds;
}

double choose_skin(const SkinCounts& c) {
  constexpr int steps = 64;
  double best = 0.0, best_cost = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double s = c.r_mean * skin_min_radii *
                     std::pow(skin_max_radii / skin_min_radii, static_cast<double>(k) / (steps - 1));
    const double e = skin_cost(c, s);
    if (k == 0 || e < best_cost) best = s, best_cost = e;
  }
  return best;
}

}  // namespace psy::detail
