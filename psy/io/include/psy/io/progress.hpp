#pragma once
// Progress reporting of a run on stderr: on a terminal one live line (percent, simulated time,
// steps/s, ETA) redrawn at most 5 times a second; otherwise a plain line every 10 s.
#include <chrono>
#include <string>

namespace psy::io {

class Progress {
 public:
  Progress(double end_time, bool quiet);
  void update(double time, long steps);
  // Ends the live line and prints the one-line summary.
  void finish(long steps, const std::string& output_path, const std::string& status);
  double elapsed() const;  // wall seconds since construction

 private:
  std::string line(double time, long steps) const;
  double end_;
  bool quiet_, terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace psy::io
