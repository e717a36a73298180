// Rayleigh calibration (paper Sect. 6.1): beta = 2 xi / omega_1 and the log-decrement check.
#include "giraffe/damping_calibration.hpp"

#include "giraffe/model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace giraffe {

double rayleigh_beta(double damping_ratio, double omega1) {
  if (!(omega1 > 0.0) || damping_ratio < 0.0) throw std::invalid_argument("rayleigh_beta: needs omega1 > 0, xi >= 0");
  return 2.0 * damping_ratio / omega1;
}

double first_frequency(const ModelDef& def) { return Model(def).natural_frequencies(1).front(); }

double damping_ratio_from_peaks(const std::vector<double>& t, const std::vector<double>& y, double t_from) {
  std::vector<double> peaks;
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    if (t[i] >= t_from && y[i] > 0.0 && y[i] >= y[i - 1] && y[i] > y[i + 1]) peaks.push_back(y[i]);
  if (peaks.size() < 2) throw std::runtime_error("damping_ratio_from_peaks: fewer than two peaks");
  const double d = std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  return d / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + d * d);
}

}  // namespace giraffe
