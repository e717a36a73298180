#include "psy/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "pair_law.hpp"
#include "psy/pair_properties.hpp"
#include "psy/walls.hpp"

namespace psy {

double hertz_contact_time(double m_eff, double r_eff, double E_eff, double v_rel) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * E_eff * E_eff * v_rel), 0.2);
}

namespace {

double max_wall_speed(const MotionDef& m) {
  switch (m.type) {
    case MotionDef::Type::sine:
      return m.amplitude.norm() * 2.0 * std::numbers::pi * m.frequency;
    case MotionDef::Type::linear:
      return m.velocity.norm();
    case MotionDef::Type::none:
      break;
  }
  return 0.0;
}

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace

ImpactSpeed impact_speed(const SceneDef& def, std::span<const Vec3> other_points, double other_speed) {
  if (def.impact_velocity > 0.0)
    return {def.impact_velocity, format("v_rel = %.4g m/s given in the case", def.impact_velocity)};
  double vmax = other_speed;
  for (const ParticleDef& p : def.particles) vmax = std::max(vmax, p.velocity.norm());
  const std::vector<PlaneWall> walls = expand_walls(def.walls);
  const double g = def.gravity.norm();
  double height = 0.0;
  if (g > 0.0) {
    const Vec3 down = def.gravity / g;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto extend = [&](const Vec3& x) {
      lo = std::min(lo, x.dot(down));
      hi = std::max(hi, x.dot(down));
    };
    for (const ParticleDef& p : def.particles) extend(p.position);
    for (const PlaneWall& w : walls) extend(w.point);
    for (const Vec3& x : other_points) extend(x);
    height = hi - lo;
  }
  double vwall = 0.0;
  for (const PlaneWall& w : walls) vwall = std::max(vwall, max_wall_speed(w.motion));
  const double v_rel = 2.0 * vmax + vwall + std::sqrt(2.0 * g * height);
  if (!(v_rel > 0.0)) return {1.0, "v_rel = 1 m/s assumed (nothing moves initially; set time.impact_velocity)"};
  return {v_rel, format("v_rel = %.4g m/s estimated (2 x %.4g m/s initial + %.4g m/s walls + "
                        "free fall over %.4g m)", v_rel, vmax, vwall, height)};
}

StiffestPair stiffest_pair(const SceneDef& def, const ImpactSpeed& impact) {
  if (def.particles.empty())
    throw std::invalid_argument("/time/dt: \"auto\" (Eq. 37) needs at least one particle; give a number");

  // Smallest radius present per material.
  const std::size_t nm = def.materials.size();
  std::vector<double> r_min(nm, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> count(nm, 0);
  for (const ParticleDef& p : def.particles) {
    r_min.at(p.material) = std::min(r_min[p.material], p.radius);
    ++count[p.material];
  }
  const std::vector<PlaneWall> walls = expand_walls(def.walls);
  const double v_rel = impact.value;

  StiffestPair out;
  out.contact_time = std::numeric_limits<double>::infinity();
  out.v_rel = v_rel;
  out.v_reason = impact.reason;
  auto consider = [&](const PairProperties& p, const std::string& what) {
    const double tc = hertz_contact_time(p.mass, p.radius, p.modulus, v_rel);
    if (tc < out.contact_time) {
      out.contact_time = tc;
      out.pair = p;
      out.pair_text = what;
    }
  };
  // A grain alone in its material meets no grain of it; a single grain without walls meets
  // nothing, and then its copy stands in (so that "auto" still has a scale).
  const bool lone = def.particles.size() == 1 && walls.empty();
  out.possible = !lone;
  auto mass = [&](std::size_t m, double r) {
    return def.materials[m].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  };
  for (std::size_t a = 0; a < nm; ++a) {
    if (!std::isfinite(r_min[a])) continue;
    const MaterialDef& ma = def.materials[a];
    for (std::size_t b = a; b < nm; ++b) {
      if (!std::isfinite(r_min[b]) || (b == a && count[a] < 2 && !lone)) continue;
      const MaterialDef& mb = def.materials[b];
      const double rs = effective_radius(r_min[a], r_min[b]);
      const double ms = effective_mass(mass(a, r_min[a]), mass(b, r_min[b]));
      const double Es = effective_modulus(ma.youngs_modulus, ma.poisson_ratio,
                                          mb.youngs_modulus, mb.poisson_ratio);
      PairProperties pp;
      pp.radius = rs;
      pp.mass = ms;
      pp.modulus = Es;
      pp.damping_ratio = pair_law(def.grain_grain, static_cast<int>(a), static_cast<int>(b), true).first;
      consider(pp, format("grain %s (r = %.4g m) - grain %s (r = %.4g m), E* = %.4g Pa",
                      ma.name.c_str(), r_min[a], mb.name.c_str(), r_min[b], Es));
    }
    for (const PlaneWall& w : walls) {
      const double Es = w.material < 0
                            ? rigid_wall_modulus(ma.youngs_modulus, ma.poisson_ratio)
                            : effective_modulus(ma.youngs_modulus, ma.poisson_ratio,
                                                def.materials.at(w.material).youngs_modulus,
                                                def.materials[w.material].poisson_ratio);
      PairProperties pp;
      pp.radius = r_min[a];
      pp.mass = mass(a, r_min[a]);
      pp.modulus = Es;
      pp.damping_ratio = pair_law(def.grain_wall, static_cast<int>(a), w.material, false).first;
      consider(pp, format("grain %s (r = %.4g m) - wall %d, E* = %.4g Pa", ma.name.c_str(),
                      r_min[a], w.source, Es));
    }
  }
  return out;
}

TimeStepChoice choose_time_step(const SceneDef& def, const ImpactSpeed& v_rel) {
  if (def.dt > 0.0) return {def.dt, format("dt = %.6g s, given in the case", def.dt)};
  const StiffestPair s = stiffest_pair(def, v_rel);
  const double dt = s.contact_time / 20.0;
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(
        format("/time/dt: \"auto\" (Eq. 37) gives t_c = %g s for %s; %s: the material constants "
               "or radii are beyond what a double resolves, give a number",
               s.contact_time, s.pair_text.c_str(), s.v_reason.c_str()));
  return {dt, format("dt = %.6g s = t_c/20, Eq. (37): t_c = %.6g s for %s; %s", dt,
                     s.contact_time, s.pair_text.c_str(), s.v_reason.c_str())};
}

}  // namespace psy
