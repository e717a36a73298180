#pragma once
// Rayleigh damping calibration of the paper (Sect. 6.1, Figs. 9-10): stiffness-proportional
// damping beta = 2 xi / omega_1 (alpha = 0) from the first bending frequency, verified by the
// logarithmic decrement of the tip history after a triangular impulse.

#include "giraffe/model_def.hpp"

#include <vector>

namespace giraffe {

/// beta [s] giving damping ratio xi in the mode of circular frequency omega1 [rad/s].
double rayleigh_beta(double damping_ratio, double omega1);

/// The model's first natural circular frequency [rad/s] (no damping, current state).
double first_frequency(const ModelDef& def);

/// Damping ratio from the logarithmic decrement of the successive positive peaks of y(t)
/// (about its final mean of zero) after t >= t_from: xi = d / sqrt(4 pi^2 + d^2), d = mean ln(y_k / y_k+1).
/// Throws if fewer than two peaks are found.
double damping_ratio_from_peaks(const std::vector<double>& t, const std::vector<double>& y, double t_from);

}  // namespace giraffe
