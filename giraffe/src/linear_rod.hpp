#pragma once
// The state of a linear rod (RodModel::linear) as its elements see it: the element displacement
// d_a = [x_a + Delta u_a - X_a; theta_a + Delta alpha_a] (theta_a: rotation vector of node a's
// committed triad from its reference triad; the triads are still updated by Q(Delta alpha), which
// differs from the summed increments at second order, within the linearisation error), and the
// measures compared with RodDef::linear_limit.

#include "element.hpp"
#include "rod_state.hpp"
#include "topology.hpp"

#include <string>
#include <vector>

namespace giraffe {

/// trial.committed_theta at the nodes of the linear ones among `elements` (RodState::theta:
/// once per attempt, not per element and iteration).
void linear_rotations(const Topology& topo, const RodState& state, const std::vector<int>& elements, StepTrial& trial);

/// Element e at the trial state, each node read once: d (see the file comment; theta_a from
/// trial.committed_theta) and, in dynamics (nm not null), the Newmark acceleration
/// c1 a1 Delta q + predictor and velocity a4 Delta q + predictor on all its DOFs.
template <int NN>
struct LinearKinematics {
  typename RodElement<NN>::Vec d, acc, vel;
};
template <int NN>
LinearKinematics<NN> linear_kinematics(const Topology& topo, const RodState& state, const StepTrial& trial,
                                       const NewmarkCoefficients* nm, const ElementRef& e);

/// Per rod: the largest nodal rotation [rad] and the largest linearised chord strain
/// |Delta d_u - theta_mid x Delta X| / |Delta X| over its elements [-] at the committed state (the
/// RodDef::linear_limit measures), whatever the rod's model.
struct LinearMeasure {
  double rotation = 0.0, strain = 0.0;
};
std::vector<LinearMeasure> linear_measures(const Topology& topo, const RodState& state);

/// The linear_limit watch after a converged step: a RodModel::linear rod past its limit is
/// marked (RodState::linear_limit_passed) and named in a notice line; when an automatic rod
/// passes, every automatic rod still linear switches to exact (switch_to_exact) and one line
/// says when and why. Returns the lines (empty if none) and whether a switch happened.
std::string watch_linear_limits(const Topology& topo, RodState& state, bool& switched);

/// Hands the automatic rods over to their exact elements: each element commits the total
/// increments from its reference state once (Delta u = x - X, Delta alpha = the Rodrigues vector
/// of the nodal rotation), so that its updated-Lagrangian frames and curvatures match the
/// configuration (FORMULATION.md §7).
void switch_to_exact(const Topology& topo, RodState& state);

}  // namespace giraffe
