#include "coupling/spacing_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "coupling/auto_parameters.hpp"

namespace coupling {

double ridge_height(double s, double r, double R) {
  const double reach = r + R;
  if (s >= 2.0 * reach) return std::numeric_limits<double>::infinity();
  return reach - std::sqrt(reach * reach - 0.25 * s * s);
}

double spacing_limit(double r, double R, double tolerance) {
  const double reach = r + R;
  const double h = std::min(tolerance * r, reach);
  return 2.0 * std::sqrt(reach * reach - (reach - h) * (reach - h));
}

std::vector<SpacingFinding> check_node_spacing(const giraffe::ModelDef& rods, double R,
                                               double tolerance) {
  std::vector<SpacingFinding> out;
  for (int i = 0; i < static_cast<int>(rods.rods.size()); ++i) {
    const giraffe::RodDef& rod = rods.rods[static_cast<std::size_t>(i)];
    if (rod.nodes.size() < 2) continue;
    SpacingFinding f;
    f.rod = i;
    f.name = rod.name;
    f.node_radius = rod_sphere(rods, i).radius;
    f.grain_radius = R;
    double length = 0.0;
    for (std::size_t k = 1; k < rod.nodes.size(); ++k) {
      const double s = (rod.nodes[k] - rod.nodes[k - 1]).norm();
      f.spacing = std::max(f.spacing, s);
      length += s;
    }
    f.passes_through = f.spacing >= 2.0 * (f.node_radius + R);
    f.ridge_height = ridge_height(f.spacing, f.node_radius, R);
    f.spacing_limit = spacing_limit(f.node_radius, R, tolerance);
    const int per = rod.element == giraffe::ElementType::linear ? 1 : 2;
    f.elements = (static_cast<int>(rod.nodes.size()) - 1) / per;
    f.elements_needed = std::ceil(length / (per * f.spacing_limit) - 1e-9);
    if (f.passes_through || f.ridge_height > tolerance * f.node_radius) out.push_back(f);
  }
  return out;
}

namespace {

// `rod "a"`, or `rods "a", "b", "c" and 81 more (84 rods)`.
std::string rod_names(const std::vector<const SpacingFinding*>& set) {
  constexpr std::size_t kNamed = 3;
  std::string s = set.size() == 1 ? "rod " : "rods ";
  for (std::size_t k = 0; k < set.size() && k < kNamed; ++k)
    s += (k == 0 ? "\"" : ", \"") + set[k]->name + "\"";
  if (set.size() > kNamed)
    s += " and " + std::to_string(set.size() - kNamed) + " more (" + std::to_string(set.size()) + " rods)";
  return s;
}

bool same_numbers(const SpacingFinding& a, const SpacingFinding& b) {
  return a.node_radius == b.node_radius && a.grain_radius == b.grain_radius && a.spacing == b.spacing &&
         a.passes_through == b.passes_through && a.elements == b.elements && a.elements_needed == b.elements_needed;
}

std::string describe(const std::vector<const SpacingFinding*>& set, double tolerance) {
  const SpacingFinding& f = *set.front();
  const std::string who = rod_names(set);
  char buf[640];
  if (f.passes_through)
    std::snprintf(buf, sizeof buf,
                  "warning: %s: node spacing %.4g m >= 2 (r + R) = %.4g m: a grain of "
                  "radius %.4g m passes between its contact spheres (r = %.4g m) without touching "
                  "them (Sect. 4). Spacing <= %.4g m (>= %.0f elements instead of %d) keeps ridges "
                  "below %.0f %% of r.",
                  who.c_str(), f.spacing, 2.0 * (f.node_radius + f.grain_radius),
                  f.grain_radius, f.node_radius, f.spacing_limit, f.elements_needed, f.elements,
                  100.0 * tolerance);
  else
    std::snprintf(buf, sizeof buf,
                  "warning: %s: node spacing %.4g m leaves ridges %.3g m deep (%.1f %% of "
                  "the rod radius %.4g m) between its contact spheres for grains of radius %.4g m "
                  "(Sect. 4). Spacing <= %.4g m (>= %.0f elements instead of %d) keeps them below "
                  "%.0f %%.",
                  who.c_str(), f.spacing, f.ridge_height, 100.0 * f.ridge_height / f.node_radius,
                  f.node_radius, f.grain_radius, f.spacing_limit, f.elements_needed, f.elements,
                  100.0 * tolerance);
  return buf;
}

}  // namespace

std::string describe(const SpacingFinding& f, double tolerance) { return describe({&f}, tolerance); }

std::vector<std::string> describe(const std::vector<SpacingFinding>& findings, double tolerance) {
  std::vector<std::vector<const SpacingFinding*>> sets;
  for (const SpacingFinding& f : findings) {
    auto it = std::find_if(sets.begin(), sets.end(), [&](const auto& set) { return same_numbers(*set.front(), f); });
    if (it == sets.end()) sets.push_back({&f});
    else it->push_back(&f);
  }
  std::vector<std::string> lines;
  for (const auto& set : sets) lines.push_back(describe(set, tolerance));
  return lines;
}

}  // namespace coupling
