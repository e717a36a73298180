#include "coupling/contact_watch.hpp"

#include <algorithm>
#include <cmath>
#include <vector>


namespace coupling {

ContactFindings inspect_contacts(std::span<const CandidatePair> pairs,
                                 std::span<const GrainRodResponse> responses,
                                 std::span<const ContactSite> sites,
                                 std::span<const Vec3> grain_start, std::span<const Vec3> grain_end,
                                 std::span<const double> grain_radius) {
  ContactFindings out;
  std::vector<std::uint32_t> passed, deep;  // grains counted in this solve
  auto once = [](std::vector<std::uint32_t>& seen, std::uint32_t grain) {
    if (std::find(seen.begin(), seen.end(), grain) != seen.end()) return false;
    seen.push_back(grain);
    return true;
  };
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const GrainRodResponse& r = responses[k];
    if (!r.active) continue;
    const std::uint32_t i = pairs[k].grain;
    const ContactSite& site = sites[k];
    const Vec3& axis = site.axis;
    const Vec3 d0 = grain_start[i] - site.start;
    const Vec3 d1 = grain_end[i] - site.end;
    const Vec3 p0 = d0 - d0.dot(axis) * axis, p1 = d1 - d1.dot(axis) * axis;
    if (p0.dot(p1) < 0.0) {
      // Where the centre crossed the axis line (linear in the step): within the rod's radius
      // along the axis, i.e. through the rod, not past a free end.
      const double s = p0.norm() / (p0.norm() + p1.norm());
      const double along = d0.dot(axis) + s * (d1.dot(axis) - d0.dot(axis));
      if (std::abs(along) < site.radius && once(passed, i)) ++out.pass_through;
    }
    const double reach = site.radius + grain_radius[i];
    const double smaller = std::min(site.radius, grain_radius[i]);
    if (d0.squaredNorm() >= reach * reach && -r.gap > smaller) {
      out.deepest = std::max(out.deepest, -r.gap / smaller);
      if (once(deep, i)) ++out.deep_first_contact;
    }
  }
  return out;
}

}  // namespace coupling
