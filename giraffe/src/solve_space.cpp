// Solve spaces: the rods solved together in one Newton solve. Rods joined by welds always share
// a space; rods whose pinball spheres overlap at the start of a step (possible rod-rod contact)
// share it for that step. Rods of different spaces do not interact within the step, so each
// space is solved on its own (Model::step): a field of independent rods costs the sum of small
// solves, and a space at rest that nothing touches is not solved at all.
#include "model_impl.hpp"

#include "disjoint_sets.hpp"

#include <algorithm>

namespace giraffe {

namespace {

/// Caches at most this many component spaces (contact topologies come and go).
constexpr std::size_t kSpaceCacheLimit = 256;

}  // namespace

SolveSpace& Model::Impl::space_of(const std::vector<int>& rods) {
  const bool all = rods.size() == rod_range.size();
  std::unique_ptr<SolveSpace>* slot = &whole;
  if (!all) {
    if (component_spaces.size() >= kSpaceCacheLimit && component_spaces.find(rods) == component_spaces.end())
      component_spaces.clear();
    slot = &component_spaces[rods];
  }
  if (*slot) return **slot;
  auto s = std::make_unique<SolveSpace>(def.solver.linear_solver);
  s->rods = rods;
  s->whole = all;
  std::vector<char> in_rod(rod_range.size(), 0);
  for (int r : rods) in_rod[static_cast<std::size_t>(r)] = 1;
  for (std::size_t e = 0; e < elements.size(); ++e)
    if (in_rod[static_cast<std::size_t>(elements[e].rod)]) s->elements.push_back(static_cast<int>(e));
  s->solves.assign(x.size(), 0);
  for (int r : rods) {
    const NodeRange range = rod_range[static_cast<std::size_t>(r)];
    for (int i = range.first; i < range.first + range.count; ++i) {
      s->nodes.push_back(i);
      s->solves[static_cast<std::size_t>(i)] = 1;
      s->equation_nodes.push_back(dof_node[static_cast<std::size_t>(i)]);
    }
  }
  std::sort(s->nodes.begin(), s->nodes.end());
  std::sort(s->equation_nodes.begin(), s->equation_nodes.end());
  s->equation_nodes.erase(std::unique(s->equation_nodes.begin(), s->equation_nodes.end()), s->equation_nodes.end());
  for (std::size_t k = 0; k < supports.size(); ++k)
    if (s->solves[static_cast<std::size_t>(supports[k].node)]) s->supports.push_back(static_cast<int>(k));
  for (std::size_t l = 0; l < def.loads.size(); ++l)
    if (in_rod[static_cast<std::size_t>(def.loads[l].rod)]) s->loads.push_back(static_cast<int>(l));
  // free equations of the space in (equation node, component) order, as the model numbers them
  s->equation.assign(equation.size(), -1);
  for (int n : s->equation_nodes)
    for (int k = 0; k < 6; ++k)
      if (equation[static_cast<std::size_t>(6 * n + k)] >= 0) s->equation[static_cast<std::size_t>(6 * n + k)] = s->free_equations++;
  build_element_pattern(*s);
  *slot = std::move(s);
  return **slot;
}

std::vector<std::vector<int>> Model::Impl::components() const {
  DisjointSets sets(static_cast<int>(rod_range.size()));
  for (const WeldDef& w : def.joints)
    for (std::size_t k = 1; k < w.members.size(); ++k) sets.join(w.members[0].rod, w.members[k].rod);
  for (const auto& p : step_pairs)
    sets.join(elements[static_cast<std::size_t>(p[0])].rod, elements[static_cast<std::size_t>(p[1])].rod);
  return sets.sets();
}

bool Model::Impl::space_at_rest(const SolveSpace& s, double horizon) const {
  // contact candidates inside the space do not matter: every rod they join is at rest, so no gap
  // changes and no contact starts
  std::vector<char> in_rod(rod_range.size(), 0);
  for (int r : s.rods) in_rod[static_cast<std::size_t>(r)] = 1;
  return rods_at_rest(in_rod, horizon, 1e-12);
}

}  // namespace giraffe
