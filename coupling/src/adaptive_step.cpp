// Error-controlled host steps of CoupledSimulation (/time/tolerance; step_control.hpp for the
// estimate and the controller, cases/README.md "Error-controlled steps").
//
// A rejected step returns everything it changed to its start: each rod group's committed state
// (giraffe::StateCopy: an in-memory copy, the solver caches stay warm; Model::save_state would
// drop them), psy's whole state (World::save_state into memory: the same arrays a checkpoint
// holds, so that the redone step starts from the same bits), the exchanged reactions and the
// grain-side work and drag. The copies are taken before every step, since the error is known
// only after the rod solve, inside psy's last (sub)step. The cost counters (CouplingStats) keep
// the work of rejected steps: it was done.
#include <algorithm>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "coupling/coupled_simulation.hpp"

namespace coupling {

namespace {

// Share of the grain-rod penalty spring's stability limit (stability_report.cpp) that caps a
// step with grain-rod candidates: the rods' and the grains' errors see a first contact only at
// the step's end, where a long step has already driven the grain deep (measured on
// cases/15_grain_on_steel_rod at /time/dt 1e-4 s: kept at 5.2 x the limit, the contact gained
// 0.26 J on 0.066 J). The shipped cases run at 0.07 (6.1) to 0.52 (15) of the limit.
constexpr double kContactCapShare = 0.5;

// The diagonal of the rods' reference bounding box [m] (the displacement scale of the error).
double model_size(const giraffe::ModelDef& rods) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const giraffe::RodDef& r : rods.rods)
    for (const Eigen::Vector3d& x : r.nodes) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  return (hi - lo).norm();
}

// Copies of the state the step under way changes (rod groups: RodGroup::undo).
void keep_for_undo(const GrainSide& grains, const GrainRodReactions& reactions, RodSide& rods, StepUndo& undo) {
  for (RodGroup& g : rods.groups) {
    g.model->keep_state(g.undo);
    g.undo_travel = g.last_travel;
  }
  if (!grains.world) return;
  grains.world->save_state(undo.world);
  undo.reactions = reactions;
  undo.books = grains.books;
}

// The state back to those copies.
void return_to(const StepUndo& undo, RodSide& rods, GrainSide& grains, GrainRodReactions& reactions) {
  for (RodGroup& g : rods.groups) {
    g.model->return_to(g.undo);
    g.last_travel = g.undo_travel;
  }
  if (!grains.world) return;
  grains.world->restore_state(undo.world);
  reactions = undo.reactions;
  grains.books = undo.books;
}

// The error of the step of length h just taken, over the rods and the grains.
double step_error(const StepControl& control, const RodSide& rods, const GrainSide& grains,
                  const GrainRodReactions& reactions, double h) {
  double err = 0.0;
  for (const RodGroup& g : rods.groups) err = std::max(err, control.error(g.model->step_error(g.undo)));
  if (!grains.world) return err;
  // The grains' side of the exchange: psy integrates f_str as held over the step and takes the
  // new one only at its end, so a grain's position is off by about h^2 |f_str,n+1 - f_str,n| / (6 m)
  // (the central-difference analogue of Zienkiewicz-Xie, beta = 0). Without it a first grain-rod
  // contact whose rod error was small (the rod feels only the end penetration) was kept at
  // 5 times the penalty spring's stability step (cases/15_grain_on_steel_rod at dt 1e-4 s).
  const GrainLoads& now = reactions.at_step_start;
  const GrainLoads& before = reactions.at_previous_step_start;
  for (std::size_t i = 0; i < grains.inv_mass.size(); ++i) {
    const double jump = (now.force[i] - before.force[i]).norm();
    if (jump > 0.0) err = std::max(err, control.error({.displacement = 0.0, .rotation = 0.0,
                                                        .surface = h * h * jump * grains.inv_mass[i] / 6.0}));
  }
  return err;
}

}  // namespace

void CoupledSimulation::start_step_control() {
  if (rods_.groups.empty())
    throw std::invalid_argument("/time/tolerance: the step error is the rods' (Zienkiewicz-Xie): a case without rods has none");
  const CaseDef& def = setup_.def;
  const double dt = setup_.dt;
  const double h_min = def.rods.solver.min_dt > 0.0 ? def.rods.solver.min_dt : dt / 1024.0;
  adaptive_.control.emplace(def.stepping.tolerance, model_size(def.rods), dt, h_min,
                            grains_.world ? grains_.world->dt() : 0.0);
  adaptive_.stop = std::numeric_limits<double>::infinity();
  if (!setup_.quiet) std::cerr << "coupling: " << adaptive_.control->describe() << "\n";
  for (const psy::StepLimit& l : setup_.limits)
    if (l.key == "grain_rod_spring") adaptive_.contact_cap = kContactCapShare * l.limit;
  if (adaptive_.contact_cap < dt && !setup_.quiet)
    std::cerr << "coupling: time.tolerance: steps with grain-rod candidates at most " << adaptive_.contact_cap
              << " s, half the grain-rod penalty spring's stability limit (the error of a first contact "
              << "is seen only at the step's end)\n";
}

void CoupledSimulation::advance_adaptive() {
  StepControl& control = *adaptive_.control;
  const double t0 = ledger_.time;
  for (;;) {
    const double t1 = control.next_end(t0, grains_.world ? grains_.world->steps() : 0, adaptive_.stop);
    keep_for_undo(grains_, reactions_, rods_, adaptive_.undo);
    take_step(t0, t1);
    adaptive_.last_step_taken = t1 - t0;
    bool near = false;
    for (const RodGroup& g : rods_.groups) near = near || !g.pairs.empty();
    if (near && t1 - t0 > adaptive_.contact_cap * (1.0 + 1e-9)) {
      return_to(adaptive_.undo, rods_, grains_, reactions_);
      control.redo_at(adaptive_.contact_cap);
      continue;
    }
    const double err = step_error(control, rods_, grains_, reactions_, adaptive_.last_step_taken);
    const StepControl::Verdict v = control.judge(t0, t1, err);
    if (v == StepControl::Verdict::redo) {
      return_to(adaptive_.undo, rods_, grains_, reactions_);
      continue;
    }
    bool& warned = ledger_.warned.min_step;
    if (v == StepControl::Verdict::keep_at_min && !warned && !setup_.quiet)
      std::cerr << "coupling: warning: at t = " << t1 << " s a step of " << t1 - t0 << " s (the smallest, "
                << "/solver/min_dt) was kept with an error of " << err << ", above 2x /time/tolerance\n";
    warned = warned || v == StepControl::Verdict::keep_at_min;
    if (near) control.cap(adaptive_.contact_cap);
    adaptive_.last_h = t1 - t0;
    ++ledger_.steps;
    ledger_.time = t1;
    return;
  }
}

}  // namespace coupling
