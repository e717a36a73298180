#include "coupling/rod_side.hpp"

#include <algorithm>

#include "giraffe/partition.hpp"

namespace coupling {

RodSide build_rod_side(const giraffe::ModelDef& rods, GrainRodGeometry geometry) {
  RodSide side;
  giraffe::RodPartition partition = giraffe::partition_rods(rods);
  for (giraffe::RodPartition::Part& part : partition.parts) {
    RodGroup g;
    g.rods = part.rods;
    g.model = std::make_unique<giraffe::Model>(part.definition);
    g.radius.resize(static_cast<std::size_t>(g.model->node_count()));
    for (int n = 0; n < g.model->node_count(); ++n) {
      g.radius[static_cast<std::size_t>(n)] = g.model->contact_radius(n);
      side.node_radius_max = std::max(side.node_radius_max, g.model->contact_radius(n));
    }
    g.time_invariant = !part.time_dependent;
    if (geometry == GrainRodGeometry::surface) g.elements = rod_elements(*g.model);
    side.groups.push_back(std::move(g));
  }
  // Case numbering of nodes, elements and supports (rods in order).
  RodNumbering& num = side.numbering;
  bool mixed = false;
  for (const giraffe::RodDef& r : rods.rods) mixed = mixed || r.element != rods.rods.front().element;
  for (std::size_t r = 0; r < rods.rods.size(); ++r) {
    const int first_case = static_cast<int>(num.nodes.size());
    const giraffe::RodPartition::Place& place = partition.places[r];
    const RodGroup& g = side.groups[static_cast<std::size_t>(place.part)];
    const int count = g.model->rod_nodes(place.rod).count;
    for (int k = 0; k < count; ++k) num.nodes.push_back({place.part, place.first_node + k});
    for (int e = 0; e < g.model->element_count(); ++e) {
      if (g.model->element_rod(e) != place.rod) continue;
      std::vector<int> nodes;
      for (int n : g.model->element_nodes(e)) nodes.push_back(first_case + n - place.first_node);
      if (mixed && nodes.size() == 3) {  // one XDMF topology: split into two segments
        num.elements.push_back({nodes[0], nodes[1]});
        num.elements.push_back({nodes[1], nodes[2]});
      } else {
        num.elements.push_back(nodes);
      }
    }
    num.support_offset.push_back(num.support_count);
    for (const giraffe::SupportDef& s : rods.rods[r].supports)
      num.support_count += s.node == giraffe::kAllNodes ? count : 1;
  }
  return side;
}

}  // namespace coupling
