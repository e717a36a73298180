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
// The four are the stages of host_stages.hpp, free functions over the plain state below.
#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "coupling/adaptive_steps.hpp"
#include "coupling/coupled_setup.hpp"
#include "coupling/grain_loads.hpp"
#include "coupling/grain_side.hpp"
#include "coupling/host_ledger.hpp"
#include "coupling/host_stages.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/rod_side.hpp"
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

class CoupledSimulation final : public io::Simulation {
 public:
  // Builds psy's world and giraffe's models of a resolved case. Throws std::runtime_error on a
  // definition the solvers reject. quiet: no warnings on stderr.
  explicit CoupledSimulation(const ResolvedCase& resolved, bool quiet = true);
  ~CoupledSimulation() override;

  void advance() override;
  double time() const override { return ledger_.time; }
  long steps() const override { return ledger_.steps; }
  // The step size: /time/dt, or with /time/tolerance the last step taken (/time/dt before the first)
  double dt() const override { return adaptive_.control && ledger_.steps > 0 ? adaptive_.last_h : setup_.dt; }
  void land_on(double t) override { adaptive_.stop = t; }
  void describe_output(io::ResultFile& file) const override;
  void write_frame(io::ResultFile& file) const override;
  std::string cost_summary() const override;
  io::ThreadChoice threads_that_pay(int available) const override;
  std::vector<psy::StepLimit> step_limits() const override { return setup_.limits; }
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
  const CouplingStats& stats() const { return ledger_.stats; }
  const psy::World* world() const { return grains_.world.get(); }
  // The step controller of /time/tolerance (null: fixed steps).
  const StepControl* step_control() const { return adaptive_.control ? &*adaptive_.control : nullptr; }
  // Steps of the finer solver per host step (Remark 3): dem_substeps or fem_substeps as resolved.
  int substeps() const { return std::max(setup_.dem_substeps, setup_.fem_substeps); }
  // The steps of the two solvers now: the host step split by its substeps [s].
  double dem_dt() const { return dt() / setup_.dem_substeps; }
  double fem_dt() const { return dt() / setup_.fem_substeps; }
  int group_count() const { return static_cast<int>(rods_.groups.size()); }
  const giraffe::Model& group_model(int g) const { return *rods_.groups[static_cast<std::size_t>(g)].model; }
  // Rod nodes in the case's numbering (rods in order, each rod's nodes from its start).
  int rod_node_count() const { return static_cast<int>(rods_.numbering.nodes.size()); }
  Eigen::Vector3d rod_position(int node) const;
  Eigen::Vector3d rod_velocity(int node) const;
  Eigen::Vector3d rod_rotation(int node) const;  // rotation vector from the reference triad [rad]
  // Reactions at every support, rods in order (case-format.md /supports/reaction).
  std::vector<Eigen::Matrix<double, 6, 1>> support_reactions() const;
  // f_str, m_str currently applied to the grains.
  const GrainLoads& grain_rod_loads() const { return reactions_.at_step_start; }
  // Forces of the user on the grains, one per grain in id order [N], acting from now on and
  // held until replaced (psy::World::set_applied_forces; their work is booked as external).
  // Between steps only; std::logic_error for a case without grains.
  void set_applied_forces(std::span<const Eigen::Vector3d> forces);
  std::vector<Eigen::Vector3d> applied_forces() const;  // as set, id order; empty: none
  // The case as read (case_reader.hpp) and resolved for the run.
  const CaseDef& definition() const { return setup_.def; }

 private:
  // The stage `s` of the host step `step` (host_stages.hpp), where the case has its solver.
  void run_stage(HostStage s, const HostStep& step);
  // The host step [t0, t1] (Fig. 6), the clock left to the caller.
  void take_step(double t0, double t1);
  // A static rod analysis: one load increment per step, the load factor as the time.
  void advance_static();
  // Error-controlled steps (adaptive_step.cpp): the step from the controller's proposal, redone
  // from the copies of adaptive_.undo while its error is too large.
  void advance_adaptive();
  void start_step_control();

  CoupledSetup setup_;
  GrainSide grains_;             // no world: rods only
  RodSide rods_;                 // no groups: grains only
  GrainRodReactions reactions_;  // one per grain each (none without grains)
  HostLedger ledger_;
  AdaptiveSteps adaptive_;       // /time/tolerance (adaptive_step.cpp)
};

}  // namespace coupling
