#pragma once
// Progress reporting of a run on stderr: on a terminal one live line (percent, simulated time,
// steps/s, ETA) redrawn at most 5 times a second; otherwise a plain line every 10 s.
#include <chrono>
#include <string>

namespace io {

class Progress {
 public:
  Progress(double end_time, bool quiet);
  void update(double time, long steps);
  // A continued run (--restart) starts at `time` after `steps`: rate and ETA count from there.
  void start_from(double time, long steps) {
    time0_ = time;
    steps0_ = steps;
  }
  // Ends the live line and prints the one-line summary (output_path "": no result file).
  void finish(long steps, const std::string& output_path, const std::string& status);
  double elapsed() const;  // wall seconds since construction

 private:
  std::string line(double time, long steps) const;
  double end_;
  double time0_ = 0.0;
  long steps0_ = 0;
  bool quiet_, terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace io
