#include "io/run_loop.hpp"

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

#include "io/case_difference.hpp"
#include "io/case_keys.hpp"
#include "io/command_line.hpp"
#include "io/output_target.hpp"
#include "psy/threading.hpp"
#include "io/time_loop.hpp"

namespace io {

namespace {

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
                const psy::StateArchive* resume, bool summary) {
  TimeLoop loop(sim, run, &file, quiet, resume, summary);
  try {
    loop.begin();
    while (!loop.done()) loop.step(run.end);
  } catch (const RunFailure&) {
    loop.finish(RunEnd::stopped);
    throw;
  }
  loop.finish(RunEnd::completed);
}

PreparedRun prepare_run(Document& document, const RunDef& run, bool quiet, bool force,
                        const SimulationFactory& factory) {
  CaseInput input{document, run, quiet, {}, {}};
  input.run.quiet = quiet;
  PreparedRun prepared;
  prepared.sim = build_simulation(factory, input);
  reject_unread_keys(document);
  const RunPlan plan = plan_run(input.run, prepared.sim->dt(), input.size, force);
  input.run.output_interval = plan.output_interval;
  if (input.run.checkpoint_auto)
    input.run.checkpoint_interval = auto_checkpoint_interval(input.run.end, prepared.sim->dt());
  if (input.run.output_file.empty()) input.run.checkpoint_interval = 0.0;  // no result file
  prepared.run = input.run;
  prepared.warnings = std::move(input.warnings);
  prepared.notes = plan.notes;
  prepared.notes.push_back(checkpoint_line(prepared.run));
  return prepared;
}

OpenedResult open_result(Simulation& sim, const RunDef& run, const Document& document,
                         const std::string& case_file, bool restart, const RankRole& role) {
  OpenedResult opened;
  if (!role.root()) {  // the same calls as rank 0 makes into the simulation, without the file
    opened.file = std::make_unique<ResultFile>(ResultFile::Discard{});
    if (restart) {
      sim.restore_state(psy::StateArchive{});
      opened.resume.emplace();
      role.share(*opened.resume);
    }
    sim.describe_output(*opened.file);
    return opened;
  }
  // The case the file records, read before the file is opened for the run (HDF5 opens a file
  // once): the note of a checkpoint that does not fit.
  const StoredCase stored = restart ? read_stored_case(run.output_file) : StoredCase{};
  opened.file = run.output_file.empty() ? std::make_unique<ResultFile>(ResultFile::Discard{})
                : restart                ? std::make_unique<ResultFile>(run.output_file, ResultFile::ContinueRun{})
                                         : std::make_unique<ResultFile>(run.output_file);
  ResultFile& file = *opened.file;
  if (restart) {
    const Checkpoint& c = file.restart_point();
    try {
      sim.restore_state(c.state.under("sim/"));
    } catch (const std::invalid_argument& e) {
      throw RestartError("--restart " + run.output_file + ": " + e.what() + "; " +
                         recorded_case_note(stored, document.json()));
    }
    opened.resume = c.state.under("run/");
    if (role.ranks > 1) role.share(*opened.resume);
    std::ostringstream line;
    line.precision(17);
    line << "continued from the checkpoint at t = " << c.time << " s (step " << c.steps << ", "
         << c.frames << " frames kept) by " << code_version();
    opened.restart_line = line.str();
    file.note_restart(opened.restart_line);
  }
  file.set_attribute("case", document.json().dump(2));
  file.set_attribute("case_file", case_file);
  file.set_attribute("code_version", code_version());
  file.set_attribute("description", run.description);
  sim.describe_output(file);
  file.begin_frames();
  return opened;
}

std::optional<ThreadChoice> choose_threads(const Simulation& sim, int requested) {
  if (requested > 0 || std::getenv("OMP_NUM_THREADS") != nullptr) return std::nullopt;
  const ThreadChoice choice = sim.threads_that_pay(omp_get_max_threads());
  omp_set_num_threads(choice.threads);
  return choice;
}

std::string definition_error(const std::string& case_file, const std::exception& e) {
  return case_file + ": " + e.what();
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
                const std::string& purpose, const SimulationFactory& factory, const RankRole& role) {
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
  const bool root = role.root();
  if (!root) cl.quiet = true;

  try {
    const bool restart = !cl.restart.empty();
    StoredCase stored;
    if (restart) stored = read_stored_case(cl.restart);
    if (role.ranks > 1) role.barrier();  // every rank has read it before rank 0 opens the file
    const bool stored_case = restart && cl.case_file.empty();  // the case as the file records it
    if (stored_case) cl.case_file = stored.case_file.empty() ? cl.restart : stored.case_file;
    Document doc = stored_case ? Document::from_text(stored.json, cl.case_file) : Document::from_file(cl.case_file);
    for (const std::string& o : cl.overrides) doc.apply_override(o);
    RunDef run = read_run(doc.root(), cl.case_file);
    if (!cl.output.empty()) run.output_file = cl.output;
    if (restart) run.output_file = cl.restart;
    const bool discard = cl.no_output || (!restart && is_null_device(run.output_file));
    if (discard) run.output_file.clear();
    else if (!restart && root) check_output_target(run.output_file);  // before any set-up
    PreparedRun prepared = prepare_run(doc, run, cl.quiet, cl.force, factory);
    if (!cl.quiet) {
      for (const std::string& w : prepared.warnings) std::cerr << program << ": warning: " << w << "\n";
      for (const std::string& n : prepared.notes) std::cerr << program << ": " << n << "\n";
    }
    if (cl.check) {
      if (root) std::cout << cl.case_file << ": valid\n";
      return exit_ok;
    }

    Simulation& sim = *prepared.sim;
    OpenedResult opened = open_result(sim, prepared.run, doc, cl.case_file, restart, role);
    ResultFile& file = *opened.file;
    if (restart && !cl.quiet) std::cerr << program << ": restart: " << opened.restart_line << "\n";
    if (const std::optional<ThreadChoice> choice = choose_threads(sim, cl.threads); choice && !cl.quiet)
      std::cerr << program << ": threads: " << choice->threads << " (auto: " << choice->reason
                << "; --threads N overrides)\n";
    if (file.replaced() && !cl.quiet)
      std::cerr << program << ": replaced the existing result file " << file.path() << "\n";
    if (!cl.quiet && discard) {
      std::cerr << program << ": " << cl.case_file << ": no result file (--no-output)\n";
    } else if (!cl.quiet) {
      std::filesystem::path xmf(prepared.run.output_file);
      xmf.replace_extension(".xmf");
      std::cerr << program << ": " << cl.case_file << " -> " << prepared.run.output_file
                << " (open " << xmf.string() << " in ParaView)\n";
    }
    run_to_end(sim, prepared.run, file, cl.quiet, opened.resume ? &*opened.resume : nullptr, root);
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
    std::cerr << program << ": error: " << definition_error(cl.case_file, e) << "\n";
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

}  // namespace io
