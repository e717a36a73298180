#pragma once
// Prescribed sine motions (walls, supports, load histories) against the step that samples them
// (cases/README.md, "Limits"). A sine of frequency f sampled every dt is aliased above the
// Nyquist rate f_N = 1 / (2 dt): every step sees a different phase and the motion the solver
// follows is not the one given (at 1e9 Hz and 1 mm amplitude the velocity amplitude 2 pi f A is
// 6e6 m/s). Refused above f_N (exit 2); warned about above f_N / 10 (fewer than 20 steps a
// period: the velocity of a sampled sine is off by 1 - sin(pi f dt) / (pi f dt), 0.4 % there).
#include <string>
#include <vector>

#include "psy/scene_def.hpp"

namespace io {

struct PrescribedFrequency {
  std::string pointer;  // of the frequency in the case
  double frequency = 0.0;  // [Hz]
  double dt = 0.0;         // the step of the solver that samples it [s]
};

// The sine motions of the walls of `scene`, sampled by psy's step `dt`.
std::vector<PrescribedFrequency> wall_frequencies(const psy::SceneDef& scene, double dt);

// CaseError at the pointer of the first frequency above its Nyquist rate; a warning line for
// each one above a tenth of it.
std::vector<std::string> check_prescribed_frequencies(const std::vector<PrescribedFrequency>& motions,
                                                      const std::string& file);

}  // namespace io
