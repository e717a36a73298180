#pragma once
// A simulation as the time loop sees it (time_loop.hpp): psy's World alone or the coupled
// host; both executables and the Python module drive it.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "io/energy_guard.hpp"
#include "psy/state_archive.hpp"
#include "psy/step_limits.hpp"

namespace io {

class ResultFile;

// How many OpenMP threads a run uses by default, and why (printed at the start of the run).
struct ThreadChoice {
  int threads = 1;
  std::string reason;
};

// The grains' share of the choice: all of `available` where psy's loops have work to share
// (psy::grains_pay_for_threads), else one.
ThreadChoice grain_threads(int available, std::size_t grains);

// A simulation as the time loop sees it.
class Simulation {
 public:
  virtual ~Simulation() = default;
  virtual void advance() = 0;  // one step; throws RunFailure when it cannot
  virtual double time() const = 0;
  virtual long steps() const = 0;
  virtual double dt() const = 0;
  // The next advance() ends at or before t (the next frame time or the run's end): a host that
  // chooses its steps (/time/tolerance) shortens one to land on it; fixed steps ignore it.
  virtual void land_on(double t) { (void)t; }
  // Declares the series of the result file (static datasets, series, XDMF layout).
  virtual void describe_output(ResultFile& file) const = 0;
  // Fills every declared series for the current state (not /time).
  virtual void write_frame(ResultFile& file) const = 0;
  // One line on what the run cost beyond wall time (solver counters), printed after the run
  // and stored as the root attribute "cost"; empty: none.
  virtual std::string cost_summary() const { return {}; }
  // The threads that pay for this run's work per step, of `available` (used when neither
  // --threads nor OMP_NUM_THREADS is given; results are bit-identical for any count).
  virtual ThreadChoice threads_that_pay(int available) const = 0;
  // Restart checkpoint (cases/README.md, "Restart"): the whole state the next advance() reads. Saving
  // may drop solver caches that cannot be saved (giraffe's factorisations; both the saving and
  // the restored run then start the next step without them), hence not const.
  virtual void save_state(psy::StateArchive& out) = 0;
  // Into a simulation built from the same case; std::invalid_argument on a mismatch.
  virtual void restore_state(const psy::StateArchive& in) = 0;
  // What limits dt (printed before the first step, named by the energy guard); empty: nothing.
  virtual std::vector<psy::StepLimit> step_limits() const { return {}; }
  // The energy ledger now (energy_guard.hpp); nothing: the run has none (static analyses).
  // lower_bound: energies that are never negative and costly to sum (psy's contact energy) may
  // be left out, so that total is a lower bound, cheap enough for every step.
  virtual std::optional<EnergyLedger> energy_ledger(bool lower_bound) const {
    (void)lower_bound;
    return std::nullopt;
  }
};

}  // namespace io
