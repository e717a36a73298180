#pragma once
// What a converged grain-rod solve reveals about contacts the step could not resolve:
//   pass-through:       a grain in contact at the step's end whose centre crossed the axis of
//                       the rod at a touching node during the step (the component of its
//                       offset from the node normal to the node's axis t3 changed sign, at a
//                       point within the node's radius along the axis: through the rod, not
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
#include "giraffe/model.hpp"

namespace coupling {

struct ContactFindings {
  int pass_through = 0;
  int deep_first_contact = 0;
  double deepest = 0.0;  // deepest first penetration over the smaller radius [-]
};

// pairs and responses: of the converged solve (same order); grain_start, grain_end: the grains
// at the step's start and end; node_start: the model's node positions at the start; model: at
// the end.
ContactFindings inspect_contacts(std::span<const CandidatePair> pairs,
                                 std::span<const GrainRodResponse> responses,
                                 std::span<const Vec3> grain_start, std::span<const Vec3> grain_end,
                                 std::span<const double> grain_radius,
                                 std::span<const Vec3> node_start,
                                 std::span<const double> node_radius, const giraffe::Model& model);

}  // namespace coupling
