#pragma once
// Private state of giraffe::Model (not installed). Hot per-node arrays are kept as separate
// contiguous vectors; the per-element Gauss-point state lives in the element objects.

#include "giraffe/element.hpp"
#include "giraffe/linear_solver.hpp"
#include "giraffe/model.hpp"
#include "giraffe/newmark.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace giraffe {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// One element of either order, with its rod and global nodes.
struct ElementRef {
  int rod = 0;
  int order = 2;      ///< node count: 2 or 3
  int index = 0;      ///< into Model::Impl::el2 / el3
  std::vector<int> nodes;  ///< global nodes
};

/// A supported node (support reaction entry).
struct SupportEntry {
  int rod = 0;
  int node = 0;       ///< global
  std::array<bool, 6> fix{};
  const MotionDef* motion = nullptr;  ///< into def (owned by Impl::def)
};

/// Assembled system of one Newton iteration (all DOFs for R; free DOFs for K).
struct Assembly {
  VectorXd residual;                   ///< R over all 6 * dof-node equations
  std::vector<Eigen::Triplet<double, int>> triplets;  ///< K over free equations
  double ref_force = 0.0, ref_moment = 0.0;  ///< norms of the force parts (for §10 references)
  double strain_energy = 0.0, contact_energy = 0.0, contact_power = 0.0;
  double extra_energy = 0.0, extra_power = 0.0;
  VectorXd extra_force;                ///< ExternalContribution forces (all equations)
  VectorXd load;                       ///< external loads incl. gravity (all equations)
  VectorXd damping_force;              ///< Rayleigh forces C v (all equations)
  int contacts = 0;                    ///< active rod-rod pairs
};

struct Model::Impl {
  ModelDef def;
  // --- rods, sections
  std::vector<NodeRange> rod_range;
  std::vector<std::unique_ptr<RodSection>> section;  ///< per rod
  std::vector<SectionInertia> inertia;                ///< per rod
  std::vector<double> rod_radius;
  double run_ref_force = 0.0, run_ref_moment = 0.0, run_du = 0.0, run_da = 0.0, run_energy = 0.0;  ///< running maxima (§10 floors)
  double model_size = 1.0;  ///< [m] bounding-box diagonal of the reference nodes (norm floors)
  // --- elements
  std::vector<RodElement<2>> el2;
  std::vector<RodElement<3>> el3;
  std::vector<ElementRef> elements;
  std::vector<Eigen::MatrixXd> damping;  ///< Rayleigh C_e per element (empty if none)
  // --- nodes (global) and their equations
  std::vector<int> dof_node;   ///< node -> equation node (welded nodes share one)
  int equation_nodes = 0;
  std::vector<int> equation;   ///< 6 * equation node + k -> free equation index, or -1 (fixed)
  int free_equations = 0;
  std::vector<std::array<int, 6>> prescribed_motion;  ///< per equation node: support index or -1
  std::vector<Vector3d> x, v, acc, acc_hat, w, wdot, wdot_hat;
  std::vector<Matrix3d> triad, reference_triad;
  std::vector<double> radius;  ///< contact radius per node
  std::vector<SupportEntry> supports;
  std::vector<SupportReaction> reactions;
  std::vector<int> load_node;  ///< LoadDef -> global node
  // --- step state
  double t = 0.0;           ///< time, or load factor in static analysis
  double t_trial = 0.0;     ///< time (load factor) of the trial state
  std::vector<Vector3d> v_pred, a_pred, w_pred, wdot_pred;  ///< Newmark predictors of the step
  VectorXd dq;              ///< trial increments per equation (6 * equation_nodes)
  bool dynamic = false;     ///< current solve is dynamic
  double dt = 0.0;
  double load_scale = 1.0;  ///< static load factor at the trial (1 in dynamics)
  NewmarkCoefficients nm;
  std::vector<std::array<int, 2>> contact_pairs;  ///< element pairs from the broad phase
  std::vector<std::array<int, 2>> active_pairs;   ///< pairs in contact at the last commit
  SparseLu lu{LinearSolverType::klu};
  int step_count = 0;
  // --- energy bookkeeping (values at the last converged state)
  Energies energy;
  VectorXd last_load, last_extra_force, last_reaction_force, last_damping_force;
  double last_contact_power = 0.0, last_extra_power = 0.0;

  explicit Impl(const ModelDef& d);

  // assembly.cpp
  ElementTrial<2> trial2(const ElementRef& e) const;
  ElementTrial<3> trial3(const ElementRef& e) const;
  void assemble(Assembly& a, const ExternalContribution* extra, int iteration) const;
  std::vector<Vector3d> trial_positions() const;
  std::vector<Vector3d> trial_velocities() const;
  Vector3d trial_velocity(int node) const;
  Vector3d trial_angular_velocity(int node) const;
  void form_rayleigh();
  void find_contact_pairs();

  // solver.cpp
  NewtonStatus newton(const ExternalContribution* extra, Assembly& a);
  bool attempt(double t_new, double h, const ExternalContribution* extra, StepStatus& st);
  void set_prescribed(double t_old, double t_new);
  void commit(const Assembly& a, double h);
  void compute_reactions(const Assembly& a);

  double kinetic_energy() const;

  // helpers
  int eq(int node, int k) const { return 6 * dof_node[static_cast<std::size_t>(node)] + k; }
  Vector3d du(int node) const { return dq.segment<3>(eq(node, 0)); }
  Vector3d dalpha(int node) const { return dq.segment<3>(eq(node, 3)); }
};

}  // namespace giraffe
