#pragma once
// Private state of giraffe::Model (not installed). Hot per-node arrays are kept as separate
// contiguous vectors; the per-element Gauss-point state lives in the element objects.

#include "giraffe/element.hpp"
#include "giraffe/linear_solver.hpp"
#include "giraffe/model.hpp"
#include "giraffe/newmark.hpp"
#include "giraffe/rod_contact.hpp"
#include "pattern.hpp"

#include <Eigen/Core>

#include <array>
#include <map>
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

/// Assembled system of one Newton iteration of one SolveSpace. The vectors span all 6 *
/// dof-node equations of the model, but only the entries of the space's equation nodes are
/// written (and zeroed) by its assembly; the others stay zero.
struct Assembly {
  VectorXd residual;                   ///< R (all 6 * dof-node equations)
  SparseMatrix k;                      ///< K over the space's free equations on its element pattern (values)
  std::vector<ExtraBlock> extra_blocks;  ///< K blocks outside the element pattern
  bool with_tangent = true;            ///< false: only R was assembled (k, extra_blocks stale)
  std::vector<double> element_energy;  ///< strain energy per element (model numbering)
  std::vector<double> element_contact_energy;  ///< rod-rod penalty energy, per first element of a pair
  std::vector<double> element_contact_power;   ///< rod-rod damping power, per first element of a pair
  std::vector<double> node_extra_energy;       ///< ExternalContribution potential per node (add_energy)
  std::vector<double> node_extra_power;        ///< ExternalContribution power per node
  double ref_force = 0.0, ref_moment = 0.0;  ///< norms of the force parts (for §10 references)
  VectorXd inertial;                   ///< inertia forces (all equations)
  VectorXd extra_force;                ///< ExternalContribution forces and spatial moments (all equations)
  VectorXd load;                       ///< external loads incl. gravity (all equations)
  VectorXd damping_force;              ///< Rayleigh forces C v (all equations)
  int contacts = 0;                    ///< active rod-rod pairs
};

/// Pattern with extra blocks, cached by the set of extra blocks (rod-rod contact pairs, coupling)
struct ExtendedPattern {
  std::vector<std::pair<int, int>> key;  ///< sorted (row, col) equation-node pairs outside the element pattern
  BlockPattern pattern;
  std::vector<int> element_to_extended;  ///< element pattern slot -> pattern slot
  int builds = 0;                         ///< number of (re)builds
};

/// The equations of one Newton solve: the rods of one connected component of the step (rods
/// joined by welds or by rod-rod contact candidates) or the whole model. Independent components
/// are solved one after the other, each with its own free numbering, sparsity pattern and
/// factorisation; a space is cached under its rod set (solve_space.cpp).
struct SolveSpace {
  explicit SolveSpace(LinearSolverType solver) : lu(solver) {}
  std::vector<int> rods;            ///< sorted
  bool whole = false;               ///< all rods of the model
  std::vector<int> elements;        ///< model element indices (ascending)
  std::vector<int> nodes;           ///< global nodes (ascending)
  std::vector<int> equation_nodes;  ///< equation nodes (ascending, unique)
  std::vector<char> solves;         ///< per global node: 1 in this space (TrialState::solving)
  std::vector<int> supports;        ///< support entries at its nodes
  std::vector<int> loads;           ///< LoadDef indices on its rods
  std::vector<int> equation;        ///< 6 * equation node + k -> free equation of the space or -1
  int free_equations = 0;
  FreeNumbering numbering;
  BlockPattern element_pattern;     ///< blocks between the nodes of every element (welds merged)
  std::vector<int> element_slot_offset;  ///< per model element: first entry in element_slots (-1: not here)
  std::vector<int> element_slots;   ///< per element, column-major (6NN)^2: value slot or -1 (fixed)
  std::vector<std::vector<int>> element_colors;  ///< model elements grouped so no two of a group share an equation node
  ExtendedPattern extended;
  SparseLu lu;
  bool factor_valid = false;        ///< lu holds a factorisation of a Newton matrix
  double factor_a1 = 0.0;           ///< Newmark a1 (0: static) of that matrix
  std::vector<std::pair<int, int>> factor_key;  ///< its extra-block key
  int reuse_baseline = 0;  ///< solves of the last converged step after its newest factorisation
  int reuse_excess = 0;    ///< solves above reuse_baseline summed over the steps since (solver.cpp)
  std::vector<std::array<int, 2>> contact_pairs;  ///< this attempt's broad-phase pairs inside the space
  /// per contact pair: node-rule decision of its point contact for the current Newton solve
  /// (-1 undecided, 0 left to the neighbouring pair, 1 owned), see rod_pair_contact
  std::vector<signed char> pair_ownership;
  Assembly work;                    ///< reused by every Newton solve (keeps its CSC arrays between steps)
  std::vector<Vector3d> trial_position, trial_velocity, trial_omega;  ///< TrialState buffers (its nodes valid)
  // --- the attempt in progress (set by Model::Impl::attempt)
  double dt = 0.0;          ///< step size of the attempt
  double t_trial = 0.0;     ///< time (load factor) of the trial state
  double load_scale = 1.0;  ///< static load factor at the trial (1 in dynamics)
  NewmarkCoefficients nm;
  // --- what its commits add, merged into the model by Model::Impl::merge_space (fixed order)
  Energies energy_delta;    ///< increments of the time-integrated energies
  std::vector<std::array<int, 2>> active_pairs;  ///< pairs in contact at its last commit
};

