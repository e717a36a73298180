// The fixed description of a model (topology.hpp): round-off floors and the drive test.
#include "topology.hpp"

#include "history.hpp"

#include <algorithm>
#include <limits>

namespace giraffe {

std::vector<int> Topology::all_rods() const {
  std::vector<int> r(rod_range.size());
  for (std::size_t k = 0; k < r.size(); ++k) r[k] = static_cast<int>(k);
  return r;
}

// Absolute round-off floors of the residual norms (they only add acceptance). An element force
// is a difference of terms of size EA |x| / L_e, each with a relative error of eps_machine, so a
// rod at rest or in rigid motion leaves |R_u| ~ eps EA (model size / L_min) however exact the
// state; the moment part likewise ~ eps EI (model size / L_min) / L_min, or the round-off forces
// times L_min. c = 1e3 allows for the accumulation of that error over the summands of a node and
// over the nodes in the norm (random round-off grows like sqrt(n): 1e3 covers ~1e6
// contributions) and for the triad updates, while still lying orders of magnitude below a
// physical out-of-balance.
std::pair<double, double> Topology::roundoff_floors() const {
  const double eps = std::numeric_limits<double>::epsilon();
  const double scale_ratio = model_size / min_element_length;
  const double floor_f = kRoundoffFactor * eps * max_axial_stiffness * scale_ratio;
  const double floor_m = std::max(kRoundoffFactor * eps * max_bending_stiffness * scale_ratio / min_element_length,
                                  floor_f * min_element_length);
  return {floor_f, floor_m};
}

bool Topology::rods_undriven(const std::vector<char>& in_rod, double t, double horizon) const {
  if (def.gravity.squaredNorm() > 0.0) return false;
  for (const LoadDef& load : def.loads) {
    if (!in_rod[static_cast<std::size_t>(load.rod)] || (load.force.squaredNorm() == 0.0 && load.moment.squaredNorm() == 0.0)) continue;
    // sampled over [t, t + horizon]: any non-zero value counts as active
    for (int k = 0; k <= 8; ++k)
      if (evaluate(load.history, t + horizon * k / 8.0) != 0.0) return false;
  }
  for (const SupportEntry& s : supports)
    if (in_rod[static_cast<std::size_t>(s.rod)] && s.motion != nullptr && s.motion->amplitude.squaredNorm() > 0.0) return false;
  return true;
}

}  // namespace giraffe
