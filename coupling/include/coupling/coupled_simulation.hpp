#pragma once
// The coupled DEM-FEM step of Sect. 5 with giraffe as the host (Fig. 6).
//
// One host step [t0, t1] (the FEM step; with fem_substeps > 1 the DEM step):
//   1. DEM substeps but the last (dem_substeps > 1, Remark 3) advance the grains with the
//      reactions f_str, m_str of the previous step extrapolated linearly in time from the two
//      previous FEM steps (held where a contact has just started, zero where the extrapolation
//      would reverse them);
//   2. psy's last (sub)step begins (psy::World::begin_step: opening kick and drift with the
//      loads of the previous step), so the grains' end positions x(t1) are known before its
//      loads are (the paper: "evaluated as a particle dynamics problem at the beginning of every
//      time step ... function of the reactions supplied by the FEM model" at that point);
//   3. per independent rod group (giraffe/partition.hpp), the grain-rod candidates come from
//      psy's cell grid; a group with no candidate whose rods are all at rest
//      (Model::rod_at_rest) is not solved; the others are solved by giraffe with the grains as prescribed points moving
//      linearly from x(t0) to x(t1) ("displacement-controlled"), fem_substeps Model::step calls
//      of (t1 - t0) / fem_substeps;
//   4. the opposite of the converged contact reactions on the rods, i.e. the pair forces on the
//      grains (Eq. 28) and the friction moments, become f_str, m_str; psy finishes the last
//      (sub)step with them (World::finish_step), so its closing half-kick uses the reaction at
//      x(t1) (a consistent velocity-Verlet step).
// Grain-grain, grain-wall (psy), rod-rod (giraffe) and grain-rod contacts are all active.
#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "coupling/broad_phase.hpp"
#include "coupling/contact_watch.hpp"
#include "coupling/coupling_def.hpp"
#include "coupling/grain_rod_contact.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/rod_elements.hpp"
#include "coupling/step_control.hpp"
#include "giraffe/model.hpp"
#include "io/run_loop.hpp"
#include "psy/world.hpp"

namespace coupling {

// Energies of the whole system [J] (case-format.md /energy/*, see energy_series()).
struct SystemEnergy {
  double grain_kinetic = 0.0;       // translational + rotational, psy
  double rod_kinetic = 0.0;         // giraffe
  double rod_strain = 0.0;          // giraffe
  double grain_contact = 0.0;       // Hertz grain-grain and grain-wall springs, psy
  double rod_contact = 0.0;         // rod-rod penalty, giraffe
  double grain_rod_contact = 0.0;   // 1/2 eps_n g^2, Eq. (24)
  double rod_dissipated = 0.0;      // Rayleigh and rod-rod damping, giraffe
  double grain_rod_dissipated = 0.0;  // c_n (v.n)^2 (Eq. 34) and friction, time-integrated
  double grain_drag_dissipated = 0.0; // fluid drag of Eq. (4), time-integrated here
  double grain_dissipated = 0.0;    // grain-grain and grain-wall damping and friction, psy
  double rod_external_work = 0.0;   // loads, rod gravity, prescribed support motions, giraffe
  double grain_gravity_work = 0.0;  // m g . (x - x0) summed over grains
  double grain_wall_work = 0.0;     // work of moving walls on the grains, psy
  double grain_applied_work = 0.0;  // work of the forces applied by the user (psy::World::set_applied_forces)
  double grain_rod_work_on_grains = 0.0;  // work of f_str (trapezoidal) and m_str on the grains
  double grain_rod_work_on_rods = 0.0;    // work of the grain-rod forces on the rods, giraffe

