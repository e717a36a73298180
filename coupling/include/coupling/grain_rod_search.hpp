#pragma once
// The grain-rod search of a host step (rod_solve.cpp) over the grains binned at mid-step
// (GrainRodSearch, broad_phase.hpp): each rod group's candidate grains, and the watch for a rod
// node that outran the search margin towards a grain it was not paired with.
#include <span>

#include <Eigen/Core>

#include "coupling/coupling_def.hpp"
#include "coupling/rod_side.hpp"

namespace coupling {

// The broad phase's spheres of a group's sites at the node positions x (g.site_centre,
// g.site_radius): each node's contact sphere, or each element's ball grown by its radius.
void fill_sites(RodGroup& g, GrainRodGeometry geometry, std::span<const Eigen::Vector3d> x);

// Whether the pair's grain (radius grain_radius) at x may be within `slack` of touching the
// rods at the node positions `nodes` (no law; slack 0: may touch): exact for the node spheres,
// a lower bound of the distance to an element's centreline for the surface (rod_centreline.hpp).
bool touches(const RodGroup& g, GrainRodGeometry geometry, const CandidatePair& c, double grain_radius,
             std::span<const Eigen::Vector3d> nodes, const Eigen::Vector3d& x, double slack = 0.0);

// g.pairs: the grains binned in `search` within `margin` of the group's sites (g.site_centre,
// g.site_radius at g.node_start), then for the surface within it of the centreline itself.
void find_candidates(RodGroup& g, GrainRodGeometry geometry, std::span<const double> grain_radius,
                     double margin, GrainRodSearch& search);

// Whether a node of the group that moved farther than `budget` over the step (its share of the
// margin) ended within reach of a grain the step's candidates do not pair it with (so that
// contact may start a step late). Leaves g.site_centre, g.site_radius at the step's end.
bool outran_search_margin(RodGroup& g, GrainRodGeometry geometry, std::span<const double> grain_radius,
                          double budget, GrainRodSearch& search);

}  // namespace coupling
