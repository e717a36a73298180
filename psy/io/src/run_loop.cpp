#include "psy/io/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>

#include <omp.h>

#include "psy/io/case_difference.hpp"
#include "psy/io/case_keys.hpp"
#include "psy/io/command_line.hpp"
#include "psy/io/output_target.hpp"
#include "psy/io/progress.hpp"
#include "psy/threading.hpp"
#include "psy/io/step_report.hpp"

namespace psy::io {

namespace {

// A frame of the state now; RunFailure, once it is written, when the energy ledger's total is
// not finite (NaN or inf: a state no result can be read from, whether or not the guard is on).
void write_frame(Simulation& sim, ResultFile& file) {
  sim.write_frame(file);
  file.end_frame(sim.time());
  const std::optional<EnergyLedger> e = sim.energy_ledger(false);
  if (e && !std::isfinite(e->total)) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "non-finite energy at step " << sim.steps() << ", t = " << sim.time() << " s: the total energy is "
        << e->total << " J (stored " << e->stored << " J, external work " << e->external_work
        << " J); a value of the case is out of any physical range, or the run diverged";
    throw RunFailure(msg.str());
  }
}

void record_cost(const Simulation& sim, ResultFile& file) {
  const std::string cost = sim.cost_summary();
  if (cost.empty()) return;
  file.set_attribute("cost", cost);
  std::cout << "cost: " << cost << "\n";
}

// The loop's own state beside the simulation's: where the next frame and checkpoint fall (sums
// of intervals, kept to the bit) and the energy guard's references.
void write_checkpoint(Simulation& sim, const EnergyGuard& guard, double next_output,
                      double next_checkpoint, ResultFile& file) {
  psy::StateArchive state, own;
  sim.save_state(own);
  state.merge(own, "sim/");
  state.put("run/next_output", next_output);
  state.put("run/next_checkpoint", next_checkpoint);
  guard.save_state(state, "run/guard/");
  file.write_checkpoint(std::move(state), sim.time(), sim.steps());
}

// Why a checkpoint may not fit the case: where the case differs from the one the file records,
// or else the version that wrote it.
std::string recorded_case_note(const StoredCase& stored, const Json& now) {
  Json recorded;
  try {
    recorded = Json::parse(stored.json);
  } catch (const Json::exception&) {
    return "the case the file records is no JSON";
  }
  const std::string differences = case_differences(recorded, now);
  if (!differences.empty()) return "the case differs from the one the file records at " + differences;
  return "the case is the one the file records; the checkpoint was written by " +
         (stored.code_version.empty() ? std::string("an unnamed version") : stored.code_version) +
         ", this is " + code_version();
}

// The factory's simulation. A case refused for any reason while it also holds a key the case
// format has nowhere is refused for that key first, the other reason beside it: a misspelt key
// ("particle") is often why a required one ("particles") is missing.
std::unique_ptr<Simulation> build_simulation(const SimulationFactory& factory, CaseInput& input) {
  try {
    return factory(input);
  } catch (const CaseError& e) {
    const std::optional<std::string> unknown = first_unknown_key(input.document.json());
    if (!unknown || *unknown == e.pointer()) throw;
    const std::string key = Json::json_pointer(*unknown).back();
    throw CaseError(e.file(), *unknown,
                    unknown_key_message(key) + "; and " + (e.pointer().empty() ? "/" : e.pointer()) + ": " +
                        e.message());
  }
}

}  // namespace

