#pragma once
// Error-controlled host steps (/time/tolerance; cases/README.md "Error-controlled steps").
//
// Error of a step: the Zienkiewicz & Xie (1991) estimate of giraffe (Model::step_error) at a
// section's surface point, |e_u| + r |e_theta| (r the rod's radius), the largest over the rod
// nodes, over L, the model's size (the diagonal of the rods' reference bounding box):
//   err = max_nodes (|e_u| + r |e_theta|) / L.
// A fixed scale, so that a still rod (e = 0) or one passing through its reference shape cannot
// make it meaningless, as a scale taken from the displacements would. The rotation error is
// weighed by the radius, as it moves the section's material points, and not by 1 rad: the
// rotational equations of a slender rod carry its shear-rotary modes, omega ~ sqrt(k G A / rho I)
// (5e6 rad/s for 6.1's rod), unresolved at any step a run takes and kept undamped by the
// trapezoidal rule; their angular accelerations alone held the step at its minimum after the
// 6.1 impact (error 3e-5 rad per step of 9e-7 s, the displacements' 2e-6 of L).
// Controller (Hairer, Norsett & Wanner, Solving ODE I, Sect. II.4, the elementary controller):
//   h_new = h * min(2, max(0.2, 0.9 (tol / err)^(1/3)))     (local error O(h^3))
// inside [h_min, h_max]; a step with err > 2 tol is rejected and redone with h_new (one that
// exceeds tol by less is kept: the next step is shortened, which costs less than a redo). A
// step at h_min is kept whatever its error (one line says so, once).
// With a grid (coupled runs with grains: psy's fixed step), every step is a whole number of
// grid steps (the DEM substeps of that step), at most h_max / grid.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "giraffe/model.hpp"
#include "psy/state_archive.hpp"

namespace coupling {

class StepControl {
 public:
  static constexpr double kSafety = 0.9, kShrink = 0.2, kGrow = 2.0, kReject = 2.0;

  // grid > 0: steps are multiples of grid (h_min raised to it). Starts at h_max.
  StepControl(double tolerance, double length_scale, double h_max, double h_min, double grid);

  double error(const giraffe::StepError& e) const;
  // The step from t, shortened to end on `stop` (a frame time or the run's end) where the
  // proposed step would pass it or leave a sliver of less than half a step before it. With a
  // grid, t and the result are on it (grid steps counted from 0: `t_grid` the current index).
  double next_end(double t, long t_grid, double stop) const;
  enum class Verdict { keep, redo, keep_at_min };
  // Judges the step [t0, t1] of error `err`: keep it (statistics booked), or redo it with the
  // shortened proposal, or keep it although it is too large because it is at h_min. Either
  // way the proposal for the next try is updated.
  Verdict judge(double t0, double t1, double err);
  // A step that broke a rule beside the error (the grain-rod contact cap of adaptive_step.cpp):
  // redo it at most `h` long (counted as rejected).
  void redo_at(double h);
  // The next step at most `h` long.
  void cap(double h) { h_ = std::min(h_, std::max(h, h_min_)); }
  double proposal() const { return h_; }
  double h_max() const { return h_max_; }
  double grid() const { return grid_; }

  // The line printed before the run, the statistics for the cost line, and the stats/* series.
  std::string describe() const;
  std::string summary() const;
  long accepted() const { return accepted_; }
  long rejected() const { return rejected_; }
  double smallest() const { return accepted_ ? smallest_ : 0.0; }
  double largest() const { return largest_; }
  double mean() const { return accepted_ ? sum_ / static_cast<double>(accepted_) : 0.0; }

  // Restart: the proposal and the statistics (keys under `prefix`).
  void save_state(psy::StateArchive& out, const std::string& prefix) const;
  void restore_state(const psy::StateArchive& in, const std::string& prefix);

 private:
  double tol_, scale_, h_max_, h_min_, grid_;
  double h_;
  long accepted_ = 0, rejected_ = 0;
  double smallest_ = std::numeric_limits<double>::infinity(), largest_ = 0.0, sum_ = 0.0;
};

}  // namespace coupling
