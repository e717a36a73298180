#include "coupling/auto_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "psy/time_step.hpp"

namespace coupling {

namespace {

template <class... A>
std::string format(const char* fmt, A... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

double rod_length(const giraffe::RodDef& rod) {
  double l = 0.0;
  for (std::size_t i = 1; i < rod.nodes.size(); ++i) l += (rod.nodes[i] - rod.nodes[i - 1]).norm();
  return l;
}

}  // namespace

double hertz_secant_penalty(const psy::PairProperties& p, double fraction) {
  const double delta = fraction * p.radius;
  // F = 4/3 sqrt(r*) E* delta^(3/2)  ->  F / delta  [N/m]
  return 4.0 / 3.0 * std::sqrt(p.radius) * p.modulus * std::sqrt(delta);
}

double hertz_typical_damping(const psy::PairProperties& p, double xi, double fraction) {
  const double delta = fraction * p.radius;
  return 2.0 * xi * std::sqrt(2.0 * std::sqrt(p.radius) * p.modulus * p.mass) *
         std::pow(delta, 0.25);  // Eq. (10) [N s/m]
}

RodSphere rod_sphere(const giraffe::ModelDef& rods, int index) {
  const giraffe::RodDef& rod = rods.rods.at(static_cast<std::size_t>(index));
  RodSphere s;
  const int per = rod.element == giraffe::ElementType::linear ? 1 : 2;
  const int elements = std::max(1, (static_cast<int>(rod.nodes.size()) - 1) / per);
  const double element_length = rod_length(rod) / elements;
  if (rod.section) {
    s.radius = rod.section->radius;
    s.element_mass = rod.section->rhoA * element_length;
  } else {
    const giraffe::MaterialDef& m = rods.materials.at(static_cast<std::size_t>(rod.material));
    s.radius = 0.5 * rod.diameter;
    s.element_mass = m.density * std::numbers::pi * s.radius * s.radius * element_length;
    s.modulus = m.youngs_modulus;
    s.poisson = m.poisson_ratio;
  }
  return s;
}

psy::PairProperties grain_rod_pair(double grain_radius, double grain_mass,
                                   const psy::MaterialDef& gm, const RodSphere& rod) {
  psy::PairProperties p;
  p.radius = psy::effective_radius(grain_radius, rod.radius);
  p.mass = psy::effective_mass(grain_mass, rod.element_mass);
  p.modulus = rod.modulus > 0.0 ? psy::effective_modulus(gm.youngs_modulus, gm.poisson_ratio,
                                                         rod.modulus, rod.poisson)
                                : psy::rigid_wall_modulus(gm.youngs_modulus, gm.poisson_ratio);
  return p;
}

GrainRodAuto derive_grain_rod(const GrainRodContactDef& law, const psy::SceneDef& scene,
                              const giraffe::ModelDef& rods, const psy::ImpactSpeed& impact) {
  const std::vector<psy::ParticleDef>& grains = scene.particles;
  if (grains.empty() || rods.rods.empty())
    throw std::runtime_error("grain-rod \"auto\" parameters need at least one grain and one rod");
  GrainRodAuto out;

  // Typical grain: the mean radius, with the first grain's material.
  double r_mean = 0.0;
  for (const psy::ParticleDef& g : grains) r_mean += g.radius;
  r_mean /= static_cast<double>(grains.size());
  const int typical_material = grains.front().material;
  const psy::MaterialDef& tm = scene.materials.at(static_cast<std::size_t>(typical_material));
  const double m_typical = sphere_mass(tm.density, r_mean);

  // epsilon_n and c_n: the stiffest rod against the typical grain.
  int stiffest = 0;
  double k_best = -1.0;
  for (int r = 0; r < static_cast<int>(rods.rods.size()); ++r) {
    const double k = hertz_secant_penalty(grain_rod_pair(r_mean, m_typical, tm, rod_sphere(rods, r)));
    if (k > k_best) {
      k_best = k;
      stiffest = r;
    }
  }
  const RodSphere rs = rod_sphere(rods, stiffest);
  const psy::PairProperties typical = grain_rod_pair(r_mean, m_typical, tm, rs);
  const std::string rigid_note = rs.modulus > 0.0 ? "" : " (rod given by section constants: rigid)";
  out.penalty = law.penalty_auto ? k_best : law.penalty;
  if (law.penalty_auto)
    out.lines.push_back(format(
        "grain-rod epsilon_n = %.4g N/m (\"auto\", Sect. 6): secant of Eq. (7) at 5 %% of r* = %.4g m "
        "for grain %s r = %.4g m - rod \"%s\" r = %.4g m, E* = %.4g Pa%s",
        out.penalty, typical.radius, tm.name.c_str(), r_mean,
        rods.rods[static_cast<std::size_t>(stiffest)].name.c_str(), rs.radius, typical.modulus,
        rigid_note.c_str()));
  out.damping = law.damping_auto ? hertz_typical_damping(typical, law.damping_ratio) : law.damping;
  if (law.damping_auto)
    out.lines.push_back(format(
        "grain-rod c_n = %.4g N s/m (\"auto\", Sect. 6): Eq. (10) with xi = %.3g at 5 %% of r*, "
        "m* = %.4g kg (grain %.4g kg, rod element %.4g kg)",
        out.damping, law.damping_ratio, typical.mass, m_typical, rs.element_mass));

  // Eq. (37) over grain-rod pairs: smallest grain of each material against every rod.
  std::vector<double> r_min(scene.materials.size(), std::numeric_limits<double>::infinity());
  for (const psy::ParticleDef& g : grains)
    r_min.at(static_cast<std::size_t>(g.material)) = std::min(r_min[g.material], g.radius);
  const double v_rel = impact.value;
  double tc = std::numeric_limits<double>::infinity();
  std::string which;
  for (std::size_t m = 0; m < r_min.size(); ++m) {
    if (!std::isfinite(r_min[m])) continue;
    const psy::MaterialDef& gm = scene.materials[m];
    for (int r = 0; r < static_cast<int>(rods.rods.size()); ++r) {
      const psy::PairProperties p =
          grain_rod_pair(r_min[m], sphere_mass(gm.density, r_min[m]), gm, rod_sphere(rods, r));
      const double t = psy::hertz_contact_time(p.mass, p.radius, p.modulus, v_rel);
      if (t < tc) {
        tc = t;
        which = format("grain %s r = %.4g m - rod \"%s\"", gm.name.c_str(), r_min[m],
                       rods.rods[static_cast<std::size_t>(r)].name.c_str());
      }
    }
  }
  out.time_step = tc / 20.0;
  out.v_rel = v_rel;
  out.v_reason = impact.reason;
  out.lines.push_back(format(
      "grain-rod Eq. (37): t_c = %.4g s for %s, %s -> dt <= %.4g s; the linear "
      "penalty spring's own contact time pi sqrt(m*/eps_n) = %.4g s",
      tc, which.c_str(), impact.reason.c_str(), out.time_step,
      std::numbers::pi * std::sqrt(typical.mass / out.penalty)));
  return out;
}

}  // namespace coupling
