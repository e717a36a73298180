#include "coupling/grain_rod_contribution.hpp"

#include <algorithm>

namespace coupling {

Vec3 GrainMotion::position(std::uint32_t i, double t) const {
  const double span = t1 - t0;
  const double theta = span > 0.0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 1.0;
  return start[i] + theta * (end[i] - start[i]);
}

Vec3 GrainMotion::velocity(std::uint32_t i, double dt) const {
  const double span = t1 - t0;
  return span > 0.0 && dt > 0.0 ? Vec3((end[i] - start[i]) / span) : Vec3::Zero();
}

GrainRodContribution::GrainRodContribution(GrainRodLaw law, GrainMotion grains,
                                           std::span<const CandidatePair> pairs,
                                           std::span<const Vec3> node_angular_velocity)
    : law_(law), grains_(grains), pairs_(pairs), node_omega_(node_angular_velocity),
      converged_(pairs.size()), damped_(pairs.size(), 0) {}

DampingOnset GrainRodContribution::onset(const giraffe::TrialState& s, std::size_t pair) const {
  if (s.iteration < kDampingHeldFrom) return DampingOnset::by_gap;
  return damped_[pair] != 0 ? DampingOnset::held_on : DampingOnset::held_off;
}

bool GrainRodContribution::clearly_apart(const giraffe::TrialState& s, const CandidatePair& c,
                                         DampingOnset onset) const {
  if (onset == DampingOnset::held_on) return false;
  const Vec3 x = grains_.position(c.grain, s.time);
  const double reach = (*s.contact_radius)[static_cast<std::size_t>(c.site)] + grains_.radius[c.grain];
  // a relative margin far above the round-off of |d| against d.d: the full test decides the rest
  return ((*s.position)[static_cast<std::size_t>(c.site)] - x).squaredNorm() > (1.0 + 1e-9) * reach * reach;
}

GrainRodPair GrainRodContribution::pair_state(const giraffe::TrialState& s,
                                              const CandidatePair& c) const {
  // Prescribed grain motion: linear in time over the FEM step [t0, t1].
  GrainRodPair p;
  p.node_position = (*s.position)[static_cast<std::size_t>(c.site)];
  p.node_velocity = (*s.velocity)[static_cast<std::size_t>(c.site)];
  p.node_radius = (*s.contact_radius)[static_cast<std::size_t>(c.site)];
  if (!node_omega_.empty()) p.node_angular_velocity = node_omega_[static_cast<std::size_t>(c.site)];
  p.grain_position = grains_.position(c.grain, s.time);
  p.grain_velocity = grains_.velocity(c.grain, s.dt);
  if (!grains_.angular_velocity.empty()) p.grain_angular_velocity = grains_.angular_velocity[c.grain];
  p.grain_radius = grains_.radius[c.grain];
  return p;
}

void GrainRodContribution::assemble(const giraffe::TrialState& s,
                                    giraffe::ContributionSink& sink) {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const CandidatePair& c = pairs_[k];
    if (!s.solves(c.site)) continue;
    const DampingOnset how = onset(s, k);
    if (clearly_apart(s, c, how)) {
      damped_[k] = 0;
      continue;
    }
    const GrainRodResponse r = grain_rod_contact(pair_state(s, c), law_, s.velocity_factor, how);
    damped_[k] = r.damped ? 1 : 0;
    if (!r.active) continue;
    sink.add_force(c.site, r.force);
    // Internal-like: minus the physical friction moment on the rod, (-r_node n) x (-r_t).
    if (law_.friction > 0.0) sink.add_moment(c.site, -r.node_moment);
    sink.add_stiffness(c.site, c.site, r.stiffness);
    sink.add_energy(c.site, r.energy);
    sink.add_dissipated_power(c.site, r.dissipated_power);
  }
}

void GrainRodContribution::converged(const giraffe::TrialState& s) {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (!s.solves(pairs_[k].site)) continue;
    const DampingOnset how = damped_[k] != 0 ? DampingOnset::held_on : DampingOnset::held_off;
    if (clearly_apart(s, pairs_[k], how)) {
      converged_[k] = GrainRodResponse{};
      continue;
    }
    converged_[k] = grain_rod_contact(pair_state(s, pairs_[k]), law_, s.velocity_factor, how);
  }
}

}  // namespace coupling
