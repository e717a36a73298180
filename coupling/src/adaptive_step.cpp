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

}  // namespace

void CoupledSimulation::start_step_control() {
  if (groups_.empty())
    throw std::invalid_argument("/time/tolerance: the step error is the rods' (Zienkiewicz-Xie): a case without rods has none");
  const double h_min = def_.rods.solver.min_dt > 0.0 ? def_.rods.solver.min_dt : dt_ / 1024.0;
  control_.emplace(def_.stepping.tolerance, model_size(def_.rods), dt_, h_min, world_ ? world_->dt() : 0.0);
  stop_ = std::numeric_limits<double>::infinity();
  if (!quiet_) std::cerr << "coupling: " << control_->describe() << "\n";
  for (const psy::StepLimit& l : limits_)
    if (l.key == "grain_rod_spring") contact_cap_ = kContactCapShare * l.limit;
  if (contact_cap_ < dt_ && !quiet_)
    std::cerr << "coupling: time.tolerance: steps with grain-rod candidates at most " << contact_cap_
              << " s, half the grain-rod penalty spring's stability limit (the error of a first contact "
              << "is seen only at the step's end)\n";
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
  if (!world_) return err;
  // The grains' side of the exchange: psy integrates f_str as held over the step and takes the
  // new one only at its end, so a grain's position is off by about h^2 |f_str,n+1 - f_str,n| / (6 m)
  // (the central-difference analogue of Zienkiewicz-Xie, beta = 0). Without it a first grain-rod
  // contact whose rod error was small (the rod feels only the end penetration) was kept at
  // 5 times the penalty spring's stability step (cases/15_grain_on_steel_rod at dt 1e-4 s).
  const double h = last_step_taken_;
  for (std::size_t i = 0; i < grain_inv_mass_.size(); ++i) {
    const double jump = (current_.force[i] - previous_.force[i]).norm();
    if (jump > 0.0) err = std::max(err, control_->error({.displacement = 0.0, .rotation = 0.0,
                                                          .surface = h * h * jump * grain_inv_mass_[i] / 6.0}));
  }
  return err;
}

void CoupledSimulation::advance_adaptive() {
  const double t0 = time_;
  for (;;) {
    const double t1 = control_->next_end(t0, world_ ? world_->steps() : 0, stop_);
    keep_for_undo();
    take_step(t0, t1);
    last_step_taken_ = t1 - t0;
    bool near = false;
    for (const Group& g : groups_) near = near || !g.pairs.empty();
    if (near && t1 - t0 > contact_cap_ * (1.0 + 1e-9)) {
      undo();
      control_->redo_at(contact_cap_);
      continue;
    }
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
    if (near) control_->cap(contact_cap_);
    last_h_ = t1 - t0;
    ++steps_;
    time_ = t1;
    return;
  }
}

}  // namespace coupling
