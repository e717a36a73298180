// State of a linear rod (linear_rod.hpp).
#include "linear_rod.hpp"


#include "rotation.hpp"

#include <algorithm>
#include <type_traits>
#include <sstream>

namespace giraffe {

void linear_rotations(const Topology& topo, const RodState& state, const std::vector<int>& elements, StepTrial& trial) {
  trial.committed_theta.resize(state.x.size());
  for (int ei : elements) {
    const std::size_t e = static_cast<std::size_t>(ei);
    if (state.linear_of(topo, e) == nullptr) continue;
    for (int g : topo.elements[e].nodes) {
      const auto i = static_cast<std::size_t>(g);
      trial.committed_theta[i] = state.theta[i];
    }
  }
}

template <int NN>
LinearKinematics<NN> linear_kinematics(const Topology& topo, const RodState& state, const StepTrial& trial,
                                       const NewmarkCoefficients* nm, const ElementRef& e) {
  LinearKinematics<NN> k;
  for (int a = 0; a < NN; ++a) {
    const int g = e.nodes[static_cast<std::size_t>(a)];
    const std::size_t i = static_cast<std::size_t>(g);
    const Vector3d du = trial.du(topo, g), da = trial.dalpha(topo, g);
    k.d.template segment<3>(6 * a) = state.x[i] + du - topo.reference_x[i];
    k.d.template segment<3>(6 * a + 3) = trial.committed_theta[i] + da;
    if (nm == nullptr) continue;
    const double c_a = nm->c1 * nm->a1;
    k.acc.template segment<3>(6 * a) = c_a * du + trial.a_pred[i];
    k.acc.template segment<3>(6 * a + 3) = c_a * da + trial.wdot_pred[i];
    k.vel.template segment<3>(6 * a) = nm->a4 * du + trial.v_pred[i];
    k.vel.template segment<3>(6 * a + 3) = nm->a4 * da + trial.w_pred[i];
  }
  return k;
}

std::vector<LinearMeasure> linear_measures(const Topology& topo, const RodState& state) {
  std::vector<LinearMeasure> m(topo.rod_range.size());
  for (std::size_t e = 0; e < topo.elements.size(); ++e) {
    const ElementRef& el = topo.elements[e];
    LinearMeasure& r = m[static_cast<std::size_t>(el.rod)];
    const int na = el.nodes.front(), nb = el.nodes.back();
    const std::size_t a = static_cast<std::size_t>(na), b = static_cast<std::size_t>(nb);
    const Vector3d& ta = state.theta[a];
    const Vector3d& tb = state.theta[b];
    const Vector3d dx = topo.reference_x[b] - topo.reference_x[a];
    const Vector3d du = (state.x[b] - topo.reference_x[b]) - (state.x[a] - topo.reference_x[a]);
    r.rotation = std::max({r.rotation, ta.norm(), tb.norm()});
    r.strain = std::max(r.strain, (du - (0.5 * (ta + tb)).cross(dx)).norm() / dx.norm());
  }
  return m;
}

void switch_to_exact(const Topology& topo, RodState& state) {
  for (std::size_t i = 0; i < topo.elements.size(); ++i) {
    const ElementRef& e = topo.elements[i];
    const std::size_t r = static_cast<std::size_t>(e.rod);
    if (topo.def.rods[r].model != RodModel::automatic || !state.solved_linear[r]) continue;
    state.with_element(e, [&](auto& el) {
      constexpr int kNodes = std::decay_t<decltype(el)>::kNodes;
      ElementTrial<kNodes> t;
      for (int a = 0; a < kNodes; ++a) {
        const std::size_t g = static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(a)]);
        t.x[a] = topo.reference_x[g];
        t.du[a] = state.x[g] - topo.reference_x[g];
        t.dalpha[a] = rodrigues_vector(state.triad[g] * topo.reference_triad[g].transpose());
      }
      el.commit(t);
    });
  }
  for (std::size_t r = 0; r < topo.rod_range.size(); ++r)
    if (topo.def.rods[r].model == RodModel::automatic) state.solved_linear[r] = 0;
}

std::string watch_linear_limits(const Topology& topo, RodState& state, bool& switched) {
  switched = false;
  bool watched = false;  // a linear rod not yet past its limit
  for (std::size_t r = 0; r < topo.rod_range.size(); ++r)
    watched = watched || (state.solved_linear[r] && !state.linear_limit_passed[r]);
  if (!watched) return {};
  std::ostringstream o;
  const std::vector<LinearMeasure> m = linear_measures(topo, state);
  int passed = -1;  // the first automatic rod past its limit
  for (std::size_t r = 0; r < m.size(); ++r) {
    const RodDef& rod = topo.def.rods[r];
    if (!state.solved_linear[r] || state.linear_limit_passed[r]) continue;
    if (!(m[r].rotation > rod.linear_limit || m[r].strain > rod.linear_limit)) continue;
    if (rod.model == RodModel::automatic) {
      if (passed < 0) passed = static_cast<int>(r);
      continue;
    }
    state.linear_limit_passed[r] = 1;
    o << "giraffe: warning: linear rod \"" << rod.name << "\" passes its linear_limit " << rod.linear_limit
      << " at t = " << state.t << " (largest rotation " << m[r].rotation << " rad, chord strain " << m[r].strain
      << "): its results carry the linearisation error from here on (model \"exact\" solves it exactly)\n";
  }
  if (passed >= 0) {
    const std::size_t r = static_cast<std::size_t>(passed);
    int count = 0;
    for (std::size_t k = 0; k < m.size(); ++k) count += topo.def.rods[k].model == RodModel::automatic && state.solved_linear[k];
    o << "giraffe: model \"auto\": rod \"" << topo.def.rods[r].name << "\" passes its linear_limit "
      << topo.def.rods[r].linear_limit << " at t = " << state.t << " (largest rotation " << m[r].rotation
      << " rad, chord strain " << m[r].strain << "): " << count << " linear rod(s) solve exact from the next step\n";
    switch_to_exact(topo, state);
    switched = true;
  }
  return o.str();
}

template LinearKinematics<2> linear_kinematics<2>(const Topology&, const RodState&, const StepTrial&,
                                                  const NewmarkCoefficients*, const ElementRef&);
template LinearKinematics<3> linear_kinematics<3>(const Topology&, const RodState&, const StepTrial&,
                                                  const NewmarkCoefficients*, const ElementRef&);

}  // namespace giraffe
