#pragma once
// The plain data a Model reports and keeps (model.hpp): Newton and step statuses, energies,
// support reactions, node ranges, checkpoint arrays, step-error estimates, state copies.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace giraffe {

/// Result of one Newton solve (FORMULATION.md §10 norms, all relative, at the last iteration).
struct NewtonStatus {
  bool converged = false;
  int iterations = 0;             ///< number of linear solves performed
  int factorizations = 0;         ///< numeric LU factorisations (fewer than iterations only with NewtonDef::reuse_factorization)
  double force_residual = 0.0;    ///< |R_u| / force reference
  double moment_residual = 0.0;   ///< |R_alpha| / moment reference
  double displacement_increment = 0.0; ///< |du| / |Delta u| of the last correction
  double rotation_increment = 0.0;     ///< |dalpha| / |Delta alpha| of the last correction
  double energy_norm = 0.0;       ///< |dq . R| of the last correction [J] (see NewtonDef)
  double assembly_seconds = 0.0;  ///< wall time in assembly (R and K into the cached CSC pattern)
  double factor_seconds = 0.0;    ///< wall time in sparse LU factorisation + solve
  std::string diverged;           ///< what failed when !converged (empty otherwise)
};

/// Result of Model::step / Model::solve_static.
struct StepStatus {
  bool converged = false;  ///< false: the model stays at its last converged (sub)step, time() tells where
  int substeps = 0;        ///< converged substeps (1 without cut-back)
  int cuts = 0;            ///< number of halvings
  int full_newton_retries = 0;  ///< ReuseFactorization::automatic: modified solves that failed and were redone with full Newton
  int iterations = 0;      ///< Newton iterations over all attempts
  int solved_components = 0;   ///< independent components solved (Model::step; 0: one solve of the whole model)
  int skipped_components = 0;  ///< components at rest that nothing touched (not solved)
  int factorizations = 0;  ///< numeric LU factorisations over all attempts
  int rigid_steps = 0;     ///< rigid parts moved to their prescribed state (RodModel::rigid: no assembly, no solve)
  double assembly_seconds = 0.0;  ///< wall time in assembly over all attempts
  double factor_seconds = 0.0;    ///< wall time in LU factorisation + solves over all attempts
  NewtonStatus newton;     ///< the last Newton solve
  std::string message;     ///< when !converged: step, time, step size and what diverged
  std::string notice;      ///< lines the host prints: a linear rod that passed its linear_limit (once per rod)

  /// Adds the counters and times of a later solve (`newton` becomes part's; converged and
  /// message stay): the one way to total step statuses, over components, increments or a run.
  void add(const StepStatus& part);
};

/// Energies [J]. Balance: kinetic + strain + contact = initial + external_work
/// + external_contribution_work - dissipated (up to time-integration error).
struct Energies {
  double kinetic = 0.0;   ///< T = 1/2 int (rhoA |v|^2 + W.J W) ds
  double strain = 0.0;    ///< W = 1/2 int sigma_r . eps_r ds
  double contact = 0.0;   ///< rod-rod penalty potential 1/2 eps g^2
  double dissipated = 0.0;     ///< Rayleigh + rod-rod contact damping, time-integrated
  double external_work = 0.0;  ///< loads, gravity and prescribed motions (support reactions)
  double external_contribution_work = 0.0;      ///< work of ExternalContribution forces on the rods
  double external_contribution_potential = 0.0; ///< as reported at the last converged iteration
  double external_contribution_dissipated = 0.0; ///< time-integrated reported power
};

/// Reaction at one supported node (FORMULATION.md §9): force [N] and moment [N m], spatial,
/// exerted by the support on the rod (zero for free DOFs of the support's mask).
struct SupportReaction {
  int rod = 0;
  int node = 0; ///< global node
  Eigen::Matrix<double, 6, 1> values = Eigen::Matrix<double, 6, 1>::Zero();
};

struct NodeRange {
  int first = 0; ///< first global node of the rod
  int count = 0; ///< number of nodes of the rod
};

/// A restart checkpoint's named arrays (Model::save_state); the host stores them. Reals are
/// copied bit for bit; counters, indices and flags are 64-bit integers.
struct StateArrays {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;
};

/// Zienkiewicz & Xie (1991) estimate of the local error of the steps since a StateCopy
/// (Model::step_error): the largest nodal |(beta - 1/6) h^2 (a_{n+1} - a_n)|.
struct StepError {
  double displacement = 0.0;  ///< [m]
  double rotation = 0.0;      ///< [rad] (from the spatial angular accelerations)
  double surface = 0.0;       ///< [m] largest |e_u| + r |e_theta| (r the node's contact radius): a section's surface point
};

/// In-memory copy of a model's committed state (Model::keep_state), for a host that rejects
/// a step: the nodal kinematics, the elements' frames, the Newton references, the pairs, the
/// reactions and the energy ledger. The solver caches are not copied and stay warm.
class StateCopy {
 public:
  StateCopy();
  ~StateCopy();
  StateCopy(StateCopy&&) noexcept;
  StateCopy& operator=(StateCopy&&) noexcept;
  struct Data;  ///< step_error.cpp
  std::unique_ptr<Data> data;
};

}  // namespace giraffe
