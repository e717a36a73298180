#include "coupling/step_control.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace coupling {

StepControl::StepControl(double tolerance, double length_scale, double h_max, double h_min, double grid)
    : tol_(tolerance), scale_(length_scale), h_max_(h_max), h_min_(std::min(h_min, h_max)), grid_(grid),
      h_(h_max) {
  if (!(tol_ > 0.0) || !(scale_ > 0.0) || !(h_max_ > 0.0))
    throw std::invalid_argument("StepControl: tolerance, length scale and largest step must be > 0");
  if (grid_ > 0.0) h_min_ = std::max(h_min_, grid_);
}

double StepControl::error(const giraffe::StepError& e) const {
  return e.surface / scale_;
}

double StepControl::next_end(double t, long t_grid, double stop) const {
  if (grid_ > 0.0) {
    // whole grid steps: the proposal rounded down, the stop to the nearest grid point
    const long most = std::max(1L, static_cast<long>(std::floor(h_max_ / grid_ * (1.0 + 1e-9))));
    long k = std::clamp(static_cast<long>(std::floor(h_ / grid_ * (1.0 + 1e-9))), 1L, most);
    if (std::isfinite(stop)) {
      const long left = static_cast<long>(std::llround(stop / grid_)) - t_grid;
      if (left >= 1 && k >= left) k = left;
      else if (left > k && 2 * left < 3 * k) k = (left + 1) / 2;  // no sliver before the stop
    }
    return static_cast<double>(t_grid + k) * grid_;
  }
  const double left = stop - t;
  if (left <= h_ * (1.0 + 1e-9)) return stop;
  if (left < 1.5 * h_) return t + 0.5 * left;  // no sliver before the stop
  return t + h_;
}

StepControl::Verdict StepControl::judge(double t0, double t1, double err) {
  const double h = t1 - t0;
  const double factor =
      err > 0.0 ? std::clamp(kSafety * std::cbrt(tol_ / err), kShrink, kGrow) : kGrow;
  h_ = std::clamp(h * factor, h_min_, h_max_);
  const bool at_min = h <= h_min_ * (1.0 + 1e-9);
  if (err > kReject * tol_ && !at_min) {
    ++rejected_;
    return Verdict::redo;
  }
  ++accepted_;
  smallest_ = std::min(smallest_, h);
  largest_ = std::max(largest_, h);
  sum_ += h;
  return err > kReject * tol_ ? Verdict::keep_at_min : Verdict::keep;
}

void StepControl::redo_at(double h) {
  ++rejected_;
  h_ = std::clamp(h, h_min_, h_max_);
}

std::string StepControl::describe() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "time.tolerance %.3g: steps from %.4g s (/solver/min_dt%s) to %.4g s (/time/dt) chosen from the "
                "Zienkiewicz-Xie local error of the sections' surface points relative to the model size %.4g m, "
                "h *= 0.9 (tol/err)^(1/3) within [0.2, 2], redone above 2 tol%s",
                tol_, h_min_, grid_ > 0.0 ? " or psy's step" : "", h_max_, scale_,
                grid_ > 0.0 ? "; every step a whole number of psy steps (the DEM substeps follow it)" : "");
  return buf;
}

std::string StepControl::summary() const {
  char buf[240];
  std::snprintf(buf, sizeof buf, "steps (time.tolerance %.3g): %ld kept, %ld rejected, smallest %.4g s, largest %.4g s, mean %.4g s",
                tol_, accepted_, rejected_, smallest(), largest(), mean());
  return buf;
}

void StepControl::save_state(psy::StateArchive& out, const std::string& prefix) const {
  out.put_all(prefix + "reals", std::vector<double>{h_, smallest_, largest_, sum_});
  out.put_integers(prefix + "counts", std::vector<std::int64_t>{accepted_, rejected_});
}

void StepControl::restore_state(const psy::StateArchive& in, const std::string& prefix) {
  std::vector<double> r;
  in.get_all(prefix + "reals", r, 4);
  h_ = r[0], smallest_ = r[1], largest_ = r[2], sum_ = r[3];
  std::vector<std::int64_t> c;
  in.get_integers(prefix + "counts", c, 2);
  accepted_ = static_cast<long>(c[0]), rejected_ = static_cast<long>(c[1]);
}

}  // namespace coupling
