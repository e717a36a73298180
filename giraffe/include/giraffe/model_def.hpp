#pragma once
// giraffe::ModelDef — plain definition structs for a rod model (SI units throughout).
//
// These mirror the rod-related keys of case-format.md. The case reader (outside giraffe) fills
// them; giraffe never sees JSON. Every field has a documented default; Model's constructor
// validates the whole definition once and throws std::invalid_argument naming the offending
// rod/support/load on bad input.

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace giraffe {

/// Linear elastic isotropic material. JSON: materials.<name>.{E, nu, density}.
/// The elastic constants and density of a rod material (the grains' psy::MaterialDef adds the
/// contact properties; the libraries stay independent, and the field names are the same).
struct MaterialDef {
  std::string name;            ///< key in "materials"
  double youngs_modulus = 0.0; ///< E [Pa]
  double poisson_ratio = 0.0;  ///< nu [-]; G = E / (2 (1 + nu))
  double density = 0.0;        ///< [kg/m^3]
};

/// Explicit section constants (JSON: rods[].section). Principal axes t1, t2; axis along t3.
struct SectionDef {
  double EA = 0.0;      ///< axial stiffness [N]
  double GA1 = 0.0;     ///< shear stiffness along t1 [N] (already times any shear factor)
  double GA2 = 0.0;     ///< shear stiffness along t2 [N]
  double EI1 = 0.0;     ///< bending stiffness about t1 [N m^2]
  double EI2 = 0.0;     ///< bending stiffness about t2 [N m^2]
  double GJ = 0.0;      ///< torsional stiffness [N m^2]
  double rhoA = 0.0;    ///< mass per unit length [kg/m]
  double rhoI1 = 0.0;   ///< rotary inertia per length about t1 [kg m]
  double rhoI2 = 0.0;   ///< rotary inertia per length about t2 [kg m]; polar = rhoI1 + rhoI2
  double radius = 0.0;  ///< contact radius [m] (rod-rod and grain-rod contact)
};

enum class ElementType { linear, quadratic }; ///< 2-node / 3-node Lagrangian rod elements

/// Scalar time history h(t) multiplying a load or a prescribed motion.
/// JSON: "history": {"type": ..., parameters below}.
enum class HistoryType {
  constant, ///< h = 1
  ramp,     ///< 0 before start, linear to 1 at end, 1 afterwards
  triangle, ///< 0 before start, linear to 1 at peak, linear to 0 at end, 0 afterwards
  table,    ///< piecewise linear through (times[k], values[k]); ends held constant
  sine      ///< sin(2 pi frequency t + phase)
};

struct HistoryDef {
  HistoryType type = HistoryType::constant;
  double start = 0.0;     ///< [s] ramp/triangle
  double peak = 0.0;      ///< [s] triangle
  double end = 0.0;       ///< [s] ramp/triangle
  double frequency = 0.0; ///< [Hz] sine
  double phase = 0.0;     ///< [rad] sine
  std::vector<double> times;  ///< [s] table, strictly increasing
  std::vector<double> values; ///< [-] table, same length as times
};

/// Prescribed translation of the fixed translational DOFs of a support:
/// u(t) = amplitude * h(t) (JSON "motion": {"type": "sine", "amplitude": [..], "frequency": f},
/// i.e. the history keys sit beside "amplitude"). Fixed rotational DOFs stay held.
struct MotionDef {
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero(); ///< [m] half the peak-to-peak travel for sine
  HistoryDef history;
};

/// Support node value meaning "every node of the rod" (JSON "at": "all"): a whole rod is driven.
inline constexpr int kAllNodes = -1;

/// JSON: rods[].supports[] = {"at": "start"|"end"|"all" or "node": i, "fix": ["ux",..,"rz"], "motion"}.
struct SupportDef {
  int node = 0;  ///< rod-local node index (start = 0, end = node count - 1) or kAllNodes
  std::array<bool, 6> fix{true, true, true, true, true, true}; ///< ux uy uz rx ry rz
  std::optional<MotionDef> motion; ///< drives the fixed translations instead of holding them at 0
};

/// Rayleigh damping C = alpha M + beta K_t (FORMULATION.md §8). JSON: rods[].rayleigh.{alpha, beta}.
struct RayleighDef {
  double alpha = 0.0; ///< mass multiplier [1/s]
  double beta = 0.0;  ///< stiffness multiplier [s]
};

/// How a rod is solved. JSON: rods[].model.
/// exact: the geometrically exact formulation (Sect. 3, FORMULATION.md §3-§8).
/// linear: linear Timoshenko elements about the reference configuration, K0 and M0 of the exact
/// element at the reference (linear_element.hpp): the same section constants, mass and Rayleigh
/// damping; the Newmark matrix is constant while the step is (one factorisation, one
/// back-substitution per step). Translations are in K0's null space, so the rigid motion a support
/// prescribes is exact. A rod whose rotation or strain passes `linear_limit` says so once.
/// automatic: linear until its rotation or strain passes `linear_limit`, exact from that step on
/// (the automatic rods of a Model switch together, with one notice); the host's "auto" makes a
/// rod automatic or exact before the run from a linear static estimate (estimate_linear_response).
/// rigid: only on request (it changes the physics): the rod translates with the motion its
/// supports prescribe, x = X + u(t) - u(0), v = u'(t), a = u''(t), its triads held, with no FEM
/// solve; its support reactions are what that motion needs (rigid_part.hpp for the rules).
enum class RodModel { exact, linear, automatic, rigid };

/// The default RodDef::linear_limit: largest nodal rotation [rad] (and chord strain [-]) a linear
/// rod is meant for. From the chart cases/10_elastica/linear_limit.png: a cantilever's linear tip
/// position errs by ~ 0.4 theta of its displacement (the shortening it misses), 2 % at 0.05 rad.
inline constexpr double kDefaultLinearLimit = 0.05;

/// One rod. JSON: rods[].
struct RodDef {
  std::string name;                     ///< "name"
  std::vector<Eigen::Vector3d> nodes;   ///< "nodes" (or from/to/elements via straight_nodes());
                                        ///< quadratic: odd count, mid-nodes included
  ElementType element = ElementType::quadratic; ///< "element": "linear" | "quadratic"
  int material = -1;      ///< index into ModelDef::materials ("material" name); -1 with `section`
  double diameter = 0.0;  ///< "diameter" [m], circular solid section from the material
  double shear_factor = 1.0; ///< "shear_factor": k_s in GA = k_s G A (GIRAFFE uses 1; FORMULATION.md §12)
  std::optional<SectionDef> section; ///< "section": explicit constants, overrides material+diameter
  std::optional<Eigen::Vector3d> triad_hint; ///< "triad_hint": direction of t1 (projected normal
                                             ///< to the axis); default: a global axis far from t3
  std::vector<SupportDef> supports;  ///< "supports"
  RayleighDef rayleigh;              ///< "rayleigh"
  Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero(); ///< "initial_velocity" [m/s], uniform
  RodModel model = RodModel::exact;  ///< "model": "exact" | "linear" | "rigid" ("auto": automatic)
  double linear_limit = kDefaultLinearLimit; ///< "linear_limit": see kDefaultLinearLimit
};

/// Nodes of a straight rod from `from` to `to` with `elements` elements (mid-nodes included
/// for quadratic elements). JSON "from", "to", "elements".
std::vector<Eigen::Vector3d> straight_nodes(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                            int elements, ElementType type);

/// Nodes of a circular arc: `from` rotated about the line through `center` along the unit
/// vector `axis` by angles 0 .. `angle` [rad], equally spaced (mid-nodes included for quadratic
/// elements). JSON "from", "arc": {"center", "axis", "angle" [deg]}, "elements".
std::vector<Eigen::Vector3d> arc_nodes(const Eigen::Vector3d& from, const Eigen::Vector3d& center,
                                       const Eigen::Vector3d& axis, double angle, int elements,
                                       ElementType type);

/// Rigid joint: all members share position and rotation (same equations). The member nodes
/// must coincide in the reference configuration. JSON: joints[].weld = [{"rod", "node"}, ..].
/// Whether two welded nodes coincide in the reference configuration: within 1e-9 (1 + |a|) [m].
inline bool weld_nodes_meet(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (b - a).norm() <= 1e-9 * (1.0 + a.norm());
}

struct WeldDef {
  struct Member {
    int rod = 0;  ///< index into ModelDef::rods ("rod" name)
    int node = 0; ///< rod-local node index
  };
  std::vector<Member> members;
};

/// Dead (fixed-direction) nodal force and moment times h(t). JSON: loads[].
/// In static analysis the history is not used: the load is scaled by the load factor.
struct LoadDef {
  int rod = 0;   ///< "rod" (name -> index)
  int node = 0;  ///< "node" or "at": "start" (0) | "end" (last node)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< [N] spatial
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(); ///< [N m] spatial (fixed axis)
  HistoryDef history;
};

/// Rod-to-rod contact (Sect. 3.2). JSON: contact.rod_rod.{penalty, damping, self_contact}.
/// Enabled when the key is present.
struct RodRodContactDef {
  bool enabled = false;
  double penalty = 0.0;     ///< epsilon_n [N/m], Eq. 22
  double damping = 0.0;     ///< normal damping c_n [N s/m] (0 = none, as in the paper)
  bool self_contact = true; ///< Remark 2: also pairs of non-adjacent elements of one rod
};

enum class Analysis { static_analysis, dynamic };  ///< "analysis": "static" | "dynamic"
enum class LinearSolverType { klu, umfpack };      ///< "linear_solver" (measured: KLU, giraffe/README.md)

/// JSON: solver.newmark.{beta, gamma, rho_inf}. With rho_inf set, generalized-alpha
/// (Chung & Hulbert 1993, in the Arnold & Bruls 2007 form); beta and gamma are then derived.
struct NewmarkDef {
  double beta = 0.25;
  double gamma = 0.5;
  std::optional<double> rho_inf; ///< spectral radius at infinite frequency, in [0, 1]
};

/// JSON solver.newton.reuse_factorization: false (full Newton: a fresh tangent every iteration),
/// true (modified Newton, see NewtonDef), or "auto" (the default): modified Newton in dynamics,
/// where the Newmark matrix is dominated by M / (beta h^2) and barely changes from step to step
/// (measured, one thread: 6.1 0.95 -> 0.47 s CPU, 13_damping_calibration 0.31 -> 0.23 s, the
/// sieve screen ~10x in the rod solve), with a failing modified solve redone at once with full
/// Newton before the step is cut; full Newton in statics, whose load increments change the
/// tangent far more (the 45-degree bend: 61 -> 128 iterations and 17 cut-backs when reused).
enum class ReuseFactorization { never, always, automatic };

/// JSON: solver.newton.{..}. Convergence (FORMULATION.md §10): relative force AND moment residual
/// norms, AND relative displacement AND rotation increment norms. The force reference is the
/// largest of the internal, inertial, external and coupling force norms (moments alike), floored
/// by the other one divided (multiplied) by the model size and by 1e-3 of the largest reference of
/// the run so far (increments alike: 1e-3 of the largest step increment). A residual norm stuck at its round-off
/// floor (EA / load ~ 1e7) passes instead on the energy norm: |dq.R| <= tol^2 |dq_1.R_0|.
struct NewtonDef {
  double force_tolerance = 1e-8;     ///< |R_u| / max(ref_F, reference_force_min)
  double moment_tolerance = 1e-8;    ///< |R_alpha| / max(ref_M, reference_moment_min)
  double increment_tolerance = 1e-8; ///< |du| / |Du| and |dalpha| / |Dalpha|
  int max_iterations = 20;
  double reference_force_min = 1e-9;  ///< [N]  floor of the force reference
  double reference_moment_min = 1e-12; ///< [N m] floor of the moment reference
  /// Modified Newton: keep solving with the last LU factorisation (also across steps of equal dt,
  /// equal to round-off) while |dq.R| falls at least 25x per iteration (a linear rate of 0.2 or
  /// better); a slower iteration makes the next one form and factorise the tangent, and so does
  /// the start of a step once the old tangent has cost about 10 iterations more, summed over the
  /// steps since, than the step right after its factorisation (solver.cpp). The acceptance tests
  /// are those of full Newton. See ReuseFactorization for the choice.
  ReuseFactorization reuse_factorization = ReuseFactorization::automatic;
};

/// JSON: solver.{analysis, increments, min_dt, max_rotation_increment, linear_solver, newmark, newton}.
/// zero: a zero increment (the textbook Newmark start); extrapolated: u + h v + h^2 a / 2, whose
/// initial out-of-balance is O(h^3) where inertia dominates but which stretches a rotating rod's
/// chords (its translations are linear) and meets the axial stiffness EA / l where it does not;
/// automatic: extrapolated while h is below three transit times of the axial wave over the
/// shortest node spacing, 3 l sqrt(rho / E) (6.1: 2.45 -> 2 iterations per step at 2 transits,
/// 6.1 damped 3 -> 2, 6.2 9.2 -> 6.1 per solve; a nylon rod at 3.5 transits 2 -> 4; the steel
/// sieve screen at 400: cut-backs); above that, the free translations start at the translation
/// every prescribed translation of the solve shares, per axis (Model::Impl::translate_with_supports).
enum class Predictor { automatic, zero, extrapolated };
/// Predictor::automatic extrapolates while the step is below this many axial transit times over
/// a node spacing (measured: a steel rod at 2 transits saves 0.45 iterations per step, a nylon
/// rod at 3.5 transits costs 2).
inline constexpr double kExtrapolationTransits = 3.0;
/// Whether Predictor::automatic takes the Taylor start at the step h, given the model's axial
/// transit time over its shortest node spacing (the stepper and the stability report ask here).
inline bool automatic_predictor_extrapolates(double h, double axial_transit_time) {
  return h < kExtrapolationTransits * axial_transit_time;
}

struct SolverDef {
  Analysis analysis = Analysis::dynamic;
  int increments = 1;            ///< static: number of load increments
  NewmarkDef newmark;
  NewtonDef newton;
  double min_dt = 0.0;           ///< [s] smallest cut-back step; 0 -> dt / 1024
  double max_rotation_increment = 2.0; ///< |Delta alpha| per step above which the step is cut (FORMULATION.md §7)
  /// Newton's starting point in dynamics (JSON "predictor": "auto" | "zero" | "extrapolated").
  Predictor predictor = Predictor::automatic;
  LinearSolverType linear_solver = LinearSolverType::klu;
};

/// The whole rod model. JSON: top level of a case.
struct ModelDef {
  std::vector<MaterialDef> materials;
  std::vector<RodDef> rods;
  std::vector<WeldDef> joints;
  std::vector<LoadDef> loads;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero(); ///< "gravity" [m/s^2], load rhoA g per length
  RodRodContactDef rod_rod;  ///< "contact.rod_rod"
  SolverDef solver;          ///< "solver"
};

}  // namespace giraffe
