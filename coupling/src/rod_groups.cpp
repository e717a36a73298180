#include "coupling/rod_groups.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "coupling/auto_parameters.hpp"

namespace coupling {

namespace {

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i) {
    while (parent[static_cast<std::size_t>(i)] != i)
      i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  }
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// Supported reference nodes of a rod and how far the rod can reach from them [m].
struct Anchors {
  std::vector<Eigen::Vector3d> points;
  double reach = std::numeric_limits<double>::infinity();
};

Anchors anchors(const giraffe::ModelDef& def, int r) {
  const giraffe::RodDef& rod = def.rods[static_cast<std::size_t>(r)];
  Anchors a;
  double length = 0.0, travel = 0.0;
  for (std::size_t k = 1; k < rod.nodes.size(); ++k) length += (rod.nodes[k] - rod.nodes[k - 1]).norm();
  for (const giraffe::SupportDef& s : rod.supports) {
    if (s.node == giraffe::kAllNodes) {
      a.points.insert(a.points.end(), rod.nodes.begin(), rod.nodes.end());
    } else if (s.node >= 0 && s.node < static_cast<int>(rod.nodes.size())) {
      a.points.push_back(rod.nodes[static_cast<std::size_t>(s.node)]);
    }
    if (s.motion) travel = std::max(travel, s.motion->amplitude.norm());
  }
  if (!a.points.empty()) a.reach = length + travel;
  return a;
}

}  // namespace

std::vector<std::vector<int>> rod_groups(const giraffe::ModelDef& def) {
  const int n = static_cast<int>(def.rods.size());
  DisjointSets sets(n);
  for (const giraffe::WeldDef& w : def.joints)
    for (const giraffe::WeldDef::Member& m : w.members)
      if (m.rod < 0 || m.rod >= n)
        throw std::runtime_error("joints: weld member rod index " + std::to_string(m.rod) +
                                 " out of range");
  for (const giraffe::WeldDef& w : def.joints)
    for (std::size_t k = 1; k < w.members.size(); ++k) sets.join(w.members[0].rod, w.members[k].rod);
  if (def.rod_rod.enabled) {
    std::vector<Anchors> a(static_cast<std::size_t>(n));
    std::vector<double> radius(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      a[static_cast<std::size_t>(i)] = anchors(def, i);
      radius[static_cast<std::size_t>(i)] = rod_sphere(def, i).radius;
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Anchors& ai = a[static_cast<std::size_t>(i)];
        const Anchors& aj = a[static_cast<std::size_t>(j)];
        const double limit = ai.reach + aj.reach + radius[static_cast<std::size_t>(i)] +
                             radius[static_cast<std::size_t>(j)];
        bool near = !(limit < std::numeric_limits<double>::infinity());
        for (std::size_t p = 0; !near && p < ai.points.size(); ++p)
          for (std::size_t q = 0; !near && q < aj.points.size(); ++q)
            near = (ai.points[p] - aj.points[q]).norm() <= limit;
        if (near) sets.join(i, j);
      }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> slot(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int root = sets.find(i);
    if (slot[static_cast<std::size_t>(root)] < 0) {
      slot[static_cast<std::size_t>(root)] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(slot[static_cast<std::size_t>(root)])].push_back(i);
  }
  return groups;
}

giraffe::ModelDef group_definition(const giraffe::ModelDef& def, const std::vector<int>& rods) {
  giraffe::ModelDef g = def;
  g.rods.clear();
  g.joints.clear();
  g.loads.clear();
  std::vector<int> local(def.rods.size(), -1);
  for (std::size_t k = 0; k < rods.size(); ++k) {
    local[static_cast<std::size_t>(rods[k])] = static_cast<int>(k);
    g.rods.push_back(def.rods[static_cast<std::size_t>(rods[k])]);
  }
  for (giraffe::WeldDef w : def.joints) {
    if (w.members.empty() || local[static_cast<std::size_t>(w.members[0].rod)] < 0) continue;
    for (auto& m : w.members) m.rod = local[static_cast<std::size_t>(m.rod)];
    g.joints.push_back(w);
  }
  for (giraffe::LoadDef l : def.loads) {
    if (l.rod < 0 || l.rod >= static_cast<int>(def.rods.size()))
      throw std::runtime_error("loads: rod index " + std::to_string(l.rod) + " out of range");
    if (local[static_cast<std::size_t>(l.rod)] < 0) continue;
    l.rod = local[static_cast<std::size_t>(l.rod)];
    g.loads.push_back(l);
  }
  return g;
}

}  // namespace coupling
