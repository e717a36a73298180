#pragma once
// The caveat of Sect. 4: a rod is seen by grains as a chain of spheres of its cross-section
// radius r on its nodes. Two neighbouring spheres s apart leave
//   * a gap a grain of radius R passes through without touching either when s >= 2 (r + R);
//   * otherwise a "ridge": a grain resting between the spheres sits deeper than on a node by
//       h = (r + R) - sqrt((r + R)^2 - s^2 / 4)                                        [m]
//     so the envelope it feels is corrugated with depth h and slope up to asin(s / (2 (r + R))).
// The check flags a rod whose largest reference node spacing gives h > tolerance * r, and says
// which spacing (and element count) would not:
//       s_max = 2 sqrt((r + R)^2 - (r + R - tolerance r)^2).
#include <string>
#include <vector>

#include "giraffe/model_def.hpp"

namespace coupling {

inline constexpr double kRidgeTolerance = 0.05;  // h / r above which a rod is flagged

struct SpacingFinding {
  int rod = 0;
  std::string name;
  double node_radius = 0.0;    // r [m]
  double grain_radius = 0.0;   // R [m], the smallest grain
  double spacing = 0.0;        // largest distance of consecutive reference nodes [m]
  bool passes_through = false; // s >= 2 (r + R)
  double ridge_height = 0.0;   // h [m] (when not passing through)
  double spacing_limit = 0.0;  // s_max [m]
  double elements_needed = 0;  // elements of the rod's type giving a spacing <= s_max (a double:
                               // a long rod at a fine spacing needs more than an int holds)
  int elements = 0;            // elements it has
};

// Ridge depth h for spacing s, node radius r and grain radius R; infinity when s >= 2 (r + R).
double ridge_height(double spacing, double node_radius, double grain_radius);
// s_max for a ridge depth of tolerance * r.
double spacing_limit(double node_radius, double grain_radius, double tolerance = kRidgeTolerance);

// One finding per rod whose spacing fails the check against grains of radius `grain_radius`.
std::vector<SpacingFinding> check_node_spacing(const giraffe::ModelDef& rods, double grain_radius,
                                               double tolerance = kRidgeTolerance);
// One line of text for stderr.
std::string describe(const SpacingFinding& f, double tolerance = kRidgeTolerance);
// One line per set of findings with the same numbers (a screen of like rods: one line naming the
// first rods and the count), in the order of their first rod.
std::vector<std::string> describe(const std::vector<SpacingFinding>& findings, double tolerance = kRidgeTolerance);

}  // namespace coupling
