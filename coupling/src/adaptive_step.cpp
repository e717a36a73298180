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

}  // namespace

void CoupledSimulation::start_step_control() {
  if (groups_.empty())
    throw std::invalid_argument("/time/tolerance: the step error is the rods' (Zienkiewicz-Xie): a case without rods has none");
  const double h_min = def_.rods.solver.min_dt > 0.0 ? def_.rods.solver.min_dt : dt_ / 1024.0;
  control_.emplace(def_.stepping.tolerance, model_size(def_.rods), dt_, h_min, world_ ? world_->dt() : 0.0);
  stop_ = std::numeric_limits<double>::infinity();
  if (!quiet_) std::cerr << "coupling: " << control_->describe() << "\n";
}

void CoupledSimulation::keep_for_undo() {
  for (Group& g : groups_) {
    g.model->keep_state(g.undo);
    g.undo_travel = g.last_travel;
  }
  if (!world_) return;
  world_->save_state(undo_grains_);
  undo_loads_ = {current_, previous_, applied_};
  undo_work_ = work_on_grains_;
  undo_drag_ = drag_dissipated_;
}

void CoupledSimulation::undo() {
  for (Group& g : groups_) {
    g.model->return_to(g.undo);
    g.last_travel = g.undo_travel;
  }
  if (!world_) return;
  world_->restore_state(undo_grains_);
  current_ = undo_loads_[0];
  previous_ = undo_loads_[1];
  applied_ = undo_loads_[2];
  work_on_grains_ = undo_work_;
  drag_dissipated_ = undo_drag_;
}

double CoupledSimulation::step_error() const {
  double err = 0.0;
  for (const Group& g : groups_) err = std::max(err, control_->error(g.model->step_error(g.undo)));
  return err;
}

void CoupledSimulation::advance_adaptive() {
  const double t0 = time_;
  for (;;) {
    const double t1 = control_->next_end(t0, world_ ? world_->steps() : 0, stop_);
    keep_for_undo();
    take_step(t0, t1);
    const double err = step_error();
    const StepControl::Verdict v = control_->judge(t0, t1, err);
    if (v == StepControl::Verdict::redo) {
      undo();
      continue;
    }
    if (v == StepControl::Verdict::keep_at_min && !warned_min_step_ && !quiet_)
      std::cerr << "coupling: warning: at t = " << t1 << " s a step of " << t1 - t0 << " s (the smallest, "
                << "/solver/min_dt) was kept with an error of " << err << ", above 2x /time/tolerance\n";
    warned_min_step_ = warned_min_step_ || v == StepControl::Verdict::keep_at_min;
    last_h_ = t1 - t0;
    ++steps_;
    time_ = t1;
    return;
  }
}

}  // namespace coupling