struct Model::Impl {
  ModelDef def;
  // --- rods, sections
  std::vector<NodeRange> rod_range;
  std::vector<std::unique_ptr<RodSection>> section;  ///< per rod
  std::vector<SectionInertia> inertia;                ///< per rod
  std::vector<double> rod_radius;
  /// Running maxima of the Newton references per rod (§10 floors); a solve uses the largest over its rods.
  struct RunningReferences {
    double force = 0.0, moment = 0.0, du = 0.0, da = 0.0, energy = 0.0;
  };
  std::vector<RunningReferences> rod_references;
  double model_size = 1.0;  ///< [m] bounding-box diagonal of the reference nodes (norm floors)
  double max_axial_stiffness = 0.0;    ///< [N] largest EA (or GA) of the rods (round-off floor of R_u)
  double max_bending_stiffness = 0.0;  ///< [N m^2] largest EI (or GJ) of the rods (round-off floor of R_alpha)
  double min_element_length = 1e300;   ///< [m] shortest reference element chord length
  double axial_transit_time = 1e300;   ///< [s] shortest node spacing over the axial wave speed sqrt(E / rho)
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
  std::vector<Vector3d> v_pred, a_pred, w_pred, wdot_pred;  ///< Newmark predictors of the step
  VectorXd dq;              ///< trial increments per equation (6 * equation_nodes)
  bool dynamic = false;     ///< current solve is dynamic
  std::vector<std::array<int, 2>> active_pairs;   ///< pairs in contact at the last commit
  bool initial_acceleration_done = false;  ///< M a0 = F - R solved (first dynamic step)
  int step_count = 0;
  // --- solve spaces (solve_space.cpp): the whole model, and connected components by rod set
  std::unique_ptr<SolveSpace> whole;
  std::map<std::vector<int>, std::unique_ptr<SolveSpace>> component_spaces;
  std::vector<std::array<int, 2>> step_pairs;  ///< broad-phase pairs at the start of the step
  int step_pairs_state = -1;      ///< step_count when step_pairs were found (committed positions of then)
  double step_pairs_time = 0.0;   ///< and the time t then
  // --- energy bookkeeping (values at the last converged state)
  Energies energy;
  VectorXd last_load, last_extra_force, last_reaction_force, last_damping_force;
  std::vector<double> element_strain, element_kinetic, element_contact, element_contact_power;  ///< per element
  std::vector<double> node_extra_energy, node_extra_power;  ///< per node

  explicit Impl(const ModelDef& d);

