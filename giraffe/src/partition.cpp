// Independent parts of a rod model (partition.hpp).
#include "giraffe/partition.hpp"

#include "disjoint_sets.hpp"
#include "giraffe/section.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace giraffe {

namespace {

// Supported reference nodes of a rod and how far the rod can reach from them [m].
struct Anchors {
  std::vector<Eigen::Vector3d> points;
  double reach = std::numeric_limits<double>::infinity();
};

Anchors anchors(const RodDef& rod) {
  Anchors a;
  double length = 0.0, travel = 0.0;
  for (std::size_t k = 1; k < rod.nodes.size(); ++k) length += (rod.nodes[k] - rod.nodes[k - 1]).norm();
  for (const SupportDef& s : rod.supports) {
    if (s.node == kAllNodes) {
      a.points.insert(a.points.end(), rod.nodes.begin(), rod.nodes.end());
    } else if (s.node >= 0 && s.node < static_cast<int>(rod.nodes.size())) {
      a.points.push_back(rod.nodes[static_cast<std::size_t>(s.node)]);
    }
    if (s.motion) travel = std::max(travel, s.motion->amplitude.norm());
  }
  if (!a.points.empty()) a.reach = length + travel;
  return a;
}

// Joins the rods that could touch over the run (the bound of partition.hpp).
void join_reachable(const ModelDef& def, DisjointSets& sets) {
  const std::size_t n = def.rods.size();
  std::vector<Anchors> a(n);
  std::vector<double> radius(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = anchors(def.rods[i]);
    radius[i] = section_constants(def.rods[i], def.materials).radius;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double limit = a[i].reach + a[j].reach + radius[i] + radius[j];
      bool near = !(limit < std::numeric_limits<double>::infinity());
      for (std::size_t p = 0; !near && p < a[i].points.size(); ++p)
        for (std::size_t q = 0; !near && q < a[j].points.size(); ++q)
          near = (a[i].points[p] - a[j].points[q]).norm() <= limit;
      if (near) sets.join(static_cast<int>(i), static_cast<int>(j));
    }
}

// The definition of one part: its rods in the given order, their welds and loads (remapped).
ModelDef part_definition(const ModelDef& def, const std::vector<int>& rods) {
  ModelDef g = def;
  g.rods.clear();
  g.joints.clear();
  g.loads.clear();
  std::vector<int> local(def.rods.size(), -1);
  for (std::size_t k = 0; k < rods.size(); ++k) {
    local[static_cast<std::size_t>(rods[k])] = static_cast<int>(k);
    g.rods.push_back(def.rods[static_cast<std::size_t>(rods[k])]);
  }
  for (WeldDef w : def.joints) {
    if (w.members.empty() || local[static_cast<std::size_t>(w.members[0].rod)] < 0) continue;
    for (auto& m : w.members) m.rod = local[static_cast<std::size_t>(m.rod)];
    g.joints.push_back(w);
  }
  for (LoadDef l : def.loads) {
    if (local[static_cast<std::size_t>(l.rod)] < 0) continue;
    l.rod = local[static_cast<std::size_t>(l.rod)];
    g.loads.push_back(l);
  }
  return g;
}

void check_rod_indices(const ModelDef& def) {
  const int n = static_cast<int>(def.rods.size());
  for (const WeldDef& w : def.joints)
    for (const WeldDef::Member& m : w.members)
      if (m.rod < 0 || m.rod >= n)
        throw std::invalid_argument("joints: weld member rod index " + std::to_string(m.rod) + " out of range");
  for (const LoadDef& l : def.loads)
    if (l.rod < 0 || l.rod >= n) throw std::invalid_argument("loads: rod index " + std::to_string(l.rod) + " out of range");
}

}  // namespace

RodPartition partition_rods(const ModelDef& def) {
  check_rod_indices(def);
  DisjointSets sets(static_cast<int>(def.rods.size()));
  for (const WeldDef& w : def.joints)
    for (std::size_t k = 1; k < w.members.size(); ++k) sets.join(w.members[0].rod, w.members[k].rod);
  if (def.rod_rod.enabled) join_reachable(def, sets);
  RodPartition out;
  out.places.resize(def.rods.size());
  for (std::vector<int>& rods : sets.sets()) {
    RodPartition::Part part;
    part.definition = part_definition(def, rods);
    int first = 0;
    for (std::size_t k = 0; k < rods.size(); ++k) {
      const std::size_t r = static_cast<std::size_t>(rods[k]);
      out.places[r] = {static_cast<int>(out.parts.size()), static_cast<int>(k), first};
      first += static_cast<int>(def.rods[r].nodes.size());
      for (const SupportDef& s : def.rods[r].supports) part.time_dependent = part.time_dependent || s.motion.has_value();
    }
    part.time_dependent = part.time_dependent || !part.definition.loads.empty();
    part.rods = std::move(rods);
    out.parts.push_back(std::move(part));
  }
  return out;
}

}  // namespace giraffe
