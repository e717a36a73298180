#pragma once
// The command line shared by both executables, and their documented exit statuses.
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

enum ExitStatus : int {
  exit_ok = 0,           // the run completed
  exit_run_failed = 1,   // the run stopped: divergence or a step that would not converge
  exit_bad_input = 2,    // bad command line or case file
  exit_output_error = 3  // the result file could not be written
};

struct CommandLine {
  std::string case_file;
  std::string output;                  // -o/--output; empty -> the case's /output/file
  std::string restart;                 // --restart RESULT.h5: continue it from its last checkpoint
  std::vector<std::string> overrides;  // --set /json/pointer=value, in order
  int threads = 0;                     // --threads N; 0 -> Simulation::threads_that_pay
  bool quiet = false;                  // --quiet: no progress, only errors and the summary
  bool check = false;                  // --check: read, validate and build the case, run nothing
  bool force = false;                  // --force: lift the step, frame and file-size limits
  bool no_output = false;              // --no-output (or -o /dev/null): run, write no result file
  bool help = false, version = false;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

CommandLine parse_command_line(int argc, const char* const* argv);

// `program` is the executable's name; `purpose` one line on what it runs.
std::string usage_text(const std::string& program, const std::string& purpose);

// "NAME VERSION (git describe)".
std::string version_text(const std::string& program);
const char* code_version();

}  // namespace io
