#pragma once
// Timers of the coupled step's costs (CouplingStats): each adds the time of its scope to a sum.
#include <chrono>
#include <ctime>

namespace coupling {

// Adds the wall time of its scope to `total` [s].
class ScopedSeconds {
 public:
  explicit ScopedSeconds(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedSeconds() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedSeconds(const ScopedSeconds&) = delete;
  ScopedSeconds& operator=(const ScopedSeconds&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

// Adds the process CPU time of its scope to `total` [s].
class ScopedCpuSeconds {
 public:
  explicit ScopedCpuSeconds(double& total) : total_(total), start_(std::clock()) {}
  ~ScopedCpuSeconds() { total_ += static_cast<double>(std::clock() - start_) / CLOCKS_PER_SEC; }
  ScopedCpuSeconds(const ScopedCpuSeconds&) = delete;
  ScopedCpuSeconds& operator=(const ScopedCpuSeconds&) = delete;

 private:
  double& total_;
  std::clock_t start_;
};

}  // namespace coupling
