#include "coupling/motion_sampling.hpp"

#include <string>

namespace coupling {

std::vector<io::PrescribedFrequency> prescribed_frequencies(const CaseDef& def, double dem_dt, double fem_dt) {
  std::vector<io::PrescribedFrequency> out = io::wall_frequencies(def.scene, dem_dt);
  const auto sine = [](const giraffe::HistoryDef& h) { return h.type == giraffe::HistoryType::sine; };
  for (std::size_t r = 0; r < def.rods.rods.size(); ++r) {
    const std::vector<giraffe::SupportDef>& supports = def.rods.rods[r].supports;
    for (std::size_t s = 0; s < supports.size(); ++s)
      if (supports[s].motion && sine(supports[s].motion->history))
        out.push_back({"/rods/" + std::to_string(r) + "/supports/" + std::to_string(s) + "/motion/frequency",
                       supports[s].motion->history.frequency, fem_dt});
  }
  for (std::size_t l = 0; l < def.rods.loads.size(); ++l)
    if (sine(def.rods.loads[l].history))
      out.push_back({"/loads/" + std::to_string(l) + "/history/frequency", def.rods.loads[l].history.frequency, fem_dt});
  return out;
}

}  // namespace coupling
