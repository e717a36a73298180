#include "io/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace io {

Progress::Progress(double end_time, bool quiet)
    : end_(end_time), quiet_(quiet), terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::line(double time, long steps) const {
  const double wall = elapsed();
  const double fraction = end_ > 0.0 ? std::min(1.0, time / end_) : 1.0;
  const double done = end_ > time0_ ? std::min(1.0, (time - time0_) / (end_ - time0_)) : 1.0;
  const double rate = wall > 0.0 ? static_cast<double>(steps - steps0_) / wall : 0.0;
  const double eta = done > 0.0 ? wall * (1.0 - done) / done : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%5.1f %%  t = %.6g s  %ld steps  %.4g steps/s  ETA %.0f s",
                100.0 * fraction, time, steps, rate, eta);
  return buf;
}

void Progress::update(double time, long steps) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const auto period = terminal_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000);
  if (now - last_ < period) return;
  last_ = now;
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K", line(time, steps).c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line(time, steps).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish(long steps, const std::string& output_path, const std::string& status) {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s: %ld steps in %.3f s wall, %s%s\n", status.c_str(), steps, elapsed(),
               output_path.empty() ? "no result file (--no-output)" : "results in ",
               output_path.c_str());
  std::fflush(stderr);
}

}  // namespace io