  double kinetic() const { return grain_kinetic + rod_kinetic; }
  double contact() const { return grain_contact + rod_contact + grain_rod_contact; }
  double dissipated() const {
    return rod_dissipated + grain_rod_dissipated + grain_drag_dissipated + grain_dissipated;
  }
  double external_work() const {
    return rod_external_work + grain_gravity_work + grain_wall_work + grain_applied_work;
  }
  // Conserved up to time-integration error.
  double total() const { return kinetic() + rod_strain + contact() + dissipated() - external_work(); }
};

// The result file's /energy/* series of `e` (simulation_output.cpp): name and value.
std::array<std::pair<const char*, double>, 18> energy_series(const SystemEnergy& e);

// Counters and wall-clock costs for benchmarks and tests (recorded as /stats/* series, see
// simulation_output.cpp). Seconds are wall time, summed from the start of the run.
struct CouplingStats {
  long group_solves = 0;     // Model::step calls (group-steps solved, catch-up steps included)
  long group_skips = 0;      // group-steps skipped (at rest, no grain nearby)
  long newton_iterations = 0;
  long factorizations = 0;   // numeric LU factorisations of the rod Newton matrices
  long rigid_steps = 0;      // rigid parts moved to their prescribed state (RodModel::rigid: no FEM solve)
  long candidate_pairs = 0;  // summed over steps
  long active_contacts = 0;  // grain-rod pairs in contact at the end of a step, summed
  long missed_contact_risk = 0;  // steps in which a node outran the search margin towards an unlisted grain
  long pass_through = 0;         // grains whose centre crossed a touching rod's axis (contact_watch.hpp)
  long deep_first_contact = 0;   // grain-rod pairs first seen deeper than the smaller radius
  long components_solved = 0;    // independent rod components solved inside the group solves
  long components_skipped = 0;   // components at rest and untouched (not solved)
  long cuts = 0;                 // step halvings in giraffe
  long full_newton_retries = 0;  // ReuseFactorization::automatic: failed modified solves redone with full Newton
  double first_contact_time = 0.0;  // [s] end of the first step with a grain-rod contact
  double step_seconds = 0.0;         // whole host steps (advance)
  double step_cpu_seconds = 0.0;     // their process CPU time (all threads, spin-waits included)
  double dem_seconds = 0.0;          // psy steps
  double broad_phase_seconds = 0.0;  // grain binning and grain-rod candidate queries
  double rod_seconds = 0.0;          // Model::step calls
  double rod_assembly_seconds = 0.0; // of which assembly (residual, tangent, coupling hook)
  double rod_linear_seconds = 0.0;   // of which LU factorisations and solves
};

// Loads on the grains from the rods, one per grain: f_str, m_str of Eq. (2-3).
struct GrainLoads {
  std::vector<Eigen::Vector3d> force, moment;
  void assign_zero(std::size_t grains);
  void set_zero();
};

class CoupledSimulation final : public io::Simulation {
 public:
  // Builds psy's world and giraffe's models of a resolved case. Throws std::runtime_error on a
  // definition the solvers reject. quiet: no warnings on stderr.
  explicit CoupledSimulation(const ResolvedCase& setup, bool quiet = true);
  ~CoupledSimulation() override;

  void advance() override;
  double time() const override { return time_; }
  long steps() const override { return steps_; }
  // The step size: /time/dt, or with /time/tolerance the last step taken (dt_ before the first)
  double dt() const override { return control_ && steps_ > 0 ? last_h_ : dt_; }
  void land_on(double t) override { stop_ = t; }
  void describe_output(io::ResultFile& file) const override;
  void write_frame(io::ResultFile& file) const override;
  std::string cost_summary() const override;
  io::ThreadChoice threads_that_pay(int available) const override;
  std::vector<psy::StepLimit> step_limits() const override { return limits_; }
  std::optional<io::EnergyLedger> energy_ledger(bool lower_bound) const override;  // none in statics
  // Restart checkpoint (checkpoint.cpp): psy's world, every rod group's model and last travel,
  // the exchanged reactions with the two FEM steps the substep extrapolation reads, the
  // grain-side ledger, the warnings given, the counters and the clock.
  void save_state(psy::StateArchive& out) override;
  void restore_state(const psy::StateArchive& in) override;

