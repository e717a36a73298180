#pragma once
// The state of a model that a step changes and a checkpoint saves: time, the nodal kinematics
// (x, triad, v, a, w, wdot with the generalized-alpha pseudo-accelerations), the elements with
// their Gauss-point frames and curvatures, the running Newton references, the rod-rod pairs in
// contact, and the support reactions of the last converged state. The energy bookkeeping lives
// in EnergyLedger (ledger.hpp); everything else in Model::Impl is fixed (Topology) or scratch of
// the step in progress (StepTrial, SolveSpace).

#include "element.hpp"
#include "giraffe/model_types.hpp"
#include "newmark.hpp"
#include "topology.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace giraffe {

/// Running maxima of the Newton references per rod (FORMULATION.md §10 floors); a solve uses the largest over its rods.
struct RunningReferences {
  double force = 0.0, moment = 0.0, du = 0.0, da = 0.0, energy = 0.0;
};

/// Trial of the step in progress (per equation and node; each solve space writes only its own).
struct StepTrial {
  bool dynamic = false;  ///< current solve is dynamic
  VectorXd dq;           ///< trial increments per equation (6 * equation_nodes): [Delta u; Delta alpha]
  std::vector<Vector3d> v_pred, a_pred, w_pred, wdot_pred;  ///< Newmark predictors of the step, per node
  std::vector<Eigen::MatrixXd> damping;  ///< Rayleigh C_e per element, formed each attempt (empty if none)
  /// Per node of a linear element: the rotation vector of its committed triad from its reference
  /// triad (RodState::theta), formed at the start of each attempt (linear_kinematics).
  std::vector<Vector3d> committed_theta;

  Vector3d du(const Topology& topo, int node) const { return dq.segment<3>(topo.eq(node, 0)); }
  Vector3d dalpha(const Topology& topo, int node) const { return dq.segment<3>(topo.eq(node, 3)); }
};

struct RodState {
  double t = 0.0;     ///< time, or load factor in static analysis
  int step_count = 0;
  bool initial_acceleration_done = false;  ///< M a0 = F - R solved (first dynamic step)
  // --- nodes (global)
  std::vector<Vector3d> x, v, acc, acc_hat, w, wdot, wdot_hat;  ///< acc_hat, wdot_hat: generalized-alpha pseudo-accelerations
  std::vector<Matrix3d> triad;
  // --- elements: geometry and the committed Gauss-point / mass-point frames Lambda_i and curvatures k_i
  std::vector<RodElement<2>> el2;
  std::vector<RodElement<3>> el3;
  std::vector<RunningReferences> references;     ///< per rod
  std::vector<std::array<int, 2>> active_pairs;  ///< rod-rod pairs in contact at the last commit
  std::vector<SupportReaction> reactions;        ///< per support entry, at the last commit
  std::vector<char> linear_limit_passed;         ///< per rod: a linear rod passed its linear_limit (said once)
  std::vector<char> solved_linear;               ///< per rod: solved by its linear elements now (RodModel::linear,
                                                 ///< automatic until it passes its linear_limit)
  /// Per node: the rotation vector of its triad from its reference triad [rad], written with
  /// the triad (commit_node; set_rotations where the triads are set whole: build, restore).
  std::vector<Vector3d> theta;

  /// The linear element of element e while its rod is solved linear, else null.
  const LinearElement* linear_of(const Topology& topo, std::size_t e) const {
    return solved_linear[static_cast<std::size_t>(topo.elements[e].rod)]
               ? &topo.linear.forms[static_cast<std::size_t>(topo.linear.of_element[e])]
               : nullptr;
  }

  /// Calls f(el) with the element of `e` (RodElement<2> or <3>).
  template <class F>
  decltype(auto) with_element(const ElementRef& e, F&& f) const {
    if (e.order == 2) return f(el2[static_cast<std::size_t>(e.index)]);
    return f(el3[static_cast<std::size_t>(e.index)]);
  }
  template <class F>
  decltype(auto) with_element(const ElementRef& e, F&& f) {
    if (e.order == 2) return f(el2[static_cast<std::size_t>(e.index)]);
    return f(el3[static_cast<std::size_t>(e.index)]);
  }

  /// The rods marked in `in_rod` are motionless: |v|, |omega|, |a|, |omega dot| <= tol.
  bool motionless(const Topology& topo, const std::vector<char>& in_rod, double tol) const;
  /// theta of every node from its triad now.
  void set_rotations(const std::vector<Matrix3d>& reference_triad);
  /// Commits node i (FORMULATION.md §7, §8): x += Delta u, triad by retract (theta with it), and
  /// in dynamics the Newmark update of v, a and (transported by Q(Delta alpha)) w, wdot.
  void commit_node(std::size_t i, const Vector3d& du, const Vector3d& dalpha, const Matrix3d& reference_triad,
                   const StepTrial& trial, const NewmarkCoefficients& nm);
};

/// Element trial (committed positions and the increments) of element e.
template <int NN>
ElementTrial<NN> element_trial(const Topology& topo, const RodState& state, const StepTrial& trial, const ElementRef& e) {
  ElementTrial<NN> t;
  for (int a = 0; a < NN; ++a) {
    const int g = e.nodes[static_cast<std::size_t>(a)];
    t.x[a] = state.x[static_cast<std::size_t>(g)];
    t.du[a] = trial.du(topo, g);
    t.dalpha[a] = trial.dalpha(topo, g);
  }
  return t;
}

}  // namespace giraffe
