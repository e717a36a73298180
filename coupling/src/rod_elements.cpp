#include "coupling/rod_elements.hpp"

#include <algorithm>
#include <map>

namespace coupling {

RodElements rod_elements(const giraffe::Model& model) {
  RodElements out;
  const int n = model.element_count();
  out.nodes.resize(static_cast<std::size_t>(n));
  out.count.resize(static_cast<std::size_t>(n));
  out.radius.resize(static_cast<std::size_t>(n));
  out.joint.resize(static_cast<std::size_t>(n));
  std::map<int, std::vector<std::pair<int, bool>>> ends;  // node -> (element, is its end)
  for (int e = 0; e < n; ++e) {
    const std::vector<int>& nodes = model.element_nodes(e);
    const auto k = static_cast<std::size_t>(e);
    out.count[k] = static_cast<int>(nodes.size());
    out.nodes[k] = {nodes[0], nodes[1], nodes.size() == 3 ? nodes[2] : nodes[1]};
    double r = 0.0;
    for (int node : nodes) r = std::max(r, model.contact_radius(node));
    out.radius[k] = r;
    ends[nodes.front()].push_back({e, false});
    ends[nodes.back()].push_back({e, true});
  }
  for (const auto& [node, list] : ends) {
    (void)node;
    if (list.size() != 2) continue;  // a free end (or a branch point, which a rod does not have)
    for (int s = 0; s < 2; ++s) {
      const auto [e, at_end] = list[static_cast<std::size_t>(s)];
      const auto [f, f_at_end] = list[static_cast<std::size_t>(1 - s)];
      if (model.element_rod(e) != model.element_rod(f)) continue;
      out.joint[static_cast<std::size_t>(e)][at_end ? 1 : 0] = {f, f_at_end};
    }
  }
  return out;
}

ElementCurve RodElements::curve(int e, std::span<const Vec3> x) const {
  const auto k = static_cast<std::size_t>(e);
  ElementCurve c;
  c.count = count[k];
  for (int a = 0; a < c.count; ++a)
    c.node[static_cast<std::size_t>(a)] = x[static_cast<std::size_t>(nodes[k][static_cast<std::size_t>(a)])];
  return c;
}

bool RodElements::owns(int e, std::span<const Vec3> x, const Vec3& p, const CurvePoint& mine,
                       double reach) const {
  const double mine_distance = (mine.c - p).squaredNorm();
  const double reach2 = reach * reach;
  // walk the chain both ways from e while the elements come within reach
  for (int side = 0; side < 2; ++side) {
    int from = e;
    Joint j = joint[static_cast<std::size_t>(e)][static_cast<std::size_t>(side)];
    while (j.element >= 0 && j.element != e) {
      const double d = (closest_point(curve(j.element, x), p).c - p).squaredNorm();
      if (!(d < reach2)) break;
      if (d < mine_distance || (d == mine_distance && j.element < e)) return false;
      // on to the next element, across the end of j.element that is not shared with `from`
      const int next = j.element;
      const auto& ends = joint[static_cast<std::size_t>(next)];
      j = ends[j.at_end ? 0 : 1];
      from = next;
    }
    (void)from;
  }
  return true;
}

}  // namespace coupling
