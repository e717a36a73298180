#pragma once
// What both executables share: the command line, reading the case, the time loop with its
// output cadence and progress line, and the mapping of failures to exit statuses.
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "psy/state_archive.hpp"
#include "io/errors.hpp"
#include "io/simulation.hpp"
#include "io/json_input.hpp"
#include "io/result_file.hpp"
#include "io/run_limits.hpp"
#include "io/scene_reader.hpp"
#include "psy/step_limits.hpp"

namespace io {

// /output/checkpoint_interval "auto": end / 10 rounded to the nearest power of ten,
// 10^round(log10(end / 10)), i.e. 3 to 32 checkpoints a run (a killed run loses at most about a
// third of its work), and at least 1000 steps (a checkpoint costs 5 to 40 steps' worth: a state
// copy, HDF5 metadata and, for rods, a fresh factorisation; cases/README.md, "Restart"). The
// rounding makes runs of one case to different ends (5, 10, 20 s) checkpoint at the same times:
// a checkpoint drops the rods' solver caches in the saving run too (so that a restart repeats
// it to the bit), and with checkpoints at different times their paths would part.
double auto_checkpoint_interval(double end, double dt);
// The line printed at the start of a run on its checkpoints (cases/README.md, "Restart").
std::string checkpoint_line(const RunDef& run);


struct CaseInput {
  Document& document;  // overrides applied; readers mark keys as they go
  RunDef run;
  bool quiet = false;
  CaseSize size;                      // set by the factory: what the case holds
  std::vector<std::string> warnings;  // set by the factory: printed before the run
};

// Builds the simulation from the case (also for --check: every check a run makes is made);
// may print what it derived (auto time step...). It should call
// reject_unread_keys(input.document) and check_memory() once it has read the case and before
// any expensive set-up. std::invalid_argument from the solvers' constructors counts as bad input.
using SimulationFactory = std::function<std::unique_ptr<Simulation>(CaseInput&)>;

// The process's part in a run on MPI ranks (the executables' main fills it; a serial run has
// one rank). Rank 0 reads and writes the result file, takes its lock and prints; the others
// run the same time loop, quiet, on a discarded file, and receive through `share` what rank 0
// read (the time loop's part of a restart checkpoint). The simulation does its own messages.
struct RankRole {
  int rank = 0, ranks = 1;
  std::function<void(psy::StateArchive&)> share;  // rank 0's archive to every rank (collective)
  std::function<void()> barrier;
  bool root() const { return rank == 0; }
};
// The whole program: returns the exit status (see command_line.hpp).
int run_program(int argc, const char* const* argv, const std::string& program,
                const std::string& purpose, const SimulationFactory& factory,
                const RankRole& role = {});

// The steps of run_program, for a host that runs cases itself (the Python module):

// A case made ready to run: its simulation built by `factory` from `document` (overrides
// applied, every key read), its frame and checkpoint intervals planned (plan_run, "auto"
// checkpoints), and the lines a run prints before its first step. Throws InputError for a bad
// case (std::invalid_argument from the solvers' constructors: see definition_error).
struct PreparedRun {
  RunDef run;
  std::unique_ptr<Simulation> sim;
  std::vector<std::string> warnings, notes;  // notes: the plan's, then the checkpoint line
};
PreparedRun prepare_run(Document& document, const RunDef& run, bool quiet, bool force,
                        const SimulationFactory& factory);

// The result file of a prepared run at run.output_file: created, or with `restart` continued
// from its newest checkpoint, into which `sim` is restored; then the root attributes (the
// case as run: `document`, named `case_file`; code version, description) and the layout of
// `sim`, and frames begun.
struct OpenedResult {
  std::unique_ptr<ResultFile> file;
  std::optional<psy::StateArchive> resume;  // restart: the time loop's part of the checkpoint
  std::string restart_line;                 // restart: where and by what the run goes on
};
OpenedResult open_result(Simulation& sim, const RunDef& run, const Document& document,
                         const std::string& case_file, bool restart, const RankRole& role = {});

// Sets the OpenMP threads of a run that gives no count (neither --threads nor
// OMP_NUM_THREADS) to those that pay for `sim` (Simulation::threads_that_pay), and returns that
// choice; nothing when a count is given.
std::optional<ThreadChoice> choose_threads(const Simulation& sim, int requested);

// The message of a definition that the solvers reject while building (std::invalid_argument):
// "CASE_FILE: what" (the message opens with the JSON pointer where known).
std::string definition_error(const std::string& case_file, const std::exception& e);

// Advances `sim` to `end`, writing a frame at t = 0 and every `interval`, and a checkpoint
// every run.checkpoint_interval (time_loop.hpp). `resume`: the time loop's part ("run/...") of
// the checkpoint a restored `sim` continues from (its frames are in `file` already).
// summary: print the cost and summary lines at the end (rank 0 of an MPI run).
void run_to_end(Simulation& sim, const RunDef& run, ResultFile& file, bool quiet,
                const psy::StateArchive* resume = nullptr, bool summary = true);

}  // namespace io
