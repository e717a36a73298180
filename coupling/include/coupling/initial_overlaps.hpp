#pragma once
// Grain-rod overlaps at t = 0, refused as grain-grain and grain-wall ones are
// (io::refuse_initial_overlaps): deeper than io::kMaxInitialOverlap of the smaller of
// the two radii, the penalty energy of the overlap throws the grain off at the first step (a grain
// centred on a rod's axis, or one that swallows the rod, is not a scene any solver can mean).
// The rod is what the contact sees (/contact/grain_rod/geometry): the tube of its section radius
// around each element's centreline (the distance from rod_centreline.hpp's closest_point), or
// the node spheres of Sect. 4.
#include <string>

#include "coupling/coupling_def.hpp"

namespace coupling {

// CaseError naming the grain, the rod and the element (or node) of the first overlap too deep.
void refuse_initial_grain_rod_overlaps(const CaseDef& def, const std::string& file);

}  // namespace coupling
