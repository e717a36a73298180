// Solve spaces: the rods solved together in one Newton solve. Rods joined by welds always share
// a space; rods whose pinball spheres overlap at the start of a step (possible rod-rod contact)
// share it for that step. Rods of different spaces do not interact within the step, so each
// space is solved on its own (Model::step): a field of independent rods costs the sum of small
// solves, and a space at rest that nothing touches is not solved at all.
#include "solve_space.hpp"

#include "disjoint_sets.hpp"
#include "rod_contact.hpp"
#include "rod_state.hpp"

#include <algorithm>
#include <cmath>

namespace giraffe {

namespace {

/// Caches at most this many component spaces (contact topologies come and go).
constexpr std::size_t kSpaceCacheLimit = 256;

}  // namespace

std::vector<std::pair<int, int>> extra_block_key(const std::vector<ExtraBlock>& blocks) {
  std::vector<std::pair<int, int>> key;
  for (const ExtraBlock& b : blocks) key.emplace_back(b.row, b.col);
  std::sort(key.begin(), key.end());
  key.erase(std::unique(key.begin(), key.end()), key.end());
  return key;
}

SolveSpace::SolveSpace(const Topology& topo, const std::vector<int>& rod_set)
    : rods(rod_set), whole(rod_set.size() == topo.rod_range.size()), lu(topo.def.solver.linear_solver) {
  std::vector<char> in_rod(topo.rod_range.size(), 0);
  for (int r : rods) in_rod[static_cast<std::size_t>(r)] = 1;
  for (std::size_t e = 0; e < topo.elements.size(); ++e)
    if (in_rod[static_cast<std::size_t>(topo.elements[e].rod)]) elements.push_back(static_cast<int>(e));
  solves.assign(topo.node_count(), 0);
  for (int r : rods) {
    const NodeRange range = topo.rod_range[static_cast<std::size_t>(r)];
    for (int i = range.first; i < range.first + range.count; ++i) {
      nodes.push_back(i);
      solves[static_cast<std::size_t>(i)] = 1;
      equation_nodes.push_back(topo.dof_node[static_cast<std::size_t>(i)]);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  std::sort(equation_nodes.begin(), equation_nodes.end());
  equation_nodes.erase(std::unique(equation_nodes.begin(), equation_nodes.end()), equation_nodes.end());
  for (std::size_t k = 0; k < topo.supports.size(); ++k)
    if (solves[static_cast<std::size_t>(topo.supports[k].node)]) supports.push_back(static_cast<int>(k));
  for (std::size_t l = 0; l < topo.def.loads.size(); ++l)
    if (in_rod[static_cast<std::size_t>(topo.def.loads[l].rod)]) loads.push_back(static_cast<int>(l));
  // free equations of the space in (equation node, component) order, as the model numbers them
  equation.assign(topo.equation.size(), -1);
  for (int n : equation_nodes)
    for (int k = 0; k < 6; ++k)
      if (topo.equation[static_cast<std::size_t>(6 * n + k)] >= 0)
        equation[static_cast<std::size_t>(6 * n + k)] = free_equations++;
  rigid = std::all_of(rods.begin(), rods.end(), [&](int r) { return topo.rigid_of_rod[static_cast<std::size_t>(r)] >= 0; });
  if (rigid) return;  // moved to its prescribed state (rigid_step.cpp), never solved
  build_pattern(topo);
  color_elements(topo);
}

void SolveSpace::build_pattern(const Topology& topo) {
  numbering = FreeNumbering(equation);
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(topo.equation_nodes));
  for (int n : equation_nodes) rows[static_cast<std::size_t>(n)].push_back(n);
  for (int i : elements)
    for (int a : topo.elements[static_cast<std::size_t>(i)].nodes)
      for (int b : topo.elements[static_cast<std::size_t>(i)].nodes)
        rows[static_cast<std::size_t>(topo.dof_node[static_cast<std::size_t>(b)])].push_back(
            topo.dof_node[static_cast<std::size_t>(a)]);
  element_pattern = BlockPattern(numbering, std::move(rows), free_equations);
  // value slot of every entry of every element matrix (column-major, as Eigen stores it)
  element_slot_offset.assign(topo.elements.size(), -1);
  element_slots.clear();
  for (int i : elements) {
    const ElementRef& e = topo.elements[static_cast<std::size_t>(i)];
    element_slot_offset[static_cast<std::size_t>(i)] = static_cast<int>(element_slots.size());
    const int dofs = 6 * e.order;
    for (int j = 0; j < dofs; ++j) {
      const int cn = topo.dof_node[static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(j / 6)])];
      for (int r = 0; r < dofs; ++r) {
        const int rn = topo.dof_node[static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(r / 6)])];
        element_slots.push_back(element_pattern.slot(rn, r % 6, cn, j % 6));
      }
    }
  }
}

