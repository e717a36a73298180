#pragma once
// Newmark / generalized-alpha constants (FORMULATION.md §8; Chung & Hulbert 1993 in the
// Arnold & Bruls 2007 form: Newmark formulas on pseudo-accelerations a, with
// (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) acc_{n+1} + alpha_f acc_n).

#include "giraffe/model_def.hpp"

#include <Eigen/Core>

namespace giraffe {

struct NewmarkCoefficients {
  double beta = 0.25, gamma = 0.5, alpha_m = 0.0, alpha_f = 0.0;
  double a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, a6 = 0;  ///< FORMULATION.md §8 constants
  double c1 = 1.0;  ///< d acc / d a = (1 - alpha_m) / (1 - alpha_f)

  /// Increment form: for a field with velocity v, pseudo-acceleration ah and acceleration acc at n,
  /// v_{n+1} = a4 D + v_pred, acc_{n+1} = c1 a1 D + acc_pred, ah_{n+1} = a1 D - a2 v - a3 ah.
  Eigen::Vector3d v_pred(const Eigen::Vector3d& v, const Eigen::Vector3d& ah) const { return a5 * v + a6 * ah; }
  Eigen::Vector3d acc_pred(const Eigen::Vector3d& v, const Eigen::Vector3d& ah, const Eigen::Vector3d& acc) const {
    return c1 * (-a2 * v - a3 * ah) + (alpha_m * ah - alpha_f * acc) / (1.0 - alpha_f);
  }
};

/// Constants for a step dt; rho_inf, when set, gives alpha_m, alpha_f, gamma, beta.
NewmarkCoefficients newmark_coefficients(const NewmarkDef& def, double dt);

}  // namespace giraffe
