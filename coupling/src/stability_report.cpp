#include "coupling/stability_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "giraffe/model.hpp"

namespace coupling {

namespace {

// The grain-rod penalty spring and the pass-through speeds (the header's "grain-rod").
void add_grain_rod_limits(const ResolvedCase& setup, const psy::World& world, double dt,
                          std::vector<psy::StepLimit>& out) {
  const CaseDef& def = setup.def;
  const GrainRodLaw& law = setup.law;
  const GrainRodAuto* derived = &*setup.grain_rod;
  // one contact per rod on the surface; on the node spheres a grain may press several, each
  // with eps_n, so these limits hold for the first sphere it meets
  const bool on_nodes = def.grain_rod && def.grain_rod->geometry == GrainRodGeometry::node_spheres;
  // Smallest grain of each material against every rod (the pairs of Eq. 37 in
  // derive_grain_rod).
  const psy::SceneDef& scene = world.definition();
  std::vector<double> r_min(scene.materials.size(), std::numeric_limits<double>::infinity());
  for (const psy::ParticleDef& g : scene.particles)
    r_min.at(static_cast<std::size_t>(g.material)) = std::min(r_min[g.material], g.radius);
  double spring = std::numeric_limits<double>::infinity(), pass = spring, axis = spring;
  std::string spring_pair, pass_pair;
  for (std::size_t m = 0; m < r_min.size(); ++m) {
    if (!std::isfinite(r_min[m])) continue;
    const psy::MaterialDef& gm = scene.materials[m];
    const double mass = gm.density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[m], 3);
    for (int r = 0; r < static_cast<int>(def.rods.rods.size()); ++r) {
      const RodSphere rod = rod_sphere(def.rods, r);
      const double m_eff = psy::effective_mass(mass, rod.element_mass);
      const double omega = std::sqrt(law.penalty / m_eff);
      const double zeta = law.damping / (2.0 * std::sqrt(law.penalty * m_eff));
      const std::string which = psy::format_text("grain %s r = %.4g m - rod \"%s\" (R = %.4g m), m* = %.4g kg",
                                       gm.name.c_str(), r_min[m],
                                       def.rods.rods[static_cast<std::size_t>(r)].name.c_str(),
                                       rod.radius, m_eff);
      const double t = psy::verlet_stability_limit(zeta) / omega;
      if (t < spring) {
        spring = t;
        spring_pair = psy::format_text("%s, zeta = %.3g", which.c_str(), zeta);
      }
      if (rod.radius * omega < pass) {
        pass = rod.radius * omega;
        axis = (rod.radius + r_min[m]) * omega;
        pass_pair = which;
      }
    }
  }
  out.push_back({.key = "grain_rod_spring",
                 .name = "grain-rod penalty spring",
                 .formula = psy::format_text("omega dt < 2 (sqrt(1 + zeta^2) - zeta), omega = sqrt(eps_n/m*), "
                                   "eps_n = %.4g N/m, %s; undamped 2 sqrt(m*/eps_n)",
                                   law.penalty, spring_pair.c_str()),
                 .limit = spring,
                 .unit = "s",
                 .value = dt,
                 .stability = true,
                 .consequence = "the explicit grain update on the penalty spring is unstable: "
                                "grain-rod contacts gain energy"});
  // Both compared with v_rel of Eq. (37).
  const auto speed_limit = [&](const char* key, const char* name, std::string formula, double limit,
                               bool stability, std::string consequence) {
    return psy::StepLimit{.key = key, .name = name, .formula = std::move(formula), .limit = limit,
                          .unit = "m/s", .value = derived->v_rel, .stability = stability,
                          .consequence = std::move(consequence)};
  };
  out.push_back(speed_limit("pass_through", "grain-rod pass-through speed",
                            psy::format_text("1/2 m* v^2 = 1/2 eps_n (R_rod + r)^2: the grain's centre "
                                             "reaches the axis of a head-on hit on %s, %s; %s",
                                             on_nodes ? "a node" : "the rod", pass_pair.c_str(),
                                             derived->v_reason.c_str()),
                            axis, true,
                            "grains can pass through the rods (counted in /stats/pass_through); "
                            "raise /contact/grain_rod/penalty"));
  out.push_back(speed_limit("rod_radius_penetration", "grain-rod penetration of a rod radius",
                            psy::format_text("1/2 m* v^2 = 1/2 eps_n R_rod^2: the peak penetration reaches "
                                             "the rod radius (the grain's surface reaches the axis) for %s",
                                             pass_pair.c_str()),
                            pass, false, {}));
}

// The rods' axial transit time against the FEM step (the header's "rods").
void add_rod_limits(const ResolvedCase& setup, double dt, double transit, std::vector<psy::StepLimit>& out) {
  const CaseDef& def = setup.def;
  if (std::isfinite(transit)) {
    const giraffe::NewmarkDef& nm = def.rods.solver.newmark;
    const std::string scheme =
        nm.rho_inf ? psy::format_text("generalized-alpha rho_inf = %.3g", *nm.rho_inf)
                   : std::string("trapezoidal Newmark (no numerical damping: unresolved high "
                                 "frequencies of a nonlinear rod may gain energy, Simo, Tarnow & "
                                 "Doblare 1995)");
    // the automatic predictor's choice (giraffe stepper.cpp, Model::Impl::extrapolate)
    const double step = dt / def.stepping.fem_substeps;
    const std::string start =
        def.rods.solver.predictor != giraffe::Predictor::automatic ? std::string()
        : giraffe::automatic_predictor_extrapolates(step, transit)
            ? psy::format_text("; predictor \"auto\": Newton starts from u + h v + h^2 a/2 (dt below %g transits)",
                               giraffe::kExtrapolationTransits)
            : psy::format_text("; predictor \"auto\": Newton starts from the translation the supports share, zero "
                               "where they only hold (dt at or above %g transits: extrapolated high modes would "
                               "cut steps back)", giraffe::kExtrapolationTransits);
    out.push_back({.key = "rod_axial_transit",
                   .name = "rod axial transit time",
                   .formula = psy::format_text("l sqrt(rho/E) over the shortest node spacing; %s%s", scheme.c_str(), start.c_str()),
                   .limit = transit,
                   .unit = "s",
                   .value = step,
                   .stability = false,
                   .consequence = nm.rho_inf ? std::string()
                                             : std::string("without numerical damping the "
                                                           "unresolved modes of a nonlinear rod "
                                                           "can gain energy (Simo, Tarnow & "
                                                           "Doblare 1995): set "
                                                           "/solver/newmark/rho_inf "
                                                           "(generalized-alpha) or decrease "
                                                           "time.dt")});
  }
}

}  // namespace

std::vector<psy::StepLimit> coupled_step_limits(const ResolvedCase& setup, const HostSteps& host) {
  std::vector<psy::StepLimit> out;
  if (setup.def.rods.solver.analysis == giraffe::Analysis::static_analysis && host.rod_groups > 0)
    return out;
  const bool grains = host.world && host.world->particles_as_stored().size() > 0;
  if (grains) out = psy::granular_step_limits(host.world->definition(), host.world->dt(), host.world->impact_speed());
  if (setup.grain_rod && grains && host.rod_groups > 0) add_grain_rod_limits(setup, *host.world, host.dt, out);
  add_rod_limits(setup, host.dt, host.rod_transit, out);
  return out;
}

}  // namespace coupling
