#include "io/time_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "io/step_report.hpp"

namespace io {

namespace {

EnergyGuard make_guard(const Simulation& sim, const RunDef& run, const std::vector<psy::StepLimit>& limits) {
  return EnergyGuard(sim.energy_ledger(false) ? run.energy_guard : 0.0, limits);
}

}  // namespace

TimeLoop::TimeLoop(Simulation& sim, const RunDef& run, ResultFile* file, bool quiet,
                   const psy::StateArchive* resume, bool summary)
    : sim_(sim), run_(run), file_(file), limits_(sim.step_limits()), guard_(make_guard(sim, run, limits_)),
      progress_(run.end, quiet), next_output_(run.output_interval),
      next_checkpoint_(run.checkpoint_interval), summary_(summary) {
  checkpoints_ = file_ && run.checkpoint_interval > 0.0;
  if (file_ && !limits_.empty()) file_->set_attribute("step_limits", step_limits_json(limits_));
  // asked on every rank of an MPI run alike (the ledger sums over the ranks)
  const bool ledger = sim.energy_ledger(false).has_value();
  if (!quiet && (!limits_.empty() || ledger)) print_step_report(std::cerr, limits_, guard_);
  first_frame_due_ = resume == nullptr;
  if (resume) {
    checkpointed_ = sim.steps();
    progress_.start_from(sim.time(), sim.steps());
    next_output_ = resume->real("next_output");
    next_checkpoint_ = resume->real("next_checkpoint");
    if (guard_.active()) guard_.restore_state(*resume, "guard/");
  }
}

void TimeLoop::begin() {
  if (!first_frame_due_) return;
  first_frame_due_ = false;
  write_frame();
}

bool TimeLoop::done() const { return !(sim_.time() < run_.end - 0.5 * sim_.dt()); }

void TimeLoop::step(double stop) {
  sim_.land_on(std::min({next_output_, run_.end, stop}));
  sim_.advance();
  const long steps = sim_.steps();
  if (guard_.active() && steps == 1) guard_.start(*sim_.energy_ledger(false));
  if (guard_.active() && EnergyGuard::due(steps))
    if (auto blow_up = guard_.check(*sim_.energy_ledger(!guard_.exact_due(steps)), steps, sim_.time())) {
      write_frame();  // the state that tripped the guard
      throw RunFailure(*blow_up);
    }
  const double half = 0.5 * sim_.dt();
  if (sim_.time() >= next_output_ - half) {
    write_frame();
    while (next_output_ <= sim_.time() + half) next_output_ += run_.output_interval;
  }
  if (checkpoints_ && sim_.time() >= next_checkpoint_ - half) {
    while (next_checkpoint_ <= sim_.time() + half) next_checkpoint_ += run_.checkpoint_interval;
    write_checkpoint();
  }
  progress_.update(sim_.time(), steps);
}

void TimeLoop::finish(RunEnd end) {
  if (end != RunEnd::stopped && checkpoints_ && checkpointed_ != sim_.steps()) write_checkpoint();
  const std::string status = end == RunEnd::completed ? "completed"
                             : end == RunEnd::stopped ? "stopped"
                                                      : "interrupted";
  const std::string cost = sim_.cost_summary();
  if (file_) {
    if (!cost.empty()) file_->set_attribute("cost", cost);
    if (end == RunEnd::completed && guard_.active()) {
      char growth[32];
      std::snprintf(growth, sizeof growth, "%.4g", guard_.largest_growth());
      file_->set_attribute("energy_growth", growth);  // the largest (E - E0) / S checked
    }
    file_->finish(progress_.elapsed(), sim_.steps(), status);
  }
  if (!summary_) return;
  if (!cost.empty()) std::cout << "cost: " << cost << "\n";
  progress_.finish(sim_.steps(), file_ ? file_->path() : std::string("(no result file)"), status);
}

// A frame of the state now; RunFailure, once it is written, when the energy ledger's total is
// not finite (NaN or inf: a state no result can be read from, whether or not the guard is on).
void TimeLoop::write_frame() {
  if (file_) {
    sim_.write_frame(*file_);
    file_->end_frame(sim_.time());
  }
  const std::optional<EnergyLedger> e = sim_.energy_ledger(false);
  if (e && !std::isfinite(e->total)) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "non-finite energy at step " << sim_.steps() << ", t = " << sim_.time() << " s: the total energy is "
        << e->total << " J (stored " << e->stored << " J, external work " << e->external_work
        << " J); a value of the case is out of any physical range, or the run diverged";
    throw RunFailure(msg.str());
  }
}

// The loop's own state beside the simulation's: where the next frame and checkpoint fall and
// the energy guard's references.
void TimeLoop::write_checkpoint() {
  psy::StateArchive state, own;
  sim_.save_state(own);
  state.merge(own, "sim/");
  state.put("run/next_output", next_output_);
  state.put("run/next_checkpoint", next_checkpoint_);
  guard_.save_state(state, "run/guard/");
  file_->write_checkpoint(std::move(state), sim_.time(), sim_.steps());
  checkpointed_ = sim_.steps();
}

}  // namespace io
