#include "io/run_limits.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "io/json_input.hpp"

namespace io {

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string bytes(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024.0 && u < 6) {
    b /= 1024.0;
    ++u;
  }
  return number(b) + " " + units[u];
}

// Free space where the result file goes; infinite when it cannot be told.
double free_space(const std::string& output_file) {
  std::filesystem::path dir = std::filesystem::absolute(output_file).parent_path();
  std::error_code ec;
  while (!dir.empty() && !std::filesystem::exists(dir, ec) && dir != dir.root_path())
    dir = dir.parent_path();
  const std::filesystem::space_info s = std::filesystem::space(dir, ec);
  return ec ? INFINITY : static_cast<double>(s.available);
}

const char* kForce = " (--force runs it anyway)";

}  // namespace

double memory_estimate(const CaseSize& size) {
  return kBytesPerGrain * static_cast<double>(size.grains) + size.other_bytes;
}

double machine_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : INFINITY;
}

void check_memory(const CaseSize& size, const std::string& file, const std::string& pointer,
                  const std::string& what) {
  const double need = memory_estimate(size), have = machine_memory();
  if (need > have)
    throw CaseError(file, pointer,
                    what + " need about " + bytes(need) + " of memory, more than this machine's " +
                        bytes(have) + " (estimate: " + number(kBytesPerGrain) + " B per grain" +
                        (size.other_basis.empty() ? "" : ", " + size.other_basis) + ")");
}

RunPlan plan_run(const RunDef& run, double dt, const CaseSize& size, bool force) {
  RunPlan plan;
  const std::string dt_ptr = run.has_time ? "/time/dt" : "/solver/increments";
  const double steps = run.end / dt;
  const double solver_steps = steps * size.substeps;  // the finer solver's
  const std::string dt_text = number(dt) + " s" + (run.dt_auto ? " (chosen by \"auto\")" : "");
  const std::string sub_text =
      size.substeps > 1.0 ? " (" + number(solver_steps) + " with the substeps)" : std::string();
  if (!(dt >= kSmallestStep))
    throw CaseError(run.case_file, dt_ptr, "a step of " + dt_text + " is below the smallest step " +
                                               number(kSmallestStep) + " s (cases/README.md, \"Limits\")");
  if (run.has_time && !(steps >= 10.0))
    throw CaseError(run.case_file, dt_ptr,
                    "a step of " + dt_text + " makes fewer than 10 steps to /time/end " +
                        number(run.end) + " s: a run of fewer steps resolves nothing in time");
  if (!(steps <= kClockSteps))
    throw CaseError(run.case_file, dt_ptr,
                    "a step of " + dt_text + " makes " + number(steps) + " steps to /time/end " +
                        number(run.end) + " s, more than 2^40: the clock t += dt cannot resolve it");
  if (solver_steps > kMaxSteps && !force)
    throw CaseError(run.case_file, dt_ptr,
                    "a step of " + dt_text + " makes " + number(steps) + " steps" + sub_text +
                        " to /time/end " + number(run.end) + " s, above the limit of " +
                        number(kMaxSteps) + kForce);
  plan.output_interval = run.output_interval;
  if (run.output_interval < dt) {
    plan.output_interval = dt;
    plan.notes.push_back("time.output_interval " + number(run.output_interval) +
                         " s is below the step " + number(dt) +
                         " s: rounded up to the step (a frame every step)");
  }
  const std::string out_ptr = "/time/output_interval";
  const double frames = std::floor(run.end / plan.output_interval) + 1.0;
  if (frames - 1.0 > kMaxFrames && !force)
    throw CaseError(run.case_file, out_ptr,
                    "an interval of " + number(plan.output_interval) + " s makes " + number(frames) +
                        " frames, above the limit of " + number(kMaxFrames) +
                        " after the first (the XDMF sidecar lists every frame at each flush)" + kForce);
  // Per frame: position, velocity, angular velocity of every grain; the rest; about 32 scalars.
  const double frame_bytes =
      8.0 * (9.0 * static_cast<double>(size.grains) + size.other_frame_values + 32.0);
  const double file_bytes = frames * frame_bytes;
  const bool writes = !run.output_file.empty();  // "": no result file (--no-output)
  const double space = writes ? free_space(run.output_file) : INFINITY;
  const double limit = std::min(kMaxResultBytes, space);
  if (file_bytes > limit && !force && writes)
    throw CaseError(run.case_file, out_ptr,
                    "an interval of " + number(plan.output_interval) + " s makes " + number(frames) +
                        " frames of " + bytes(frame_bytes) + ", a result file of about " +
                        bytes(file_bytes) + ", above " +
                        (space < kMaxResultBytes ? "the free space " + bytes(space) + " of its folder"
                                                 : "the limit of " + bytes(kMaxResultBytes)) +
                        kForce);
  return plan;
}

}  // namespace io
