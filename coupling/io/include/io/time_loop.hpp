#pragma once
// The time loop of a run, one step at a time: a frame at t = 0 and every output interval, a
// restart checkpoint every checkpoint interval, the energy guard after every step, the
// progress line. run_to_end (run_loop.hpp) drives it to the run's end; a host that steps from
// outside (the Python module) drives it step by step, and the result file is the same.
#include <string>
#include <vector>

#include "io/energy_guard.hpp"
#include "io/progress.hpp"
#include "io/result_file.hpp"
#include "io/run_def.hpp"
#include "io/simulation.hpp"
#include "psy/state_archive.hpp"

namespace io {

// How a run ends (the result file's status attribute).
enum class RunEnd {
  completed,    // at its end: a last checkpoint, so that it can be run further
  stopped,      // a RunFailure: the frames written are kept
  interrupted,  // by its user: a checkpoint of the state reached, for --restart
};

class TimeLoop {
 public:
  // `file`: the run's result file, its layout declared (ResultFile::begin_frames); null: a run
  // without one (no frames, no checkpoints; the guard still checks). `resume`: the loop's part
  // ("run/...") of the checkpoint a restored `sim` continues from (its frames are in `file`
  // already). Not owned: sim and file outlive the loop. quiet: no step report, no progress;
  // summary: the cost and summary lines at the end all the same (the executables' --quiet).
  TimeLoop(Simulation& sim, const RunDef& run, ResultFile* file, bool quiet,
           const psy::StateArchive* resume = nullptr, bool summary = true);

  // The frame at t = 0 (none when continuing a run). RunFailure, once written, when the
  // energy ledger's total is not finite, as after any frame.
  void begin();
  // The run has reached run.end.
  bool done() const;
  // One step of the simulation ending at or before `stop` (a host with its own steps lands on
  // it, as on the frame times and the run's end), then the guard, and the frame and the
  // checkpoint when due. Throws RunFailure (the state that tripped the guard is written first;
  // a frame whose total energy is not finite, a state no result can be read from).
  void step(double stop);
  // Ends the run: records the cost (and, completed, the largest energy growth), writes the
  // summary and closes the file; prints the cost and summary lines if asked to.
  void finish(RunEnd end);

  const std::vector<psy::StepLimit>& limits() const { return limits_; }
  const EnergyGuard& guard() const { return guard_; }

 private:
  void write_frame();
  void write_checkpoint();

  Simulation& sim_;
  RunDef run_;
  ResultFile* file_;
  std::vector<psy::StepLimit> limits_;
  EnergyGuard guard_;
  Progress progress_;
  double next_output_ = 0.0, next_checkpoint_ = 0.0;  // sums of intervals, kept to the bit
  bool checkpoints_ = false;
  bool summary_ = true;
  bool first_frame_due_ = true;  // begin() writes it
  long checkpointed_ = -1;  // step of the newest checkpoint
};

}  // namespace io