void SolveSpace::color_elements(const Topology& topo) {
  // greedy colouring in element order: an element takes the lowest colour not used by any
  // element sharing one of its equation nodes (2 colours for a chain of elements)
  element_colors.clear();
  std::vector<std::vector<int>> node_colors(static_cast<std::size_t>(topo.equation_nodes));
  for (int i : elements) {
    const ElementRef& e = topo.elements[static_cast<std::size_t>(i)];
    std::vector<int> used;
    for (int a : e.nodes) {
      const auto& c = node_colors[static_cast<std::size_t>(topo.dof_node[static_cast<std::size_t>(a)])];
      used.insert(used.end(), c.begin(), c.end());
    }
    int color = 0;
    while (std::find(used.begin(), used.end(), color) != used.end()) ++color;
    if (color == static_cast<int>(element_colors.size())) element_colors.emplace_back();
    element_colors[static_cast<std::size_t>(color)].push_back(i);
    for (int a : e.nodes) node_colors[static_cast<std::size_t>(topo.dof_node[static_cast<std::size_t>(a)])].push_back(color);
  }
}

SolveSpace& SpaceCache::space_of(const Topology& topo, const std::vector<int>& rods) {
  const bool all = rods.size() == topo.rod_range.size();
  std::unique_ptr<SolveSpace>* slot = &whole;
  if (!all) {
    if (components.size() >= kSpaceCacheLimit && components.find(rods) == components.end()) components.clear();
    slot = &components[rods];
  }
  if (!*slot) *slot = std::make_unique<SolveSpace>(topo, rods);
  return **slot;
}

void SpaceCache::find_contact_pairs(const Topology& topo, const RodState& state) {
  step_pairs.clear();
  step_pairs_state = state.step_count;
  step_pairs_time = state.t;
  if (!topo.def.rod_rod.enabled) return;
  const std::vector<ElementRef>& elements = topo.elements;
  std::vector<Vector3d> centers(elements.size());
  std::vector<double> radii(elements.size());
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const ElementRef& e = elements[i];
    const Vector3d c = 0.5 * (state.x[static_cast<std::size_t>(e.nodes.front())] + state.x[static_cast<std::size_t>(e.nodes.back())]);
    double r = 0.0;
    for (int n : e.nodes) r = std::max(r, (state.x[static_cast<std::size_t>(n)] - c).norm());
    // pinball sphere: element extent + contact radius, plus one radius of motion margin per step
    centers[i] = c;
    radii[i] = r + 2.0 * topo.rod_radius[static_cast<std::size_t>(e.rod)];
  }
  for (const auto& p : pinball_pairs(centers, radii)) {
    const ElementRef& a = elements[static_cast<std::size_t>(p[0])];
    const ElementRef& b = elements[static_cast<std::size_t>(p[1])];
    // Remark 2, with neighbours excluded by arc length: elements closer along the rod than twice
    // the contact diameter touch in the straight rod already whenever the elements are shorter
    // than the diameter (a node of one and the next-but-one element are one element length apart)
    if (a.rod == b.rod &&
        (!topo.def.rod_rod.self_contact || std::abs(p[0] - p[1]) <= 1 ||
         std::max(a.arc_start, b.arc_start) - std::min(a.arc_end, b.arc_end) <
             4.0 * topo.rod_radius[static_cast<std::size_t>(a.rod)]))
      continue;
    bool shared = false;  // welded neighbours
    for (int na : a.nodes)
      for (int nb : b.nodes)
        shared = shared || topo.dof_node[static_cast<std::size_t>(na)] == topo.dof_node[static_cast<std::size_t>(nb)];
    if (!shared) step_pairs.push_back(p);
  }
}

std::vector<std::vector<int>> SpaceCache::components_of_step(const Topology& topo) const {
  DisjointSets sets(static_cast<int>(topo.rod_range.size()));
  for (const WeldDef& w : topo.def.joints)
    for (std::size_t k = 1; k < w.members.size(); ++k) sets.join(w.members[0].rod, w.members[k].rod);
  for (const auto& p : step_pairs)
    sets.join(topo.elements[static_cast<std::size_t>(p[0])].rod, topo.elements[static_cast<std::size_t>(p[1])].rod);
  return sets.sets();
}

void SpaceCache::assign_pairs(const Topology& topo, SolveSpace& sp) const {
  sp.contact_pairs.clear();
  for (const auto& p : step_pairs)
    if (sp.whole || sp.solves[static_cast<std::size_t>(topo.elements[static_cast<std::size_t>(p[0])].nodes.front())])
      sp.contact_pairs.push_back(p);
  sp.pair_ownership.assign(sp.contact_pairs.size(), -1);  // node rules decided afresh each solve
}

}  // namespace giraffe
