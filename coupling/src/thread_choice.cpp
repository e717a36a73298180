#include "coupling/thread_choice.hpp"

#include <string>

namespace coupling {

io::ThreadChoice threads_that_pay(int available, std::size_t grains, const giraffe::ModelDef& rods) {
  const io::ThreadChoice g = io::grain_threads(available, grains);
  if (rods.rods.empty() || g.threads > 1 || available == 1) return g;
  int elements = 0;
  for (const giraffe::RodDef& r : rods.rods)
    if (r.model != giraffe::RodModel::rigid)  // a rigid rod costs no FEM solve
      elements += static_cast<int>(r.nodes.size() - 1) / (r.element == giraffe::ElementType::quadratic ? 2 : 1);
  const std::string what = std::to_string(elements) + " rod elements in " + std::to_string(rods.rods.size()) +
                           (rods.rods.size() == 1 ? " rod" : " rods");
  const std::string grain_part = grains > 0 ? "; " + g.reason : std::string();
  if (rods.rods.size() >= 2 && elements >= kThreadedRodElements)
    return {available, what + " give giraffe concurrent work" + grain_part};
  return {1, what + " are too little work per step to share (threads pay from " +
                 std::to_string(kThreadedRodElements) + " elements in two or more rods)" + grain_part};
}

}  // namespace coupling