  // grain_contact false: grain_contact left at 0 (the costly sum over psy's pairs).
  // step_sums: the grains' kinetic and potential energy from psy's step sums when they are of
  // the state now (the same up to the order of their additions; the energy guard's).
  SystemEnergy energy(bool grain_contact = true, bool step_sums = false) const;
  const CouplingStats& stats() const { return stats_; }
  const psy::World* world() const { return world_.get(); }
  // The step controller of /time/tolerance (null: fixed steps).
  const StepControl* step_control() const { return control_ ? &*control_ : nullptr; }
  // Steps of the finer solver per host step (Remark 3): dem_substeps or fem_substeps as resolved.
  int substeps() const { return std::max(dem_substeps_, fem_substeps_); }
  // The steps of the two solvers now: the host step split by its substeps [s].
  double dem_dt() const { return dt() / dem_substeps_; }
  double fem_dt() const { return dt() / fem_substeps_; }
  int group_count() const { return static_cast<int>(groups_.size()); }
  const giraffe::Model& group_model(int g) const { return *groups_[static_cast<std::size_t>(g)].model; }
  // Rod nodes in the case's numbering (rods in order, each rod's nodes from its start).
  int rod_node_count() const { return static_cast<int>(node_map_.size()); }
  Eigen::Vector3d rod_position(int node) const;
  Eigen::Vector3d rod_velocity(int node) const;
  Eigen::Vector3d rod_rotation(int node) const;  // rotation vector from the reference triad [rad]
  // Reactions at every support, rods in order (case-format.md /supports/reaction).
  std::vector<Eigen::Matrix<double, 6, 1>> support_reactions() const;
  // f_str, m_str currently applied to the grains.
  const GrainLoads& grain_rod_loads() const { return current_; }
  // Forces of the user on the grains, one per grain in id order [N], acting from now on and
  // held until replaced (psy::World::set_applied_forces; their work is booked as external).
  // Between steps only; std::logic_error for a case without grains.
  void set_applied_forces(std::span<const Eigen::Vector3d> forces);
  std::vector<Eigen::Vector3d> applied_forces() const;  // as set, id order; empty: none
  // The case as read (case_reader.hpp) and resolved for the run.
  const CaseDef& definition() const { return def_; }

 private:
  struct Group {
    std::vector<int> rods;                 // case rod indices
    std::unique_ptr<giraffe::Model> model;
    std::vector<CandidatePair> pairs;      // this step's candidates (sites: model nodes or elements)
    std::vector<double> radius;            // contact radius per model node
    RodElements elements;                  // the model's elements (geometry "surface")
    std::vector<Eigen::Vector3d> site_centre;  // the broad phase's spheres: nodes or element balls [m]
    std::vector<double> site_radius;           // their radii, the section radius included [m]
    std::vector<Eigen::Vector3d> scratch;  // node positions / angular velocities
    bool time_invariant = true;            // no loads, no prescribed motions: may lag the host
    double last_travel = -1.0;             // largest node travel of the last host step [m]; < 0: none yet
    giraffe::StateCopy undo;               // its state before the step under way (adaptive steps)
    double undo_travel = -1.0;             // last_travel then
  };
  struct NodeRef {
    int group = 0, node = 0;
  };

  void build_rods(const giraffe::ModelDef& rods);
  // A DEM substep (all but the last of a host step, taken in take_step) ending theta host
  // steps after t0 (theta in units of the previous host step: the reactions' extrapolation)
  void dem_substep(double theta);
  // The host step [t0, t1] (Fig. 6), time_ and steps_ left to the caller.
  void take_step(double t0, double t1);
  // Error-controlled steps (adaptive_step.cpp): the step from the controller's proposal, redone
  // from the copies of keep_for_undo() while its error is too large.
  void advance_adaptive();
  void start_step_control();
  void keep_for_undo();
  void undo();
  double step_error() const;
  // One psy step in its two halves (World::begin_step, finish_step) ending with the grain-rod
  // loads `loads`; the second books their work and the drag.
  void begin_dem_step();
  void finish_dem_step(const GrainLoads& loads);
  // The exchanged loads a step reads, by name (checkpoint.cpp): all but substep_ (rebuilt).
  std::array<std::pair<std::string, GrainLoads*>, 4> exchanged() {
    return {{{"current", &current_}, {"next", &next_}, {"previous", &previous_}, {"applied", &applied_}}};
  }
  void solve_rods(double t0, double t1, bool with_grains);
  void solve_group(Group& g, double t0, double t1, bool with_grains, double margin);
  // The passes of solve_group: the group's candidate grains (broad phase, then the centreline
  // test on the surface); whether it stays at rest untouched; the RunFailure of a group that
  // did not converge; f_str, m_str of the converged pairs into next_ with the contact findings;
  // the warning of a node that outran the search margin towards an unlisted grain.
  void find_candidates(Group& g, bool with_grains, double margin);
  bool group_rests(const Group& g, double t1) const;
  [[noreturn]] void fail_group(const Group& g, double t1, const giraffe::StepStatus& st) const;
  void collect_reactions(const Group& g, std::span<const GrainRodResponse> responses,
                         std::span<const CurvePoint> points, double t1, bool with_grains);
  void check_search_margin(Group& g, double margin, double t1);
  // A grain within reach of rod node `node` at x (its position after the step) that the step's
  // broad phase did not pair with it (the node outran the search margin).
  bool unlisted_grain_near(const Group& g, int site, const Eigen::Vector3d& centre, double radius);
  // The broad phase's spheres of a group's sites at the node positions x (g.site_centre,
  // g.site_radius): each node's contact sphere, or each element's ball grown by its radius.
  void fill_sites(Group& g, std::span<const Eigen::Vector3d> x) const;
  // Whether the pair's grain at x may be within `slack` of touching the rods at the node
  // positions `nodes` (no law; slack 0: may touch): exact for the node spheres, a lower bound of
  // the distance to an element's centreline for the surface (rod_centreline.hpp).
  bool touches(const Group& g, const CandidatePair& c, std::span<const Eigen::Vector3d> nodes,
               const Eigen::Vector3d& x, double slack = 0.0) const;
  void count_rod_step(const giraffe::StepStatus& st);  // adds a Model::step result to stats_
  void note_contacts(const ContactFindings& found, double t);  // stats_ and one warning each
  double drag_power();  // [W] (velocity_: the grains' velocities now)

