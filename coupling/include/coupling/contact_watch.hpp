#pragma once
// What a converged grain-rod solve reveals about contacts the step could not resolve:
//   pass-through:       a grain in contact at the step's end whose centre crossed the axis of
//                       the rod where it touches during the step (the component of its offset
//                       from the contact site normal to the rod's axis there changed sign, at a
//                       point within the rod's radius along the axis: through the rod, not
//                       past a free end), i.e. the penalty did not stop it
//                       (stability_report.hpp: pass-through speed);
//   deep first contact: a pair in contact at the step's end that was apart at its start, first
//                       seen at a penetration deeper than the smaller radius (the step is too
//                       long for the approach speed: the contact started far inside).
// Counted per grain and group solve; CouplingStats adds them up (/stats/pass_through,
// /stats/deep_first_contact).
#include <span>

#include "coupling/broad_phase.hpp"
#include "coupling/grain_rod_contact.hpp"

namespace coupling {

struct ContactFindings {
  int pass_through = 0;
  int deep_first_contact = 0;
  double deepest = 0.0;  // deepest first penetration over the smaller radius [-]
};

// Where a contact touches the rod: the node (node spheres) or the closest point of the element's
// centreline (surface) at the step's start and end, the rod's axis there and its radius.
struct ContactSite {
  Vec3 start = Vec3::Zero(), end = Vec3::Zero();  // [m]
  Vec3 axis = Vec3::UnitZ();                      // unit
  double radius = 0.0;                            // [m]
};

// pairs, responses and sites: of the converged solve (same order; sites read where active);
// grain_start, grain_end: the grains at the step's start and end.
ContactFindings inspect_contacts(std::span<const CandidatePair> pairs,
                                 std::span<const GrainRodResponse> responses,
                                 std::span<const ContactSite> sites,
                                 std::span<const Vec3> grain_start, std::span<const Vec3> grain_end,
                                 std::span<const double> grain_radius);

}  // namespace coupling
