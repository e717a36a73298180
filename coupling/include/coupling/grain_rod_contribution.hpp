#pragma once
// The grain-rod contact (Sect. 4) as a giraffe::ExternalContribution: inside every Newton
// iteration of the rods, the grains are prescribed points (Sect. 5, "displacement-controlled"):
// a grain moves linearly from its position at the start of the FEM step, x(t0), to its position
// at the end, x(t1), known before the rods are solved, with the velocity (x(t1) - x(t0)) / (t1 -
// t0). A cut-back substep of giraffe (or an FEM substep, Remark 3) sees the grains where they
// are at its own trial time. When giraffe reports convergence, the pair forces on the grains are
// kept: they become f_str and m_str of Eq. (2)-(3) (Eq. 28 plus the friction option). The
// friction moment on the rod goes to giraffe too (ContributionSink::add_moment). The slip
// velocity uses the rods' angular velocities at t0, not TrialState::angular_velocity: the trial
// omega depends on the rotation increment through 1/dt, a term the tangent leaves out, so Newton
// stalls and giraffe's cut-backs make it worse (example 6.2 failed at t = 1.3 ms with it).
// From the Newton iteration kDampingHeldFrom of a solve on, each pair's damping term keeps the
// state it had at the iteration before (DampingOnset): its onset is a jump, and a node whose
// gap sits at zero flipped it at every iteration (the 6.3 screen stalled at 20 iterations and
// cut the step in 4 of 300 steps, a third of the run's cost). The converged forces are those
// of the last evaluation, with the same held states.
#include <cstdint>
#include <span>
#include <vector>

#include "coupling/broad_phase.hpp"
#include "coupling/grain_rod_contact.hpp"
#include "giraffe/external.hpp"

namespace coupling {

// Grain data frozen for one FEM step (owned by the caller, outlives the step).
struct GrainMotion {
  double t0 = 0.0, t1 = 0.0;                  // [s] start and end of the FEM step
  std::span<const Vec3> start;                // x(t0) [m]
  std::span<const Vec3> end;                  // x(t1) [m]
  std::span<const Vec3> angular_velocity;     // omega [rad/s] (friction only)
  std::span<const double> radius;             // [m]

  // Where grain i is at the trial time t (linear over [t0, t1]) and its velocity then (zero in
  // statics, dt = 0).
  Vec3 position(std::uint32_t i, double t) const;
  Vec3 velocity(std::uint32_t i, double dt) const;
};

class GrainRodContribution final : public giraffe::ExternalContribution {
 public:
  // `pairs` are candidates from the broad phase (model-global node, grain). `node_angular_velocity`
  // holds the rods' angular velocities at t0 (one per model node; may be empty when frictionless).
  GrainRodContribution(GrainRodLaw law, GrainMotion grains, std::span<const CandidatePair> pairs,
                       std::span<const Vec3> node_angular_velocity);

  void assemble(const giraffe::TrialState& s, giraffe::ContributionSink& sink) override;
  void converged(const giraffe::TrialState& s) override;
  bool uses_angular_velocity() const override { return false; }  // omega at t0 (see above)

  // Results of the last converged (sub)step, one per candidate pair (inactive ones are zero).
  std::span<const GrainRodResponse> responses() const { return converged_; }
  std::span<const CandidatePair> pairs() const { return pairs_; }

 private:
  GrainRodPair pair_state(const giraffe::TrialState& s, const CandidatePair& c) const;
  DampingOnset onset(const giraffe::TrialState& s, std::size_t pair) const;
  /// True where the pair is clearly apart at `s` and no damping is held on: grain_rod_contact
  /// would answer inactive and undamped (the pair costs a distance, not a GrainRodPair).
  bool clearly_apart(const giraffe::TrialState& s, const CandidatePair& c, DampingOnset onset) const;

  static constexpr int kDampingHeldFrom = 2;

  GrainRodLaw law_;
  GrainMotion grains_;
  std::span<const CandidatePair> pairs_;
  std::span<const Vec3> node_omega_;
  std::vector<GrainRodResponse> converged_;  // written by converged()
  std::vector<char> damped_;  // per pair: the damping term acted at the last evaluation
};

}  // namespace coupling