void run_to_end(Simulation& sim, const RunDef& run, ResultFile& file, bool quiet,
                const psy::StateArchive* resume) {
  const std::vector<StepLimit> limits = sim.step_limits();
  const std::optional<EnergyLedger> ledger = sim.energy_ledger(false);
  EnergyGuard guard(ledger ? run.energy_guard : 0.0, limits);
  if (!limits.empty()) file.set_attribute("step_limits", step_limits_json(limits));
  if (!quiet && (!limits.empty() || ledger)) print_step_report(std::cerr, limits, guard);
  Progress progress(run.end, quiet);
  double next_output = run.output_interval;
  const bool checkpoints = run.checkpoint_interval > 0.0;
  double next_checkpoint = run.checkpoint_interval;
  long checkpointed = resume ? sim.steps() : -1;  // step of the newest checkpoint
  if (resume) {
    progress.start_from(sim.time(), sim.steps());
    next_output = resume->real("next_output");
    next_checkpoint = resume->real("next_checkpoint");
    if (guard.active()) guard.restore_state(*resume, "guard/");
  }
  std::string status = "completed";
  try {
    if (!resume) write_frame(sim, file);
    while (sim.time() < run.end - 0.5 * sim.dt()) {
      sim.land_on(std::min(next_output, run.end));
      sim.advance();
      if (guard.active() && sim.steps() == 1) guard.start(*sim.energy_ledger(false));
      if (guard.active())
        if (auto blow_up = guard.check(*sim.energy_ledger(!guard.exact_due(sim.steps())),
                                       sim.steps(), sim.time())) {
          write_frame(sim, file);  // the state that tripped the guard
          throw RunFailure(*blow_up);
        }
      if (sim.time() >= next_output - 0.5 * sim.dt()) {
        write_frame(sim, file);
        while (next_output <= sim.time() + 0.5 * sim.dt()) next_output += run.output_interval;
      }
      if (checkpoints && sim.time() >= next_checkpoint - 0.5 * sim.dt()) {
        while (next_checkpoint <= sim.time() + 0.5 * sim.dt()) next_checkpoint += run.checkpoint_interval;
        write_checkpoint(sim, guard, next_output, next_checkpoint, file);
        checkpointed = sim.steps();
      }
      progress.update(sim.time(), sim.steps());
    }
    // A completed run ends with one, so that it can be run further (--set /time/end=...).
    if (checkpoints && checkpointed != sim.steps())
      write_checkpoint(sim, guard, next_output, next_checkpoint, file);
  } catch (const RunFailure&) {
    record_cost(sim, file);
    file.finish(progress.elapsed(), sim.steps(), "stopped");
    progress.finish(sim.steps(), file.path(), "stopped");
    throw;
  }
  record_cost(sim, file);
  if (guard.active()) {
    char growth[32];
    std::snprintf(growth, sizeof growth, "%.4g", guard.largest_growth());
    file.set_attribute("energy_growth", growth);  // the largest (E - E0) / S checked
  }
  file.finish(progress.elapsed(), sim.steps(), status);
  progress.finish(sim.steps(), file.path(), status);
}

double auto_checkpoint_interval(double end, double dt) {
  return std::max(std::pow(10.0, std::round(std::log10(end / 10.0))), 1000.0 * dt);
}

std::string checkpoint_line(const RunDef& run) {
  if (!(run.checkpoint_interval > 0.0))
    return "checkpoints: none (/output/checkpoint_interval false, no output, or a static analysis): "
           "the run cannot be continued with --restart";
  std::ostringstream o;
  o.precision(6);
  o << "checkpoints: every " << run.checkpoint_interval << " s of simulated time ("
    << (run.checkpoint_auto ? "auto: /time/end / 10 rounded to a power of ten, at least 1000 steps"
                            : "/output/checkpoint_interval")
    << "), in the result file; --restart RESULT.h5 continues from the last";
  return o.str();
}

ThreadChoice grain_threads(int available, std::size_t grains) {
  const std::string n = std::to_string(grains) + (grains == 1 ? " grain" : " grains");
  if (available > 1 && psy::grains_pay_for_threads(grains)) return {available, n + " share psy's loops"};
  if (available == 1) return {1, "one core"};
  return {1, n + (grains == 1 ? " is" : " are") + " too few to share psy's loops (more than " +
                 std::to_string(2 * psy::min_parallel_items) + " pay)"};
}

