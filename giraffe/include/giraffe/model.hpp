#pragma once
// giraffe::Model — runtime rod model built once from a ModelDef (stages per step:
// predict -> Newton(assemble, solve, update) -> accept; see solver.cpp).
//
// Global nodes are the rod nodes, numbered rod after rod, each rod's nodes contiguous from its
// start (mid-nodes of quadratic elements included). Welded nodes stay separate global nodes but
// share their six equations.

#include "giraffe/external.hpp"
#include "giraffe/model_def.hpp"
#include "giraffe/model_types.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <map>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace giraffe {

class Model {
 public:
  /// Builds and validates; throws std::invalid_argument on a bad definition.
  explicit Model(const ModelDef& def);
  ~Model();  ///< a Model is neither copied nor moved (no user needs either; hold it by unique_ptr)

  /// One dynamic (Newmark / generalized-alpha) step of size dt, cut back by halving down to
  /// SolverDef::min_dt. `extra` is evaluated at every Newton iteration.
  /// Rods that cannot touch each other in the step (no weld, no overlapping pinball spheres at
  /// its start) are solved as independent components, each with its own Newton solve and
  /// cut-backs; a component at rest, unloaded and untouched by `extra` is not solved. If a
  /// component fails, the ones solved before it have already reached the step's end.
  [[nodiscard]] StepStatus step(double dt, ExternalContribution* extra = nullptr);
  /// Static solution: the load factor goes from its current value to 1 in `increments` equal
  /// increments (each cut back on failure); loads, gravity and prescribed motion amplitudes are
  /// scaled by the load factor. time() then holds the load factor.
  [[nodiscard]] StepStatus solve_static(int increments, ExternalContribution* extra = nullptr);
  /// One static load increment from the current load factor to `factor` (cut back by halving on
  /// failure, down to 1/1024 of the increment).
  [[nodiscard]] StepStatus solve_static_to(double factor, ExternalContribution* extra = nullptr);

  double time() const;
  /// Shortest node spacing over the axial wave speed, l sqrt(rhoA / EA) [s] (the predictor's
  /// "auto" threshold and the rod line of the step report).
  double axial_transit_time() const;
  int node_count() const;
  int rod_count() const;
  int element_count() const;
  NodeRange rod_nodes(int rod) const;
  /// Global node indices of element e (2 or 3, in element order: start, [mid,] end).
  const std::vector<int>& element_nodes(int e) const;
  int element_rod(int e) const;

  const Eigen::Vector3d& position(int node) const;   ///< [m]
  Eigen::Vector3d rotation(int node) const;          ///< rotation vector theta e (|theta| <= pi) taking the reference triad to the current one [rad]
  const Eigen::Matrix3d& triad(int node) const;      ///< columns t1 t2 t3 (t3 ~ axis)
  const Eigen::Vector3d& velocity(int node) const;   ///< [m/s]
  const Eigen::Vector3d& angular_velocity(int node) const; ///< spatial [rad/s]
  const Eigen::Vector3d& acceleration(int node) const;     ///< [m/s^2]
  double contact_radius(int node) const;             ///< [m]
  /// Overwrite the current velocity of a node (initial conditions).
  void set_velocity(int node, const Eigen::Vector3d& v, const Eigen::Vector3d& omega);

  /// Per supported node, in definition order (rod order, then support order; "all" expands
  /// into the rod's nodes). Valid after a converged step.
  const std::vector<SupportReaction>& reactions() const;
  Energies energies() const;

  /// True when the rod (and every rod welded to it) is at rest (|v|, |omega|, |a| below tol),
  /// has no active load or prescribed motion at time() (nor over the next `horizon` seconds),
  /// no gravity, and no rod-rod contact. Such a rod needs no solve while nothing touches it.
  bool rod_at_rest(int rod, double horizon, double tol = 1e-12) const;

  /// Rod r's largest nodal rotation from its reference triad [rad] and largest linearised chord
  /// strain [-] (what RodDef::linear_limit bounds; linear_rod.hpp).
  std::pair<double, double> linear_measure(int rod) const;
  /// Whether rod r is solved by its linear elements now (RodModel::linear, or automatic before its switch).
  bool solved_linear(int rod) const;

  const ModelDef& definition() const;

  /// Lowest `count` small-amplitude natural circular frequencies [rad/s] about the current
  /// configuration (tangent stiffness and consistent mass on the free DOFs, dense solve: meant
  /// for calibration-size models of up to a few thousand DOFs).
  std::vector<double> natural_frequencies(int count) const;

  /// Restart checkpoint (checkpoint.cpp): nodal positions, triads, velocities, accelerations
  /// and the Newmark hat terms; the elements' Gauss-point state; clock and step count; the
  /// running Newton references (FORMULATION.md §10 floors); the rod-rod pairs in contact; the energy ledger
  /// with the forces of its trapezoidal rule; the reactions. Saving also drops the solver caches
  /// (solve spaces, patterns, factorisations), which cannot be saved: the run that saved and
  /// one restored from the archive then both form a fresh factorisation at the next step and
  /// do the same arithmetic. restore_state expects a Model built from the same definition
  /// (std::invalid_argument on a mismatch).
  void save_state(StateArrays& out);
  void restore_state(const StateArrays& in);

  /// Copies the committed state into `into` / returns to it (step_error.cpp). A model that
  /// returns to a copy goes on from it as if the steps since had not been taken.
  void keep_state(StateCopy& into) const;
  void return_to(const StateCopy& copy);
  /// Local error estimate of the steps since `before` (one step of h = time() - before's time
  /// without cut-backs), with beta of SolverDef::newmark (FORMULATION.md §8).
  StepError step_error(const StateCopy& before) const;

  struct Impl;  ///< implementation detail (src/model_impl.hpp), not part of the API

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace giraffe
