#pragma once
// Private state of giraffe::Model (not installed). Hot per-node arrays are kept as separate
// contiguous vectors; the per-element Gauss-point state lives in the element objects.

#include "giraffe/element.hpp"
#include "giraffe/linear_solver.hpp"
#include "giraffe/model.hpp"
#include "giraffe/newmark.hpp"
#include "pattern.hpp"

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
  double arc_start = 0.0, arc_end = 0.0;  ///< reference arc length (sum of chords) of its ends along the rod [m]
};

/// A supported node (support reaction entry).
struct SupportEntry {
  int rod = 0;
  int node = 0;       ///< global
  std::array<bool, 6> fix{};
  const MotionDef* motion = nullptr;  ///< into def (owned by Impl::def)
};

/// A 3x3 tangent block between two equation nodes outside the element pattern (rod-rod contact,
/// ExternalContribution::add_stiffness): rows ki0..ki0+2 of `row`, columns kj0..kj0+2 of `col`.
struct ExtraBlock {
  int row = 0, col = 0;  ///< equation nodes
  int ki0 = 0, kj0 = 0;  ///< first component (0: translations)
  Matrix3d k;
};

/// Assembled system of one Newton iteration (all DOFs for R; free DOFs for K).
struct Assembly {
  VectorXd residual;                   ///< R over all 6 * dof-node equations
  SparseMatrix k;                      ///< K over free equations on the element pattern (values)
  std::vector<ExtraBlock> extra_blocks;  ///< K blocks outside the element pattern
  bool with_tangent = true;            ///< false: only R was assembled (k, extra_blocks stale)
  std::vector<double> element_energy;  ///< strain energy per element (summed in element order)
  double ref_force = 0.0, ref_moment = 0.0;  ///< norms of the force parts (for §10 references)
  double strain_energy = 0.0, contact_energy = 0.0, contact_power = 0.0;
  double extra_energy = 0.0, extra_power = 0.0;
  VectorXd extra_force;                ///< ExternalContribution forces and spatial moments (all equations)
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
  double max_axial_stiffness = 0.0;    ///< [N] largest EA (or GA) of the rods (round-off floor of R_u)
  double max_bending_stiffness = 0.0;  ///< [N m^2] largest EI (or GJ) of the rods (round-off floor of R_alpha)
  double min_element_length = 1e300;   ///< [m] shortest reference element chord length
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
  Assembly work;  ///< reused by every Newton solve (keeps its CSC arrays between steps)
  // --- Newton matrix pattern (assembly.cpp): fixed element pattern, computed once
  FreeNumbering numbering;
  BlockPattern element_pattern;   ///< blocks between the nodes of every element (welds merged)
  std::vector<int> element_slot_offset;  ///< per element: first entry in element_slots
  std::vector<int> element_slots;  ///< per element, column-major (6NN)^2: value slot or -1 (fixed)
  std::vector<std::vector<int>> element_colors;  ///< elements grouped so no two of a group share an equation node
  /// Pattern with extra blocks, cached by the set of extra blocks (rod-rod contact pairs, coupling)
  struct ExtendedPattern {
    std::vector<std::pair<int, int>> key;  ///< sorted (row, col) equation-node pairs outside element_pattern
    BlockPattern pattern;
    std::vector<int> element_to_extended;  ///< element_pattern slot -> pattern slot
    int builds = 0;                         ///< number of (re)builds (tests)
  } extended;
  // --- factorisation reuse (NewtonDef::reuse_factorization)
  bool factor_valid = false;        ///< lu holds a factorisation of a Newton matrix
  double factor_a1 = 0.0;           ///< Newmark a1 (0: static) of that matrix
  std::vector<std::pair<int, int>> factor_key;  ///< its extra-block key
  int reuse_baseline = 0;  ///< solves of the last converged step after its newest factorisation
  int reuse_excess = 0;    ///< solves above reuse_baseline summed over the steps since (solver.cpp)
  bool initial_acceleration_done = false;  ///< M a0 = F - R solved (first dynamic step)
  int step_count = 0;
  // --- energy bookkeeping (values at the last converged state)
  Energies energy;
  VectorXd last_load, last_extra_force, last_reaction_force, last_damping_force;
  double last_contact_power = 0.0, last_extra_power = 0.0;

  explicit Impl(const ModelDef& d);

  // assembly.cpp
  ElementTrial<2> trial2(const ElementRef& e) const;
  ElementTrial<3> trial3(const ElementRef& e) const;
  void build_element_pattern();
  void assemble(Assembly& a, const ExternalContribution* extra, int iteration, bool with_tangent = true);
  /// The Newton matrix of `a` (element pattern, or the extended pattern when a has extra blocks);
  /// `key` receives the extra-block key.
  const SparseMatrix& newton_matrix(Assembly& a, std::vector<std::pair<int, int>>& key);
  /// M a0 = F_ext - R at the start of the first dynamic step (sets acc, wdot and their hats).
  void initial_acceleration(double h, const ExternalContribution* extra);
  std::vector<Vector3d> trial_positions() const;
  std::vector<Vector3d> trial_velocities() const;
  std::vector<Vector3d> trial_angular_velocities() const;
  /// Node arrays of the state handed to an ExternalContribution (the TrialState points into them).
  struct TrialBuffers {
    std::vector<Vector3d> position, velocity, angular_velocity;
  };
  TrialState trial_state(TrialBuffers& buffers, int iteration) const;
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