int run_program(int argc, const char* const* argv, const std::string& program,
                const std::string& purpose, const SimulationFactory& factory) {
  CommandLine cl;
  try {
    cl = parse_command_line(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n" << "Try '" << program << " --help'.\n";
    return exit_bad_input;
  }
  if (cl.help) {
    std::cout << usage_text(program, purpose);
    return exit_ok;
  }
  if (cl.version) {
    std::cout << version_text(program) << "\n";
    return exit_ok;
  }
  if (cl.threads > 0) omp_set_num_threads(cl.threads);

  try {
    const bool restart = !cl.restart.empty();
    StoredCase stored;
    if (restart) stored = read_stored_case(cl.restart);
    const bool stored_case = restart && cl.case_file.empty();  // the case as the file records it
    if (stored_case) cl.case_file = stored.case_file.empty() ? cl.restart : stored.case_file;
    Document doc = stored_case ? Document::from_text(stored.json, cl.case_file) : Document::from_file(cl.case_file);
    for (const std::string& o : cl.overrides) doc.apply_override(o);
    CaseInput input{doc, read_run(doc.root(), cl.case_file), cl.quiet, {}, {}};
    input.run.quiet = cl.quiet;
    if (!cl.output.empty()) input.run.output_file = cl.output;
    if (restart) input.run.output_file = cl.restart;
    const bool discard = cl.no_output || (!restart && is_null_device(input.run.output_file));
    if (discard) input.run.output_file.clear();
    else if (!restart) check_output_target(input.run.output_file);  // before any set-up
    std::unique_ptr<Simulation> sim = build_simulation(factory, input);
    doc.reject_unread_keys();
    const RunPlan plan = plan_run(input.run, sim->dt(), input.size, cl.force);
    input.run.output_interval = plan.output_interval;
    if (input.run.checkpoint_auto)
      input.run.checkpoint_interval = auto_checkpoint_interval(input.run.end, sim->dt());
    if (discard) input.run.checkpoint_interval = 0.0;
    if (!cl.quiet) {
      for (const std::string& w : input.warnings) std::cerr << program << ": warning: " << w << "\n";
      for (const std::string& n : plan.notes) std::cerr << program << ": " << n << "\n";
      std::cerr << program << ": " << checkpoint_line(input.run) << "\n";
    }
    if (cl.check) {
      std::cout << cl.case_file << ": valid\n";
      return exit_ok;
    }

    std::unique_ptr<ResultFile> opened =
        discard   ? std::make_unique<ResultFile>(ResultFile::Discard{})
        : restart ? std::make_unique<ResultFile>(input.run.output_file, ResultFile::ContinueRun{})
                  : std::make_unique<ResultFile>(input.run.output_file);
    ResultFile& file = *opened;
    std::optional<psy::StateArchive> resume;
    if (restart) {
      const Checkpoint& c = file.restart_point();
      try {
        sim->restore_state(c.state.under("sim/"));
      } catch (const std::invalid_argument& e) {
        throw RestartError("--restart " + cl.restart + ": " + e.what() + "; " +
                           recorded_case_note(stored, doc.json()));
      }
      resume = c.state.under("run/");
      std::ostringstream line;
      line.precision(17);
      line << "continued from the checkpoint at t = " << c.time << " s (step " << c.steps << ", "
           << c.frames << " frames kept) by " << code_version();
      file.note_restart(line.str());
      if (!cl.quiet) std::cerr << program << ": restart: " << line.str() << "\n";
    }
    file.set_attribute("case", doc.json().dump(2));
    file.set_attribute("case_file", cl.case_file);
    file.set_attribute("code_version", code_version());
    file.set_attribute("description", input.run.description);
    if (cl.threads == 0 && std::getenv("OMP_NUM_THREADS") == nullptr) {
      const ThreadChoice choice = sim->threads_that_pay(omp_get_max_threads());
      omp_set_num_threads(choice.threads);
      if (!cl.quiet)
        std::cerr << program << ": threads: " << choice.threads << " (auto: " << choice.reason
                  << "; --threads N overrides)\n";
    }
    sim->describe_output(file);
    file.begin_frames();
    if (file.replaced() && !cl.quiet)
      std::cerr << program << ": replaced the existing result file " << file.path() << "\n";
    if (!cl.quiet && discard) {
      std::cerr << program << ": " << cl.case_file << ": no result file (--no-output)\n";
    } else if (!cl.quiet) {
      std::filesystem::path xmf(input.run.output_file);
      xmf.replace_extension(".xmf");
      std::cerr << program << ": " << cl.case_file << " -> " << input.run.output_file
                << " (open " << xmf.string() << " in ParaView)\n";
    }
    run_to_end(*sim, input.run, file, cl.quiet, resume ? &*resume : nullptr);
    return exit_ok;
  } catch (const InputError& e) {  // a bad case, or a file --restart cannot continue
    std::cerr << program << ": error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const RunFailure& e) {
    std::cerr << program << ": run stopped: " << e.what() << "\n";
    return exit_run_failed;
  } catch (const OutputError& e) {
    std::cerr << program << ": output error: " << e.what() << "\n";
    return exit_output_error;
  } catch (const std::invalid_argument& e) {
    // A definition the solvers reject while building (e.g. welded nodes that do not meet).
    std::cerr << program << ": error: " << cl.case_file << ": " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << program << ": output error: " << e.what() << "\n";
    return exit_output_error;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": error: " << cl.case_file
              << ": out of memory: the case needs more than this machine has (cases/README.md, \"Limits\")\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << program << ": internal error: " << e.what() << "\n";
    return exit_run_failed;
  }
}

}  // namespace psy::io
