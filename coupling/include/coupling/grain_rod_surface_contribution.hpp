#pragma once
// The grain-rod contact on the rods' surface (grain_rod_surface.hpp) as a
// giraffe::ExternalContribution: the grains are prescribed points as in GrainRodContribution
// (the same motion, damping onset and converged forces); a candidate pair is an element and a
// grain, counted only where the element owns the grain's closest point (rod_elements.hpp).
// Ownership is decided like the damping onset: by the rule in the first iterations of a solve,
// then held. At a joint the rule hands the contact from one element to the next with the gap
// continuous but the force's share of the nodes changed by the kink: a grain where the two
// hand over would flip it at every iteration and stall the solve. Held, the element that owns
// it keeps its closest point, clamped to the joint if the grain has moved past it: the node's
// sphere, the exact surface on the convex side of a kink and within the kink angle of it on the
// concave side, for one step until the next solve decides again.
#include <span>
#include <vector>

#include "coupling/grain_rod_contribution.hpp"
#include "coupling/grain_rod_surface.hpp"
#include "coupling/rod_elements.hpp"

namespace coupling {

class GrainRodSurfaceContribution final : public giraffe::ExternalContribution {
 public:
  // `pairs`: (element, grain) candidates of `elements` (kept by reference for the step);
  // `node_angular_velocity` as for GrainRodContribution.
  GrainRodSurfaceContribution(GrainRodLaw law, GrainMotion grains, const RodElements& elements,
                              std::span<const CandidatePair> pairs,
                              std::span<const Vec3> node_angular_velocity);

  void assemble(const giraffe::TrialState& s, giraffe::ContributionSink& sink) override;
  void converged(const giraffe::TrialState& s) override;
  bool uses_angular_velocity() const override { return false; }  // omega at t0, as the node spheres

  // The law at the contact point of the last converged (sub)step, one per candidate pair
  // (inactive where the pair does not touch or the element does not own the point), and the
  // element coordinate of that point.
  std::span<const GrainRodResponse> responses() const { return converged_; }
  std::span<const CurvePoint> points() const { return points_; }

 private:
  // The pair's response at `s` with the damping state `how`; inactive (and undamped) where the
  // element does not own the grain's closest point or the grain is clearly out of reach.
  // decide_owner: the ownership rule decides now (else the held decision, or the rule where
  // none is held: the pair was out of reach when the others were decided).
  SurfaceResponse evaluate(const giraffe::TrialState& s, std::size_t pair, DampingOnset how,
                           bool decide_owner, bool with_tangent);

  static constexpr int kDampingHeldFrom = 2;  // as GrainRodContribution

  GrainRodLaw law_;
  GrainMotion grains_;
  const RodElements& elements_;
  std::span<const CandidatePair> pairs_;
  std::span<const Vec3> node_omega_;
  std::vector<GrainRodResponse> converged_;
  std::vector<CurvePoint> points_;
  std::vector<char> damped_;
  std::vector<signed char> owner_;  // per pair: 1 owns, 0 does not, -1 not decided
};

}  // namespace coupling
