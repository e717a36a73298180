#include "coupling/coupled_simulation.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "coupling/stability_report.hpp"
#include "coupling/thread_choice.hpp"
#include "io/errors.hpp"
#include "scoped_seconds.hpp"

namespace coupling {

CoupledSimulation::CoupledSimulation(const ResolvedCase& resolved, bool quiet) {
  const CaseDef& def = resolved.def;
  setup_.def = def;
  setup_.law = resolved.law;
  setup_.geometry = def.grain_rod ? def.grain_rod->geometry : GrainRodGeometry::surface;
  setup_.dt = resolved.dt;
  setup_.dem_substeps = def.stepping.dem_substeps;
  setup_.fem_substeps = def.stepping.fem_substeps;
  setup_.quiet = quiet;
  if (resolved.grains) {
    grains_ = build_grain_side(*resolved.grains, quiet);
    for (GrainLoads* l : {&reactions_.at_step_start, &reactions_.at_step_end, &reactions_.at_previous_step_start,
                          &reactions_.at_substep_end, &reactions_.last_applied})
      l->assign_zero(grains_.radius.size());
  }
  if (def.has_rods && !def.rods.rods.empty()) rods_ = build_rod_side(def.rods, setup_.geometry);
  setup_.static_rods = def.rods.solver.analysis == giraffe::Analysis::static_analysis && !rods_.groups.empty();
  if (setup_.static_rods && !grains_.radius.empty())
    throw std::runtime_error("a static rod analysis cannot hold grains: use \"analysis\": \"dynamic\"");
  HostSteps host{.dt = setup_.dt, .world = grains_.world.get(), .rod_groups = group_count(),
                 .rod_transit = std::numeric_limits<double>::infinity()};
  for (const RodGroup& g : rods_.groups) host.rod_transit = std::min(host.rod_transit, g.model->axial_transit_time());
  setup_.limits = coupled_step_limits(resolved, host);  // judges dt, the largest step the controller takes
  if (def.stepping.tolerance > 0.0 && !setup_.static_rods) start_step_control();
}

CoupledSimulation::~CoupledSimulation() = default;

void CoupledSimulation::set_applied_forces(std::span<const Eigen::Vector3d> forces) {
  if (!grains_.world) throw std::logic_error("coupling::CoupledSimulation::set_applied_forces: the case has no grains");
  grains_.world->set_applied_forces(forces);
}

std::vector<Eigen::Vector3d> CoupledSimulation::applied_forces() const {
  return grains_.world ? grains_.world->applied_forces() : std::vector<Eigen::Vector3d>{};
}

void CoupledSimulation::advance() {
  const ScopedSeconds timer(ledger_.stats.step_seconds);
  const ScopedCpuSeconds cpu_timer(ledger_.stats.step_cpu_seconds);
  if (setup_.static_rods) {
    advance_static();
    return;
  }
  if (adaptive_.control) {
    advance_adaptive();
    return;
  }
  const double t1 = static_cast<double>(ledger_.steps + 1) * setup_.dt;
  take_step(ledger_.time, t1);
  ++ledger_.steps;
  ledger_.time = t1;
}

void CoupledSimulation::advance_static() {
  // Static rods (no grains): one load increment per step, so every increment is a frame; the
  // load factor stands in for the time.
  const int increments = setup_.def.rods.solver.increments;
  const long next = ledger_.steps + 1;
  const double factor = next >= increments ? 1.0 : static_cast<double>(next) / increments;
  for (RodGroup& g : rods_.groups) {
    const ScopedSeconds rod_timer(ledger_.stats.rod_seconds);
    const giraffe::StepStatus st = g.model->solve_static_to(factor, nullptr);
    count_rod_step(st, setup_.quiet, ledger_.stats);
    if (!st.converged) throw io::RunFailure("static solution did not converge: " + st.message);
  }
  ++ledger_.steps;
  ledger_.time = factor;
}

void CoupledSimulation::take_step(double t0, double t1) {
  const HostStep step{.t0 = t0, .t1 = t1, .number = ledger_.steps + 1, .with_grains = !grains_.radius.empty(),
                      .adaptive = adaptive_.control.has_value(), .previous_h = adaptive_.last_h};
  for (HostStage s : host_step_stages) run_stage(s, step);
}

void CoupledSimulation::run_stage(HostStage s, const HostStep& step) {
  const bool grains = grains_.world != nullptr, rods = !rods_.groups.empty();
  switch (s) {
    case HostStage::dem_substeps:
      if (grains) take_dem_substeps(step, setup_, grains_, reactions_, ledger_.stats);
      break;
    case HostStage::grain_drift:
      if (grains) drift_grains(setup_, grains_, ledger_.stats);
      break;
    case HostStage::rod_solve:
      if (rods) solve_rods(step, setup_, grains_, rods_, reactions_.at_step_end, ledger_.stats, ledger_.warned);
      break;
    case HostStage::grain_closing:
      if (grains) close_grain_step(step, setup_, grains_, reactions_, ledger_.stats);
      break;
  }
}

io::ThreadChoice CoupledSimulation::threads_that_pay(int available) const {
  return coupling::threads_that_pay(available, grains_.radius.size(), setup_.def.rods);
}

std::string CoupledSimulation::cost_summary() const {
  if (rods_.groups.empty()) return {};
  const CouplingStats& c = ledger_.stats;
  const long steps = ledger_.steps;
  std::ostringstream o;
  o << "rods: " << c.group_solves << " group solves, " << c.group_skips << " group steps skipped at rest, "
    << c.newton_iterations << " Newton iterations";
  if (c.group_solves > 0) o << " (" << static_cast<double>(c.newton_iterations) / static_cast<double>(c.group_solves) << " per solve)";
  if (c.components_solved + c.components_skipped > 0)
    o << ", " << c.components_solved << " independent components solved, " << c.components_skipped << " skipped";
  o << ", " << c.factorizations << " LU factorisations, " << c.cuts << " step cuts";
  if (c.rigid_steps > 0) o << ", " << c.rigid_steps << " rigid-part steps (prescribed, no FEM solve)";
  if (c.full_newton_retries > 0) o << ", " << c.full_newton_retries << " modified-Newton solves redone with full Newton";
  if (c.active_contacts > 0) o << "; first grain-rod contact at t = " << c.first_contact_time << " s";
  if (adaptive_.control) o << "; " << adaptive_.control->summary();
  if (grains_.world) o << "; psy " << grains_.world->neighbor_summary() << "; " << grains_.world->sleep_summary();
  if (grains_.world && steps > 0)
    o << "; grain-rod: " << static_cast<double>(c.candidate_pairs) / static_cast<double>(steps) << " candidate pairs and "
      << static_cast<double>(c.active_contacts) / static_cast<double>(steps) << " contacts per step";
  return o.str();
}

SystemEnergy CoupledSimulation::energy(bool grain_contact, bool step_sums) const {
  SystemEnergy e;
  if (const psy::World* world = grains_.world.get()) {
    const std::optional<psy::World::StepSums> sums = step_sums ? world->step_sums() : std::nullopt;
    e.grain_kinetic = sums ? sums->kinetic : world->kinetic_energy();
    e.grain_contact = grain_contact ? world->contact_energy() : 0.0;
    e.grain_gravity_work = grains_.books.initial_potential - (sums ? sums->potential : world->potential_energy());
    e.grain_rod_work_on_grains = grains_.books.work_of_rods;
    e.grain_drag_dissipated = grains_.books.drag_dissipated;
    e.grain_dissipated = world->dissipated_energy();
    e.grain_wall_work = world->wall_work();
    e.grain_applied_work = world->applied_work();
  }
  // Each rod-group energy and the system energy it adds to (the grain-rod ones are giraffe's
  // ExternalContribution books).
  using giraffe::Energies;
  static constexpr std::pair<double SystemEnergy::*, double Energies::*> kFromRods[] = {
      {&SystemEnergy::rod_kinetic, &Energies::kinetic}, {&SystemEnergy::rod_strain, &Energies::strain},
      {&SystemEnergy::rod_contact, &Energies::contact}, {&SystemEnergy::rod_dissipated, &Energies::dissipated},
      {&SystemEnergy::rod_external_work, &Energies::external_work},
      {&SystemEnergy::grain_rod_contact, &Energies::external_contribution_potential},
      {&SystemEnergy::grain_rod_dissipated, &Energies::external_contribution_dissipated},
      {&SystemEnergy::grain_rod_work_on_rods, &Energies::external_contribution_work}};
  for (const RodGroup& g : rods_.groups) {
    const Energies r = g.model->energies();
    for (const auto& [to, from] : kFromRods) e.*to += r.*from;
  }
  return e;
}

Eigen::Vector3d CoupledSimulation::rod_position(int node) const {
  const RodNumbering::NodeRef& n = rods_.numbering.nodes.at(static_cast<std::size_t>(node));
  return rods_.groups[static_cast<std::size_t>(n.group)].model->position(n.node);
}

Eigen::Vector3d CoupledSimulation::rod_velocity(int node) const {
  const RodNumbering::NodeRef& n = rods_.numbering.nodes.at(static_cast<std::size_t>(node));
  return rods_.groups[static_cast<std::size_t>(n.group)].model->velocity(n.node);
}

Eigen::Vector3d CoupledSimulation::rod_rotation(int node) const {
  const RodNumbering::NodeRef& n = rods_.numbering.nodes.at(static_cast<std::size_t>(node));
  return rods_.groups[static_cast<std::size_t>(n.group)].model->rotation(n.node);
}

std::vector<Eigen::Matrix<double, 6, 1>> CoupledSimulation::support_reactions() const {
  const RodNumbering& num = rods_.numbering;
  std::vector<Eigen::Matrix<double, 6, 1>> out(static_cast<std::size_t>(num.support_count),
                                               Eigen::Matrix<double, 6, 1>::Zero());
  for (const RodGroup& g : rods_.groups) {
    std::vector<int> used(g.rods.size(), 0);
    for (const giraffe::SupportReaction& r : g.model->reactions()) {
      const auto local = static_cast<std::size_t>(r.rod);
      const int row = num.support_offset[static_cast<std::size_t>(g.rods[local])] + used[local]++;
      if (row < num.support_count) out[static_cast<std::size_t>(row)] = r.values;
    }
  }
  return out;
}

}  // namespace coupling
