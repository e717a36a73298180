#pragma once
// Solve spaces: the rods solved together in one Newton solve, with their equations, sparsity
// pattern, colouring and factorisation (solve_space.cpp), and the cache of the spaces of a model.

#include "giraffe/model_types.hpp"
#include "linear_solver.hpp"
#include "newmark.hpp"
#include "pattern.hpp"
#include "topology.hpp"

#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace giraffe {

struct RodState;

/// A 3x3 tangent block between two equation nodes outside the element pattern (rod-rod contact,
/// ExternalContribution::add_stiffness): rows ki0..ki0+2 of `row`, columns kj0..kj0+2 of `col`.
struct ExtraBlock {
  int row = 0, col = 0;  ///< equation nodes
  int ki0 = 0, kj0 = 0;  ///< first component (0: translations)
  Matrix3d k;
};

/// Sorted, unique (row, col) equation-node pairs of the extra blocks: the key of a pattern.
std::vector<std::pair<int, int>> extra_block_key(const std::vector<ExtraBlock>& blocks);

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
  double ref_force = 0.0, ref_moment = 0.0;  ///< norms of the force parts (for FORMULATION.md §10 references)
  VectorXd inertial;                   ///< inertia forces (all equations)
  VectorXd extra_force;                ///< ExternalContribution forces and spatial moments (all equations)
  VectorXd load;                       ///< external loads incl. gravity (all equations)
  VectorXd damping_force;              ///< Rayleigh forces C v (all equations)
  int contacts = 0;                    ///< active rod-rod pairs
};

/// The Newton shortcut of a linear space (newton.cpp, Assembler::linear_shortcut): with linear
/// elements only, and no moment loads or rod-rod pairs, R(q) = R_el(q) + E(q), R_el affine in q
/// with the constant element Newton matrix A, E the ExternalContribution (grain-rod contact).
/// A solve with the factorised matrix F gives F delta = -R(q); so at q + delta
///   R = R(q) + A delta + E(q + delta) - E(q) = -D delta + E(q + delta) - E(q),  D = F - A,
/// and an iteration costs E and a product with D (the contact blocks of the factorised tangent),
/// not an element pass; the converged state is confirmed by a full assembly.
struct LinearShortcut {
  SparseMatrix matrix;     ///< A on the free equations (element pattern)
  double a1 = -1.0;        ///< Newmark a1 of `matrix` (-1: not formed)
  SparseMatrix d;          ///< D = F - A of the current factorisation F (entries above round-off)
  VectorXd d_delta;        ///< D delta
  Assembly extra;          ///< E alone at the last evaluation
  VectorXd extra_before;   ///< E of the evaluation before, on the free equations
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
/// factorisation; a space is cached under its rod set (SpaceCache).
struct SolveSpace {
  SolveSpace(const Topology& topo, const std::vector<int>& rods);
  std::vector<int> rods;            ///< sorted
  bool whole = false;               ///< all rods of the model
  bool rigid = false;               ///< rigid rods only (RodModel::rigid): no equations, pattern or factorisation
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
  int reuse_excess = 0;    ///< solves above reuse_baseline summed over the steps since (newton.cpp)
  std::vector<std::array<int, 2>> contact_pairs;  ///< this attempt's broad-phase pairs inside the space
  /// per contact pair: node-rule decision of its point contact for the current Newton solve
  /// (-1 undecided, 0 left to the neighbouring pair, 1 owned), see rod_pair_contact
  std::vector<signed char> pair_ownership;
  Assembly work;                    ///< reused by every Newton solve (keeps its CSC arrays between steps)
  LinearShortcut shortcut;          ///< of an all-linear space
  VectorXd gravity_load;            ///< consistent gravity loads at unit load factor (assembly.cpp; empty: not formed)
  std::vector<Vector3d> trial_position, trial_velocity, trial_omega;  ///< TrialState buffers (its nodes valid)
  // --- the attempt in progress (set by the stepper, stepper.cpp)
  double dt = 0.0;          ///< step size of the attempt
  double t_trial = 0.0;     ///< time (load factor) of the trial state
  double load_scale = 1.0;  ///< static load factor at the trial (1 in dynamics)
  NewmarkCoefficients nm;
  // --- what its commits add, merged into the model in a fixed order (Model::Impl::merge)
  Energies energy_delta;    ///< increments of the time-integrated energies
  std::vector<std::array<int, 2>> active_pairs;  ///< pairs in contact at its last commit

 private:
  void build_pattern(const Topology& topo);
  void color_elements(const Topology& topo);
};

/// The spaces of a model: the whole model, and connected components by rod set, with the
/// broad-phase pairs of the step that define the components.
struct SpaceCache {
  std::unique_ptr<SolveSpace> whole;
  std::map<std::vector<int>, std::unique_ptr<SolveSpace>> components;
  std::vector<std::array<int, 2>> step_pairs;  ///< broad-phase pairs at the start of the step
  int step_pairs_state = -1;      ///< step_count when step_pairs were found (committed positions of then)
  double step_pairs_time = 0.0;   ///< and the time t then

  SolveSpace& space_of(const Topology& topo, const std::vector<int>& rods);
  /// Pinball broad phase at the committed positions (Sect. 3.2) into step_pairs.
  void find_contact_pairs(const Topology& topo, const RodState& state);
  /// Rod sets solved independently in this step: welds and step_pairs join rods.
  std::vector<std::vector<int>> components_of_step(const Topology& topo) const;
  /// The broad-phase pairs of the step that lie inside the space (all of them for the whole model).
  void assign_pairs(const Topology& topo, SolveSpace& sp) const;
};

}  // namespace giraffe
