// Newmark and generalized-alpha constants (FORMULATION.md §8).
#include "newmark.hpp"

#include <stdexcept>

namespace giraffe {

NewmarkCoefficients newmark_coefficients(const NewmarkDef& def, double dt) {
  NewmarkCoefficients c;
  if (def.rho_inf) {
    const double r = *def.rho_inf;
    if (r < 0.0 || r > 1.0) throw std::invalid_argument("newmark: rho_inf must be in [0, 1]");
    c.alpha_m = (2.0 * r - 1.0) / (r + 1.0);
    c.alpha_f = r / (r + 1.0);
    c.gamma = 0.5 - c.alpha_m + c.alpha_f;
    c.beta = 0.25 * (1.0 - c.alpha_m + c.alpha_f) * (1.0 - c.alpha_m + c.alpha_f);
  } else {
    c.beta = def.beta;
    c.gamma = def.gamma;
  }
  if (!(c.beta > 0.0) || !(c.gamma >= 0.5) || !(dt > 0.0))
    throw std::invalid_argument("newmark: needs beta > 0, gamma >= 1/2, dt > 0");
  c.a1 = 1.0 / (c.beta * dt * dt);
  c.a2 = 1.0 / (c.beta * dt);
  c.a3 = 1.0 / (2.0 * c.beta) - 1.0;
  c.a4 = c.gamma / (c.beta * dt);
  c.a5 = 1.0 - c.gamma / c.beta;
  c.a6 = dt * (1.0 - c.gamma / (2.0 * c.beta));
  c.c1 = (1.0 - c.alpha_m) / (1.0 - c.alpha_f);
  return c;
}

}  // namespace giraffe
