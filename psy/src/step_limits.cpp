#include "psy/step_limits.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "psy/time_step.hpp"

namespace psy {

std::string format_text(const char* fmt, ...) {
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string text(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  if (size > 0) std::vsnprintf(text.data(), text.size() + 1, fmt, again);
  va_end(again);
  return text;
}

std::string describe(const StepLimit& l) {
  const char* against = l.unit == "s" ? "dt" : "v_rel";
  return format_text("%s = %.4g %s: %s/limit = %.3g%s; %s", l.name.c_str(), l.limit, l.unit.c_str(),
                against, l.ratio(),
                l.stability ? (l.exceeded() ? ", OVER THE STABILITY LIMIT" : " (stability limit)")
                            : " (resolution)",
                l.formula.c_str());
}

std::string warning(const StepLimit& l) {
  const char* against = l.unit == "s" ? "dt" : "v_rel";
  return format_text("%s = %.4g %s is over the %s limit %.4g %s (ratio %.3g): %s", against, l.value,
                l.unit.c_str(), l.name.c_str(), l.limit, l.unit.c_str(), l.ratio(),
                l.consequence.c_str());
}

double verlet_stability_limit(double xi) { return 2.0 * (std::sqrt(1.0 + xi * xi) - xi); }

double hertz_peak_overlap(const PairProperties& p, double v) {
  return std::pow(15.0 * p.mass * v * v / (16.0 * std::sqrt(p.radius) * p.modulus), 0.4);
}

double hertz_peak_frequency(const PairProperties& p, double v) {
  const double k = 2.0 * std::sqrt(p.radius) * p.modulus * std::sqrt(hertz_peak_overlap(p, v));
  return std::sqrt(k / p.mass);
}

double rayleigh_time(double r, const MaterialDef& m) {
  const double G = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return std::acos(-1.0) * r * std::sqrt(m.density / G) / (0.1631 * m.poisson_ratio + 0.8766);
}

std::vector<StepLimit> granular_step_limits(const SceneDef& def, double dt, const ImpactSpeed& v_rel) {
  std::vector<StepLimit> out;
  if (def.particles.empty()) return out;
  const StiffestPair s = stiffest_pair(def, v_rel);
  if (!s.possible) return out;

  out.push_back({.key = "hertz_contact_time",
                 .name = "Hertz contact time",
                 .formula = format_text("t_c of Eq. (37) for %s at v_rel = %.4g m/s",
                                   s.pair_text.c_str(), s.v_rel),
                 .limit = s.contact_time,
                 .unit = "s",
                 .value = dt,
                 .stability = false,
                 .consequence = {}});

  const double omega = hertz_peak_frequency(s.pair, s.v_rel);
  const double bound = verlet_stability_limit(s.pair.damping_ratio);
  out.push_back(
      {.key = "hertz_stiffness",
       .name = "Hertz stiffness",
       .formula = format_text("omega dt < 2 (sqrt(1 + xi^2) - xi) = %.4g (xi = %.3g) at the peak "
                         "stiffness of that impact, omega = %.4g rad/s (peak overlap %.3g m): "
                         "dt_max = %.3g t_c",
                         bound, s.pair.damping_ratio, omega, hertz_peak_overlap(s.pair, s.v_rel),
                         bound / omega / s.contact_time),
       .limit = bound / omega,
       .unit = "s",
       .value = dt,
       .stability = true,
       .consequence = "explicit velocity-Verlet is unstable at that stiffness: contacts gain "
                      "energy (grains leave faster than they came)"});

  double t_r = std::numeric_limits<double>::infinity();
  std::string which;
  for (const ParticleDef& p : def.particles) {
    const MaterialDef& m = def.materials.at(static_cast<std::size_t>(p.material));
    const double t = rayleigh_time(p.radius, m);
    if (t < t_r) {
      t_r = t;
      which = format_text("pi r sqrt(rho/G) / (0.1631 nu + 0.8766) of grain %s r = %.4g m",
                     m.name.c_str(), p.radius);
    }
  }
  out.push_back({.key = "rayleigh_time",
                 .name = "Rayleigh time",
                 .formula = which,
                 .limit = t_r,
                 .unit = "s",
                 .value = dt,
                 .stability = false,
                 .consequence = {}});
  return out;
}

}  // namespace psy
