// Load and motion histories: constant, ramp, triangle, table, sine.
#include "history.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace giraffe {

void validate(const HistoryDef& h, const char* what) {
  const auto fail = [&](const char* msg) { throw std::invalid_argument(std::string(what) + ": history " + msg); };
  switch (h.type) {
    case HistoryType::constant: break;
    case HistoryType::ramp:
      if (!(h.end > h.start)) fail("ramp needs end > start");
      break;
    case HistoryType::triangle:
      if (!(h.start <= h.peak && h.peak <= h.end && h.end > h.start)) fail("triangle needs start <= peak <= end");
      break;
    case HistoryType::table:
      if (h.times.empty() || h.times.size() != h.values.size()) fail("table needs equal, non-empty times/values");
      for (std::size_t k = 1; k < h.times.size(); ++k)
        if (!(h.times[k] > h.times[k - 1])) fail("table times must increase strictly");
      break;
    case HistoryType::sine:
      if (!(h.frequency > 0.0)) fail("sine needs frequency > 0");
      break;
  }
}

double evaluate(const HistoryDef& h, double t) {
  switch (h.type) {
    case HistoryType::constant: return 1.0;
    case HistoryType::ramp: return std::clamp((t - h.start) / (h.end - h.start), 0.0, 1.0);
    case HistoryType::triangle:
      if (t <= h.start || t >= h.end) return 0.0;
      if (t <= h.peak) return h.peak > h.start ? (t - h.start) / (h.peak - h.start) : 1.0;
      return (h.end - t) / (h.end - h.peak);
    case HistoryType::table: {
      if (t <= h.times.front()) return h.values.front();
      if (t >= h.times.back()) return h.values.back();
      const auto it = std::upper_bound(h.times.begin(), h.times.end(), t);
      const std::size_t k = static_cast<std::size_t>(it - h.times.begin());
      const double s = (t - h.times[k - 1]) / (h.times[k] - h.times[k - 1]);
      return (1.0 - s) * h.values[k - 1] + s * h.values[k];
    }
    case HistoryType::sine: return std::sin(2.0 * std::numbers::pi * h.frequency * t + h.phase);
  }
  return 0.0;
}

}  // namespace giraffe