  // assembly.cpp
  ElementTrial<2> trial2(const ElementRef& e) const;
  ElementTrial<3> trial3(const ElementRef& e) const;
  void build_element_pattern(SolveSpace& s) const;
  void assemble(SolveSpace& s, Assembly& a, const ExternalContribution* extra, int iteration, bool with_tangent = true);
  /// The Newton matrix of `a` (element pattern, or the extended pattern when a has extra blocks);
  /// `key` receives the extra-block key.
  const SparseMatrix& newton_matrix(SolveSpace& s, Assembly& a, std::vector<std::pair<int, int>>& key);
  /// M a0 = F_ext - R at the start of the first dynamic step (sets acc, wdot and their hats).
  void initial_acceleration(double h, const ExternalContribution* extra);
  /// The state handed to an ExternalContribution, filled for the nodes of `s` (its buffers).
  TrialState trial_state(SolveSpace& s, int iteration) const;
  Vector3d trial_velocity(const SolveSpace& s, int node) const;
  Vector3d trial_angular_velocity(const SolveSpace& s, int node) const;
  void form_rayleigh(const SolveSpace& s);
  /// Pinball broad phase at the committed positions (Sect. 3.2) into step_pairs.
  void find_contact_pairs();
  /// Geometry of a rod-rod contact pair at the trial state: end nodes, their positions, rod tips,
  /// far ends of the following elements (where not a tip), sum of the contact radii.
  struct PairGeometry {
    std::array<int, 4> nodes{};
    std::array<Vector3d, 4> x;
    SegmentTips tips;
    Vector3d n1 = Vector3d::Zero(), n2 = Vector3d::Zero();
    double radius_sum = 0.0;
    const Vector3d* next1() const { return tips.hi1 ? nullptr : &n1; }
    const Vector3d* next2() const { return tips.hi2 ? nullptr : &n2; }
  };
  PairGeometry pair_geometry(const std::array<int, 2>& pair) const;
  /// Re-evaluates the node rules of the decided pairs at the trial state, stores the new decisions
  /// and returns how many changed for a penetrating pair.
  int recheck_contact_ownership(SolveSpace& s) const;

  // solve_space.cpp
  SolveSpace& space_of(const std::vector<int>& rods);
  /// Rod sets solved independently in this step: welds and step_pairs join rods.
  std::vector<std::vector<int>> components() const;
  /// True when the rods of `s` are at rest, unloaded and undriven over [t, t + horizon] and
  /// without gravity: nothing in the space changes, so its residual stays at its converged value.
  bool space_at_rest(const SolveSpace& s, double horizon) const;
  /// The rods marked in `in_rod` are motionless (|v|, |omega|, |a|, |omega dot| <= tol), with no
  /// gravity, no active load over [t, t + horizon] and no driven support (model.cpp).
  bool rods_at_rest(const std::vector<char>& in_rod, double horizon, double tol) const;

  // solver.cpp
  /// `modified`: reuse the space's factorisation while it contracts (NewtonDef::reuse_factorization)
  NewtonStatus newton(SolveSpace& s, const ExternalContribution* extra, Assembly& a, bool modified);
  /// `full_newton`: a fresh tangent every iteration whatever NewtonDef::reuse_factorization says
  bool attempt(SolveSpace& s, double t_old, double t_new, double h, const ExternalContribution* extra, StepStatus& st,
               bool full_newton = false);
  void set_prescribed(const SolveSpace& s, double t_old, double t_new);
  void commit(SolveSpace& s, const Assembly& a, double h);
  /// Adds what the space's commits recorded (energies, active pairs) to the model and clears it.
  void merge_space(SolveSpace& s);
  void compute_reactions(const SolveSpace& s, const Assembly& a);

  double element_kinetic_energy(const ElementRef& e) const;
  /// Totals of the per-element and per-node energies into `energy`.
  void sum_energies();

  // helpers
  int eq(int node, int k) const { return 6 * dof_node[static_cast<std::size_t>(node)] + k; }
  Vector3d du(int node) const { return dq.segment<3>(eq(node, 0)); }
  Vector3d dalpha(int node) const { return dq.segment<3>(eq(node, 3)); }
};

}  // namespace giraffe
