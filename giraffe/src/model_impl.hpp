#pragma once
// Private state of giraffe::Model (not installed), as owned parts:
//   Topology     the fixed model (topology.hpp; built by model_build.cpp)
//   RodState     what a step changes and a checkpoint saves (rod_state.hpp)
//   EnergyLedger the energy bookkeeping (ledger.hpp)
//   StepTrial    scratch of the step in progress: increments, predictors, Rayleigh matrices
//   SpaceCache   the solve spaces and the broad-phase pairs of the step (solve_space.hpp)
// The stepper (stepper.cpp) runs predict -> Newton (newton.hpp: assemble, check, solve, update)
// -> commit per solve space.

#include "giraffe/model.hpp"
#include "ledger.hpp"
#include "rod_state.hpp"
#include "solve_space.hpp"
#include "topology.hpp"

#include <vector>

namespace giraffe {

struct Model::Impl {
  Topology topo;
  RodState state;
  EnergyLedger ledger;
  StepTrial trial;
  SpaceCache spaces;

  explicit Impl(const ModelDef& d);

  // stepper.cpp
  /// M a0 = F_ext - R at the start of the first dynamic step (sets acc, wdot and their hats).
  void initial_acceleration(double h, ExternalContribution* extra);
  /// The forces of the rigid parts' initial state into the ledger (rigid_step.cpp).
  void rigid_initial_forces(double h, ExternalContribution* extra);
  /// `full_newton`: a fresh tangent every iteration whatever NewtonDef::reuse_factorization says
  bool attempt(SolveSpace& s, double t_old, double t_new, double h, ExternalContribution* extra, StepStatus& st,
               bool full_newton = false);
  /// Adds what the space's commits recorded (energies, active pairs) to the model and clears it.
  void merge(SolveSpace& s);
  /// True when the rods of `s` are at rest, unloaded and undriven over [t, t + horizon] and
  /// without gravity: nothing in the space changes, so its residual stays at its converged value.
  bool space_at_rest(const SolveSpace& s, double horizon) const;
  void size_predictors();
  /// RodModel::rigid: takes the rigid parts of `s` (a space of rigid rods only) to their
  /// prescribed state at t_new in one evaluation, with their reactions (rigid_step.cpp).
  void rigid_step(SolveSpace& s, double t_old, double t_new, ExternalContribution* extra, StepStatus& st);
  /// After a converged step: the linear_limit watch (watch_linear_limits); a switch to exact drops
  /// the solve spaces and their factorisations (the Newton matrix changes). Returns the notice.
  std::string watch_linear_limits();

 private:
  /// Newmark predictors of the space's nodes for a step h (sets s.nm).
  void predict(SolveSpace& s, double h);
  /// Starts Newton from the Taylor prediction where Predictor asks for it (after form_rayleigh:
  /// C is formed at the committed state).
  /// Returns whether it did.
  bool extrapolate(const SolveSpace& s, double h);
  void set_prescribed(const SolveSpace& s, double t_old, double t_new);
  /// Predictor::automatic where the Taylor start is not taken: the free translations start at
  /// the translation that every prescribed translation of the space shares, per axis (after
  /// set_prescribed).
  void translate_with_supports(const SolveSpace& s);
  void commit(SolveSpace& s, const Assembly& a, double h);
  void compute_reactions(const SolveSpace& s, const Assembly& a);
  // rigid_step.cpp: the prescribed state of the space's rigid parts at t (trial buffers, dq) and
  // the state an ExternalContribution sees there; the forces there without elements (sp.work)
  TrialState rigid_trial(SolveSpace& s, const std::vector<int>& parts, double t, double h, std::vector<RigidMotion>& motion);
  void rigid_forces(SolveSpace& s, const TrialState& ts, const std::vector<RigidMotion>& motion,
                    ExternalContribution* extra);
};

}  // namespace giraffe
