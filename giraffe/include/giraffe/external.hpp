#pragma once
// Coupling hook: forces added by another module (grain-rod contact, Sect. 4) inside giraffe's
// Newton iterations.
//
// Sign conventions (precise):
//  * giraffe solves R(q) = f_int + f_inertia + f_damping + f_contact - f_ext = 0 for the
//    increments q of the step, and linearises with K = dR/dq.
//  * ContributionSink::add_force(node, r) ADDS r to R at the translational equations of `node`:
//    r is an INTERNAL-like force, i.e. MINUS the physical force acting on the rod. A grain that
//    penetrates a rod node along n (n pointing from the grain to the node, Eq. 27) with gap g < 0
//    adds r = eps_n g n (Eq. 25-28): the physical force on the rod, -r, pushes the node away.
//  * add_moment(node, m) ADDS the internal-like SPATIAL moment m [N m] (MINUS the physical
//    moment on the rod, as for add_force) at the rotational equations of `node`. giraffe's
//    rotational unknowns are the Rodrigues increments Delta alpha (FORMULATION.md §5), not angles, so
//    the sink adds Xi(Delta alpha)^T m to R and, for m held fixed in space during the call, its
//    stiffness V(Delta alpha, m) to K (exactly as a moment load, with the opposite sign).
//    Reactions on fixed rotations report the physical moment.
//  * add_stiffness(row, col, k) ADDS k = d r_row / d x_col [N/m] (x: trial node position; for a
//    damping force c v use d r / d v * TrialState::velocity_factor), e.g. Eq. 33 as k(row=col).
//  * Forces on fixed DOFs go into the support reactions; stiffness rows/columns of fixed DOFs
//    are dropped. Welded nodes share equations, so either member may be named.
//  * add_energy(node, U) reports the contribution's potential [J] at this trial state;
//    add_dissipated_power(node, P) its dissipated power [W] (P >= 0), each attributed to the node
//    whose equations the force enters. The values of the converged iteration are kept and
//    time-integrated by giraffe (Model::energies()).
//  * Independent components: giraffe solves rods that cannot touch each other in this step one
//    component after the other (Model::step). An evaluation then concerns only the nodes with
//    TrialState::solves(node); the state of the other nodes is not filled, and the sink ignores
//    what is added to them. `converged` is called once per component.

#include <Eigen/Core>

#include <stdexcept>
#include <vector>

namespace giraffe {

/// Trial (i+1) state of one Newton iteration, seen by an ExternalContribution.
/// Valid only for the duration of the call.
struct TrialState {
  double time = 0.0;            ///< [s] t_{i+1} of the trial (static: load factor)
  double dt = 0.0;              ///< [s] the (possibly cut) step size; 0 in static analysis
  double velocity_factor = 0.0; ///< d v_{i+1} / d(Delta u) [1/s] = gamma / (beta dt); 0 in static
  int iteration = 0;            ///< Newton iteration index within the step (0 = predictor)
  /// false: the caller keeps no tangent from this evaluation (a modified-Newton iteration, the
  /// converged state); add_stiffness may then be skipped, except for blocks outside the element
  /// pattern (between nodes of different elements), which also set the pattern.
  bool tangent = true;
  const std::vector<Eigen::Vector3d>* position = nullptr; ///< [m] x_{i+1} of every global node
  const std::vector<Eigen::Vector3d>* velocity = nullptr; ///< [m/s] v_{i+1} of every global node
  const std::vector<Eigen::Vector3d>* angular_velocity = nullptr; ///< [rad/s] spatial omega_{i+1} of
                                                                   ///< every global node (0 in static;
                                                                   ///< null if not used, see below)
  const std::vector<double>* contact_radius = nullptr;    ///< [m] per global node
  /// Per global node: non-zero where this evaluation solves the node; null: every node.
  const std::vector<char>* solving = nullptr;
  /// True for the nodes this evaluation is about (their state above is valid).
  bool solves(int node) const { return solving == nullptr || (*solving)[static_cast<std::size_t>(node)] != 0; }
};

/// Receives the contributions of one evaluation (see the sign conventions above).
class ContributionSink {
 public:
  virtual ~ContributionSink() = default;
  /// Add the internal-like force r [N] to the translational residual of `node`.
  virtual void add_force(int node, const Eigen::Vector3d& r) = 0;
  /// Add the internal-like spatial moment m [N m] (minus the physical moment) at `node`; the sink
  /// converts it to the Rodrigues equations (Xi^T m) with its stiffness. Giraffe's sink implements
  /// it; the default (for other sinks) throws std::logic_error.
  virtual void add_moment(int node, const Eigen::Vector3d& m) {
    (void)node;
    (void)m;
    throw std::logic_error("ContributionSink::add_moment is not implemented by this sink");
  }
  /// Add d r_{row_node} / d x_{col_node} [N/m] (3x3, translational DOFs).
  virtual void add_stiffness(int row_node, int col_node, const Eigen::Matrix3d& k) = 0;
  /// Report potential energy [J] of the contribution at `node` at this trial state (summed over calls).
  virtual void add_energy(int node, double potential) = 0;
  /// Report dissipated power [W] at `node` at this trial state (summed over calls).
  virtual void add_dissipated_power(int node, double power) = 0;
};

/// A force contribution evaluated at every Newton iteration (once per assembly).
/// `assemble` must be a function of the trial state and of the contribution's own data, which is
/// frozen during the step or decided at the first iterations of each solve (TrialState::iteration
/// 0 and 1: a grain-rod contact's damping onset and element ownership), so that a cut-back step
/// retried from its start decides again the same way. Both calls may write that state, hence
/// not const.
class ExternalContribution {
 public:
  virtual ~ExternalContribution() = default;
  virtual void assemble(const TrialState& s, ContributionSink& sink) = 0;
  /// Called once when a (sub)step of a component has converged, with the converged trial state
  /// (valid for the nodes it solves), before giraffe commits it. Default: nothing.
  virtual void converged(const TrialState& /*s*/) {}
  /// Whether it reads TrialState::angular_velocity (a rotation per node and evaluation to form);
  /// without it that pointer is null. Default: it does.
  virtual bool uses_angular_velocity() const { return true; }
};

}  // namespace giraffe
