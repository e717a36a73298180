#pragma once
// Assembly of the residual R and tangent K of one Newton iteration of a solve space (assembly.cpp):
// elements (internal, inertia, Rayleigh damping), nodal loads with the moment load stiffness
// (FORMULATION.md §5), gravity, rod-rod contact (Sect. 3.2) and the ExternalContribution hook; the Newton
// matrix on the element pattern or its extension by extra blocks; the consistent mass M0.
//
// An Assembler reads the fixed Topology, the committed RodState and the StepTrial; it writes
// only into the SolveSpace and Assembly it is given.

#include "giraffe/external.hpp"
#include "rod_state.hpp"
#include "solve_space.hpp"
#include "topology.hpp"

#include <utility>
#include <vector>

namespace giraffe {

class Assembler {
 public:
  Assembler(const Topology& topo, const RodState& state, const StepTrial& trial)
      : topo_(topo), state_(state), trial_(trial) {}

  /// How assemble() takes the ExternalContribution `extra` (the linear shortcut keeps E alone in
  /// sp.shortcut.extra, LinearShortcut): evaluated into `a`; evaluated into sp.shortcut.extra and
  /// added from there (one evaluation for both); or added from sp.shortcut.extra, which holds E at
  /// this very state and iteration (the shortcut's last step). The last two without a tangent.
  enum class Extra { evaluate, evaluate_alone, reuse_alone };
  void assemble(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration, bool with_tangent,
                Extra how = Extra::evaluate) const;
  /// The linear shortcut of an all-linear space (LinearShortcut): `form` its element Newton
  /// matrix A for the current step size; `factorised` sets D = F - A after a factorisation of F;
  /// `start` it at a full assembly (E there); `shortcut` R after the solve `delta` into the
  /// space's free equations of a.residual (a.extra_force, a.extra_blocks and the contribution's
  /// energies likewise; the references stay those of the last full assembly).
  void form_linear_shortcut(SolveSpace& sp, double a1) const;
  void linear_shortcut_factorised(SolveSpace& sp, const SparseMatrix& f) const;
  void start_linear_shortcut(SolveSpace& sp, ExternalContribution* extra, int iteration) const;
  void linear_shortcut(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration,
                       const VectorXd& delta) const;
  /// The Newton matrix of `a` (element pattern, or the extended pattern when a has extra blocks);
  /// `key` receives the extra-block key.
  /// A space of rigid parts (rigid_step.cpp): loads, gravity and `extra` at the state `s` (no
  /// elements, no tangent).
  void assemble_rigid(SolveSpace& sp, Assembly& a, ExternalContribution* extra, const TrialState& s) const;
  const SparseMatrix& newton_matrix(SolveSpace& sp, Assembly& a, std::vector<std::pair<int, int>>& key) const;
  /// The consistent mass M0 on the space's free equations, in its element pattern's matrix.
  const SparseMatrix& mass(SolveSpace& sp) const;
  /// Rayleigh C_e = alpha M0 + beta K_t per exact element of the space at the committed state
  /// (FORMULATION.md §8); a linear element's constant alpha M0 + beta K0 is applied in its assembly.
  void form_rayleigh(const SolveSpace& sp, std::vector<Eigen::MatrixXd>& damping) const;
  /// The state handed to an ExternalContribution, filled for the nodes of `sp` (its buffers).
  TrialState trial_state(SolveSpace& sp, int iteration, bool angular_velocity = true, bool tangent = true) const;
  Vector3d trial_velocity(const SolveSpace& sp, int node) const;
  Vector3d trial_angular_velocity(const SolveSpace& sp, int node) const;
  /// Re-evaluates the node rules of the decided pairs at the trial state, stores the new decisions
  /// and returns how many changed for a penetrating pair.
  int recheck_contact_ownership(SolveSpace& sp) const;

  const Topology& topology() const { return topo_; }
  const RodState& state() const { return state_; }
  const StepTrial& trial() const { return trial_; }

 private:
  void clear(const SolveSpace& sp, Assembly& a, bool with_tangent) const;
  /// E alone (`e`, an assemble_extra without tangent) into `a` on the space's nodes.
  void add_extra_alone(const SolveSpace& sp, const Assembly& e, Assembly& a) const;
  void assemble_extra(SolveSpace& sp, Assembly& e, ExternalContribution* extra, int iteration) const;
  void add_elements(const SolveSpace& sp, Assembly& a) const;
  void add_loads(const SolveSpace& sp, Assembly& a) const;
  void add_gravity(SolveSpace& sp, Assembly& a) const;
  void add_rod_contact(SolveSpace& sp, Assembly& a) const;
  void set_references(const SolveSpace& sp, Assembly& a, double internal_force, double internal_moment) const;
  const Topology& topo_;
  const RodState& state_;
  const StepTrial& trial_;
};

}  // namespace giraffe
