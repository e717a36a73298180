// Load and motion histories: constant, ramp, triangle, table, sine.
#include "history.hpp"

#include <algorithm>
#include <cstdio>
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

HistoryRates evaluate_rates(const HistoryDef& h, double t) {
  HistoryRates r;
  r.value = evaluate(h, t);
  // slope of the segment [a, b] when a < t <= b
  const auto slope = [t](double a, double b, double ha, double hb) { return t > a && t <= b ? (hb - ha) / (b - a) : 0.0; };
  switch (h.type) {
    case HistoryType::constant: break;
    case HistoryType::ramp: r.rate = slope(h.start, h.end, 0.0, 1.0); break;
    case HistoryType::triangle:
      r.rate = (h.peak > h.start ? slope(h.start, h.peak, 0.0, 1.0) : 0.0) + slope(h.peak, h.end, 1.0, 0.0);
      break;
    case HistoryType::table:
      for (std::size_t k = 1; k < h.times.size(); ++k)
        r.rate += slope(h.times[k - 1], h.times[k], h.values[k - 1], h.values[k]);
      break;
    case HistoryType::sine: {
      const double w = 2.0 * std::numbers::pi * h.frequency;
      r.rate = w * std::cos(w * t + h.phase);
      r.second = -w * w * r.value;
      break;
    }
  }
  return r;
}

bool same_history(const HistoryDef& a, const HistoryDef& b) {
  return a.type == b.type && a.start == b.start && a.peak == b.peak && a.end == b.end && a.frequency == b.frequency &&
         a.phase == b.phase && a.times == b.times && a.values == b.values;
}

std::string history_text(const HistoryDef& h) {
  char buf[160];
  switch (h.type) {
    case HistoryType::constant: return "1";
    case HistoryType::ramp: std::snprintf(buf, sizeof buf, "ramp(%g s .. %g s)", h.start, h.end); break;
    case HistoryType::triangle: std::snprintf(buf, sizeof buf, "triangle(%g s, %g s, %g s)", h.start, h.peak, h.end); break;
    case HistoryType::table: std::snprintf(buf, sizeof buf, "table(%zu points)", h.times.size()); break;
    case HistoryType::sine:
      if (h.phase == 0.0) std::snprintf(buf, sizeof buf, "sin(2 pi %g t)", h.frequency);
      else std::snprintf(buf, sizeof buf, "sin(2 pi %g t + %g)", h.frequency, h.phase);
      break;
  }
  return buf;
}

}  // namespace giraffe
