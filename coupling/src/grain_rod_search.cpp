#include "coupling/grain_rod_search.hpp"

#include <algorithm>

#include "coupling/rod_centreline.hpp"

namespace coupling {

namespace {

// A grain within reach of site `site` at its end sphere (centre, radius) that the step's
// candidates of that site (g.pairs, sorted by site and grain) do not hold: within touch and
// their half travel, as the bins are at the grains' mid-step positions.
bool unlisted_grain_near(const RodGroup& g, GrainRodGeometry geometry, std::span<const double> grain_radius,
                         int site, const Eigen::Vector3d& centre, double radius, GrainRodSearch& search) {
  std::vector<CandidatePair> near;
  search.broad.query(std::span<const Eigen::Vector3d>(&centre, 1), std::span<const double>(&radius, 1), search.x_mid,
                     grain_radius, search.half_travel, near);
  std::vector<Eigen::Vector3d> x;  // where the step ended (the element's centreline)
  if (geometry == GrainRodGeometry::surface)
    for (int n = 0; n < g.model->node_count(); ++n) x.push_back(g.model->position(n));
  for (const CandidatePair& c : near) {
    const CandidatePair listed{site, c.grain};
    if (geometry == GrainRodGeometry::surface &&
        !touches(g, geometry, listed, grain_radius[c.grain], x, search.x_mid[c.grain], search.half_travel))
      continue;
    const auto at = std::lower_bound(g.pairs.begin(), g.pairs.end(), listed, [](const CandidatePair& p, const CandidatePair& q) {
      return p.site != q.site ? p.site < q.site : p.grain < q.grain;
    });
    if (at == g.pairs.end() || at->site != site || at->grain != c.grain) return true;
  }
  return false;
}

}  // namespace

void fill_sites(RodGroup& g, GrainRodGeometry geometry, std::span<const Eigen::Vector3d> x) {
  if (geometry == GrainRodGeometry::node_spheres) {
    g.site_centre.assign(x.begin(), x.end());
    g.site_radius = g.radius;
    return;
  }
  const auto n = static_cast<std::size_t>(g.elements.size());
  g.site_centre.resize(n);
  g.site_radius.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Ball ball = enclosing_ball(g.elements.curve(static_cast<int>(e), x));
    g.site_centre[e] = ball.centre;
    g.site_radius[e] = ball.radius + g.elements.radius[e];
  }
}

bool touches(const RodGroup& g, GrainRodGeometry geometry, const CandidatePair& c, double grain_radius,
             std::span<const Eigen::Vector3d> nodes, const Eigen::Vector3d& x, double slack) {
  const auto k = static_cast<std::size_t>(c.site);
  if (geometry == GrainRodGeometry::node_spheres) {
    const double touch = g.radius[k] + grain_radius + slack;
    return (x - nodes[k]).squaredNorm() < touch * touch;
  }
  return distance_lower_bound(g.elements.curve(c.site, nodes), x) < g.elements.radius[k] + grain_radius + slack;
}

void find_candidates(RodGroup& g, GrainRodGeometry geometry, std::span<const double> grain_radius,
                     double margin, GrainRodSearch& search) {
  g.pairs.clear();
  search.broad.query(g.site_centre, g.site_radius, search.x_mid, grain_radius, margin, g.pairs);
  // an element's ball holds much more than its tube: keep the pairs within the margin of the
  // centreline itself (the node test of the broad phase is already this one)
  if (geometry == GrainRodGeometry::surface)
    std::erase_if(g.pairs, [&](const CandidatePair& c) {
      return !touches(g, geometry, c, grain_radius[c.grain], g.node_start, search.x_mid[c.grain], margin);
    });
}

bool outran_search_margin(RodGroup& g, GrainRodGeometry geometry, std::span<const double> grain_radius,
                          double budget, GrainRodSearch& search) {
  // A node that moved farther than its share of the margin may have met a grain the broad
  // phase did not list: only such a grain, within reach of where the node ended, counts.
  const giraffe::Model& model = *g.model;
  const auto nodes = static_cast<std::size_t>(model.node_count());
  const bool surface = geometry == GrainRodGeometry::surface;
  std::vector<char> moved(nodes, 0);
  bool any = false;
  for (std::size_t n = 0; n < nodes; ++n) {
    moved[n] = (model.position(static_cast<int>(n)) - g.node_start[n]).norm() > budget ? 1 : 0;
    any = any || moved[n] != 0;
  }
  if (!any) return false;
  std::vector<Eigen::Vector3d> x(nodes);
  for (std::size_t n = 0; n < nodes; ++n) x[n] = model.position(static_cast<int>(n));
  fill_sites(g, geometry, x);  // the sites where the step ended
  for (std::size_t k = 0; k < g.site_centre.size(); ++k) {
    bool site_moved = !surface && moved[k] != 0;
    for (int a = 0; surface && a < g.elements.count[k]; ++a)
      site_moved = site_moved || moved[static_cast<std::size_t>(g.elements.nodes[k][static_cast<std::size_t>(a)])] != 0;
    if (site_moved && unlisted_grain_near(g, geometry, grain_radius, static_cast<int>(k), g.site_centre[k],
                                          g.site_radius[k], search))
      return true;
  }
  return false;
}

}  // namespace coupling
