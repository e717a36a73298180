#pragma once
// Newton solve of one solve space (FORMULATION.md §10), with its convergence check and modified
// Newton (NewtonDef::reuse_factorization): newton.cpp.

#include "assembler.hpp"
#include "rod_state.hpp"
#include "solve_space.hpp"
#include "topology.hpp"

namespace giraffe {

/// The FORMULATION.md §10 test of one Newton solve: relative force and moment residuals against floored
/// references, the energy norm |dq . R| where a residual sits at its round-off floor, and the
/// increment norms of the corrections relative to the step increment.
class ConvergenceCheck {
 public:
  ConvergenceCheck(const NewtonDef& nd, const Topology& topo, const RunningReferences& run);
  /// The residual norms of an iteration (squared free parts rf2, rm2 of R) into st; false if
  /// they are not finite.
  bool measure_residual(const Assembly& a, double rf2, double rm2, NewtonStatus& st);
  /// Whether the state measured last passes.
  bool passes(const NewtonStatus& st) const;
  /// The energy norm of a correction (the first sets the energy reference).
  void record_energy(double energy_norm);
  /// A correction: squared norms of its parts (ddu2, dda2) and of the step increment (du2, da2).
  void record_correction(double ddu2, double dda2, double du2, double da2, NewtonStatus& st);
  bool has_correction() const { return have_increment_; }
  /// A space of linear elements only (RodModel::linear): its Newton matrix is the exact
  /// derivative of a residual linear in the increments up to contact, so a residual that passes
  /// directly passes the increment test too (one solve and one check per step).
  void set_linear(bool linear) { linear_ = linear; }
  bool linear() const { return linear_; }
  /// The running references after a converged solve with step increment norms |du|, |da|.
  RunningReferences converged(const Assembly& a, double du, double da);

 private:
  const NewtonDef& nd_;
  double model_size_;
  double floor_f_, floor_m_;  ///< round-off floors (Topology::roundoff_floors)
  RunningReferences run_;
  bool have_increment_ = false;
  double previous_u_ = 0.0, previous_a_ = 0.0;  ///< relative size of the correction before the last one
  double step_increment_u_ = 0.0, step_increment_a_ = 0.0;  ///< norms of the step increment dq [m], [rad]
  double energy0_ = 0.0;
  bool force_roundoff_ = false, moment_roundoff_ = false;
  bool linear_ = false;
};

class NewtonSolver {
 public:
  NewtonSolver(const Topology& topo, RodState& state, StepTrial& trial)
      : topo_(topo), state_(state), trial_(trial), assembler_(topo, state, trial) {}
  /// Solves the space from the increments in trial.dq; `modified`: reuse the space's
  /// factorisation while it contracts (NewtonDef::reuse_factorization).
  NewtonStatus solve(SolveSpace& sp, ExternalContribution* extra, Assembly& a, bool modified);
  const Assembler& assembler() const { return assembler_; }

 private:
  RunningReferences space_references(const SolveSpace& sp) const;
  /// Assembles R (and K unless the factorisation is reused); returns whether it is. `shortcut`:
  /// R by the linear shortcut after the solve *shortcut_delta where the factorisation is reused
  /// (LinearShortcut); `how`: the contribution's evaluation where no tangent is formed.
  bool assemble(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration, bool reuse,
                const VectorXd* shortcut_delta = nullptr, Assembler::Extra how = Assembler::Extra::evaluate) const;
  /// Whether the space may take the linear shortcut (LinearShortcut's conditions, dynamics).
  bool shortcut_applies(const SolveSpace& sp, const ConvergenceCheck& check, bool modified) const;
  /// -R on the free equations into rhs; squared force and moment parts.
  void right_hand_side(const SolveSpace& sp, const Assembly& a, VectorXd& rhs, double& rf2, double& rm2) const;
  bool factorize(SolveSpace& sp, Assembly& a, double a1, bool linear, bool shortcut, NewtonStatus& st);
  /// dq += delta on the space's equations; norms into the check; false (st.diverged) on a guard.
  bool apply_correction(const SolveSpace& sp, const VectorXd& delta, ConvergenceCheck& check, NewtonStatus& st);
  void accept(SolveSpace& sp, const Assembly& a, ConvergenceCheck& check, int since_factor, NewtonStatus& st);
  const Topology& topo_;
  RodState& state_;
  StepTrial& trial_;
  Assembler assembler_;
};

}  // namespace giraffe