  CaseDef def_;
  std::unique_ptr<psy::World> world_;  // null: rods only
  GrainRodLaw law_;
  GrainRodGeometry geometry_ = GrainRodGeometry::surface;
  double dt_ = 0.0;
  int dem_substeps_ = 1, fem_substeps_ = 1;
  double time_ = 0.0;
  long steps_ = 0;

  std::vector<Group> groups_;
  std::vector<NodeRef> node_map_;          // case node -> (group, model node)
  std::vector<std::vector<int>> elements_; // case elements (output)
  std::vector<int> support_offset_;        // first /supports row of each case rod
  int support_count_ = 0;

  GrainRodBroadPhase broad_;
  // Per grain in id order (psy::World::snapshot_field): radius [m] and 1/m [1/kg], constant
  std::vector<double> grain_radius_, grain_inv_mass_;
  // Grain positions at the host step's start and end, at its middle (binning), and before and
  // after the drift of the psy step under way [m]
  std::vector<Eigen::Vector3d> x_start_, x_end_, x_mid_, x_before_, x_after_;
  std::vector<Eigen::Vector3d> omega_;     // grain angular velocities omega_{n+1/2} of the psy step under way [rad/s]
  std::vector<Eigen::Vector3d> rotation_;  // grain rotations over the psy step under way [rad]
  std::vector<Eigen::Vector3d> velocity_;  // drag_power's: grain velocities [m/s]
  double drag_power_before_ = 0.0;         // drag power at the psy step's start [W]
  GrainLoads current_;   // f_str, m_str of the last host step: the reaction at x(t0)
  GrainLoads next_;      // this host step's, from the rod solve: the reaction at x(t1)
  GrainLoads previous_;  // one host step before current_ (dem_substeps' extrapolation)
  GrainLoads substep_;   // extrapolated to a DEM substep's end
  GrainLoads applied_;   // those psy ended its last step with (trapezoidal work)
  double grain_radius_max_ = 0.0, node_radius_max_ = 0.0;
  double half_travel_ = 0.0;  // largest half travel of a grain over the step [m]
  double initial_grain_potential_ = 0.0;
  double work_on_grains_ = 0.0;
  double drag_dissipated_ = 0.0;  // [J]
  bool quiet_ = true;
  bool static_ = false;  // static rod analysis: advance() solves one load increment
  bool warned_margin_ = false;
  bool warned_pass_through_ = false, warned_deep_contact_ = false;
  std::vector<psy::StepLimit> limits_;
  CouplingStats stats_;
  // /time/tolerance (adaptive_step.cpp)
  std::optional<StepControl> control_;
  double stop_ = 0.0;     // the next frame time or the run's end: a step ends at or before it
  double last_h_ = 0.0;   // the last host step kept [s] (0: none)
  double last_step_taken_ = 0.0;  // the step under judgement [s]
  double contact_cap_ = std::numeric_limits<double>::infinity();  // longest step with grain-rod candidates [s]
  bool warned_min_step_ = false;
  psy::StateArchive undo_grains_;  // psy before the step under way
  std::array<GrainLoads, 3> undo_loads_;  // current_, previous_, applied_ then
  double undo_work_ = 0.0, undo_drag_ = 0.0;  // work_on_grains_, drag_dissipated_ then
};

}  // namespace coupling
