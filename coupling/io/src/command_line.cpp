#include "io/command_line.hpp"

#include <charconv>

#include "code_version.hpp"

namespace io {

const char* code_version() { return GRANULAR_RODS_CODE_VERSION; }

std::string version_text(const std::string& program) {
  return program + " " + code_version();
}

std::string usage_text(const std::string& program, const std::string& purpose) {
  return "Usage: " + program + " [options] CASE.json\n       " + program +
         " --restart RESULT.h5 [options] [CASE.json]\n" + purpose +
         "\n\nOptions:\n"
         "  -o, --output FILE    write the results to FILE (default: the case's /output/file,\n"
         "                       or CASE.h5 in the current directory); FILE.xmf beside it;\n"
         "                       never a device, directory or FIFO (exit 3), except /dev/null\n"
         "  --no-output          run without a result file (no frames, no checkpoints); also\n"
         "                       -o /dev/null, which leaves the device as it is\n"
         "  --set PTR=VALUE      override a case value before it is read, by JSON pointer:\n"
         "                       --set /time/dt=5e-7  --set /rods/0/elements=20 (repeatable;\n"
         "                       this is how step size, mesh and tolerances are swept)\n"
         "  --threads N          OpenMP threads (default: all cores where the work per step pays\n"
         "                       for them, else 1; the run prints its choice)\n"
         "  --restart RESULT.h5  continue the run of RESULT.h5 from its last checkpoint, in that\n"
         "                       file, bit-identically (the case: the one it records, or\n"
         "                       CASE.json; --set /time/end=... runs it further)\n"
         "  --check              read, validate and set up the case (every check of a run), run nothing\n"
         "  --force              run past the limits on steps, frames and result-file size\n"
         "  --quiet              no progress line; errors and the final summary only\n"
         "  --version            print the code version and exit\n"
         "  -h, --help           print this help and exit\n"
         "\nExit status: 0 completed, 1 run stopped (diverged, did not converge or a non-finite\n"
         "energy; the results written so far are kept), 2 bad command line or case file (or a\n"
         "--restart file that is damaged, has no checkpoint or is of another case), 3 result\n"
         "file not writable or being written by another run.\n";
}

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine cl;
  const auto value_of = [&](int& i, const std::string& option) -> std::string {
    if (i + 1 >= argc) throw UsageError("option " + option + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      cl.help = true;
    } else if (a == "--version") {
      cl.version = true;
    } else if (a == "--check") {
      cl.check = true;
    } else if (a == "--force") {
      cl.force = true;
    } else if (a == "--no-output") {
      cl.no_output = true;
    } else if (a == "--quiet" || a == "-q") {
      cl.quiet = true;
    } else if (a == "-o" || a == "--output") {
      cl.output = value_of(i, a);
    } else if (a == "--restart") {
      cl.restart = value_of(i, a);
    } else if (a == "--set") {
      cl.overrides.push_back(value_of(i, a));
    } else if (a == "--threads") {
      const std::string v = value_of(i, a);
      int n = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
      if (ec != std::errc() || end != v.data() + v.size() || n < 1)
        throw UsageError("--threads expects a positive integer, found \"" + v + "\"");
      cl.threads = n;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option " + a);
    } else if (cl.case_file.empty()) {
      cl.case_file = a;
    } else {
      throw UsageError("one case file expected, found a second: " + a);
    }
  }
  if (cl.case_file.empty() && cl.restart.empty() && !cl.help && !cl.version)
    throw UsageError("no case file given");
  if (!cl.restart.empty() && !cl.output.empty())
    throw UsageError("--restart continues RESULT.h5 in place: -o cannot be given with it");
  if (!cl.restart.empty() && cl.no_output)
    throw UsageError("--restart continues RESULT.h5 in place: --no-output cannot be given with it");
  return cl;
}

}  // namespace io
