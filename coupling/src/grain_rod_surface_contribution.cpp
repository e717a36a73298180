#include "coupling/grain_rod_surface_contribution.hpp"

namespace coupling {

namespace {

constexpr signed char kUndecided = -1;

}  // namespace

GrainRodSurfaceContribution::GrainRodSurfaceContribution(GrainRodLaw law, GrainMotion grains,
                                                         const RodElements& elements,
                                                         std::span<const CandidatePair> pairs,
                                                         std::span<const Vec3> node_angular_velocity)
    : law_(law), grains_(grains), elements_(elements), pairs_(pairs), node_omega_(node_angular_velocity),
      converged_(pairs.size()), points_(pairs.size()), damped_(pairs.size(), 0),
      owner_(pairs.size(), kUndecided) {}

SurfaceResponse GrainRodSurfaceContribution::evaluate(const giraffe::TrialState& s, std::size_t k,
                                                      DampingOnset how, bool decide_owner,
                                                      bool with_tangent) {
  const CandidatePair& c = pairs_[k];
  const int e = c.site;
  const auto ek = static_cast<std::size_t>(e);
  SurfacePair p;
  p.element = elements_.curve(e, *s.position);
  p.rod_radius = elements_.radius[ek];
  p.grain_position = grains_.position(c.grain, s.time);
  p.grain_radius = grains_.radius[c.grain];
  if (how != DampingOnset::held_on) {
    // a relative margin far above round-off: the full evaluation decides the rest
    const Ball ball = enclosing_ball(p.element);
    const double reach = ball.radius + p.rod_radius + p.grain_radius;
    if ((p.grain_position - ball.centre).squaredNorm() > (1.0 + 1e-9) * reach * reach) {
      if (decide_owner) owner_[k] = kUndecided;  // decided when it comes within reach
      return {};
    }
  }
  if (decide_owner || owner_[k] == kUndecided) {
    // decided once the grain is within reach of the element (until then it cannot touch it)
    const CurvePoint mine = closest_point(p.element, p.grain_position);
    const double reach = p.rod_radius + p.grain_radius;
    owner_[k] = (mine.c - p.grain_position).squaredNorm() >= reach * reach ? kUndecided
                : elements_.owns(e, *s.position, p.grain_position, mine, reach)  ? 1
                                                                                 : 0;
  }
  if (owner_[k] != 1) return {};  // not its contact, or out of reach
  for (int a = 0; a < p.element.count; ++a) {
    const auto node = static_cast<std::size_t>(elements_.nodes[ek][static_cast<std::size_t>(a)]);
    p.node_velocity[static_cast<std::size_t>(a)] = (*s.velocity)[node];
    if (!node_omega_.empty()) p.node_angular_velocity[static_cast<std::size_t>(a)] = node_omega_[node];
  }
  p.grain_velocity = grains_.velocity(c.grain, s.dt);
  if (!grains_.angular_velocity.empty()) p.grain_angular_velocity = grains_.angular_velocity[c.grain];
  return grain_rod_surface_contact(p, law_, s.velocity_factor, how, with_tangent);
}

void GrainRodSurfaceContribution::assemble(const giraffe::TrialState& s,
                                           giraffe::ContributionSink& sink) {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto e = static_cast<std::size_t>(pairs_[k].site);
    const std::array<int, 3>& nodes = elements_.nodes[e];
    if (!s.solves(nodes[0])) continue;
    const bool deciding = s.iteration < kDampingHeldFrom;
    const DampingOnset how = deciding ? DampingOnset::by_gap
                             : damped_[k] != 0 ? DampingOnset::held_on
                                               : DampingOnset::held_off;
    const SurfaceResponse r = evaluate(s, k, how, deciding, s.tangent);
    damped_[k] = r.point.damped ? 1 : 0;
    if (!r.point.active) continue;
    const int count = elements_.count[e];
    std::size_t heaviest = 0;  // the node that books the energy: the largest shape function
    for (int a = 0; a < count; ++a) {
      const auto i = static_cast<std::size_t>(a);
      sink.add_force(nodes[i], r.node_force[i]);
      // internal-like: minus the physical friction moment share
      if (law_.friction > 0.0) sink.add_moment(nodes[i], -r.node_moment[i]);
      // every block lies in the element's pattern: without a tangent there is nothing to add
      for (int b = 0; s.tangent && b < count; ++b)
        sink.add_stiffness(nodes[i], nodes[static_cast<std::size_t>(b)], r.stiffness[i][static_cast<std::size_t>(b)]);
      if (r.where.shape.n[i] > r.where.shape.n[heaviest]) heaviest = i;
    }
    sink.add_energy(nodes[heaviest], r.point.energy);
    sink.add_dissipated_power(nodes[heaviest], r.point.dissipated_power);
  }
}

void GrainRodSurfaceContribution::converged(const giraffe::TrialState& s) {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (!s.solves(elements_.nodes[static_cast<std::size_t>(pairs_[k].site)][0])) continue;
    const DampingOnset how = damped_[k] != 0 ? DampingOnset::held_on : DampingOnset::held_off;
    const SurfaceResponse r = evaluate(s, k, how, false, false);
    converged_[k] = r.point;
    points_[k] = r.where;
  }
}

}  // namespace coupling
