#include "coupling/resolved_case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "coupling/spacing_check.hpp"
#include "giraffe/rigid_part.hpp"
#include "giraffe/rod_model_choice.hpp"

namespace coupling {

namespace {

// The rods as psy::impact_speed's other bodies: their nodes and fastest initial velocity.
struct RodBodies {
  std::vector<psy::Vec3> nodes;
  double speed = 0.0;
};

RodBodies rod_bodies(const giraffe::ModelDef& rods) {
  RodBodies b;
  for (const giraffe::RodDef& rod : rods.rods) {
    b.nodes.insert(b.nodes.end(), rod.nodes.begin(), rod.nodes.end());
    b.speed = std::max(b.speed, rod.initial_velocity.norm());
  }
  return b;
}

std::string seconds(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

std::string substep_text(const SteppingDef& st) {
  if (st.dem_substeps > 1) return " with " + std::to_string(st.dem_substeps) + " DEM substeps";
  if (st.fem_substeps > 1) return " with " + std::to_string(st.fem_substeps) + " FEM substeps";
  return " (same step for DEM and FEM)";
}

// dem_substeps "auto": the fewest psy steps per host step dt that keep psy's step at or below
// `dem_step`, its own t_c/20 of Eq. (37) (`why`).
int auto_dem_substeps(double dt, double dem_step, const std::string& why, std::vector<std::string>& lines) {
  // A step within 1e-9 of a whole number of DEM steps is that number (dt given as a multiple).
  const int k = std::max(1, static_cast<int>(std::ceil(dt / dem_step * (1.0 - 1e-9))));
  char buf[160];
  std::snprintf(buf, sizeof buf, "coupling.dem_substeps \"auto\": %d, psy's step dt/%d = %.6g s <= %.6g s (", k, k,
                dt / k, dem_step);
  lines.push_back(buf + why + ")");
  return k;
}

// psy's scene, the host step, the DEM substeps and the grain-rod derivations.
void resolve_steps(ResolvedCase& r) {
  const CaseDef& def = r.def;
  SteppingDef& st = r.def.stepping;
  r.dt = def.run.dt;
  if (!def.has_particles) {
    if (def.run.dt_auto)
      throw std::invalid_argument("/time/dt: \"auto\" (Eq. 37) needs grains; give a number for a rod-only case");
    st.dem_substeps_auto = false;  // no grains: nothing to substep
    return;
  }
  const RodBodies rods = rod_bodies(def.rods);
  psy::SceneDef scene = def.scene;
  scene.dt = def.run.dt_auto ? 0.0 : def.run.dt;  // 0: Eq. (37)
  psy::ResolvedScene grains = psy::resolve_scene(scene, rods.nodes, rods.speed);
  if (!def.rods.rods.empty() && !grains.def.particles.empty())
    r.grain_rod = derive_grain_rod(def.grain_rod.value_or(GrainRodContactDef{}), grains.def, def.rods,
                                   grains.impact);
  if (def.run.dt_auto) {
    // Eq. (37) over grain-grain and grain-wall pairs (psy) and grain-rod pairs.
    r.lines.push_back("psy " + grains.dt_reason);
    const double dt_dem = grains.def.dt;
    r.dt = st.fem_substeps > 1 || st.dem_substeps_auto ? dt_dem : dt_dem * st.dem_substeps;
    if (r.grain_rod) r.dt = std::min(r.dt, r.grain_rod->time_step);
    if (st.dem_substeps_auto) {
      st.dem_substeps = auto_dem_substeps(r.dt, dt_dem, grains.dt_reason, r.lines);
      st.dem_substeps_auto = false;
    }
    r.lines.push_back("time.dt \"auto\": host step dt = " + seconds(r.dt) + substep_text(st));
  }
  if (!(r.dt > 0.0)) throw std::invalid_argument("/time/dt: the step must be positive");
  if (st.dem_substeps_auto && !grains.def.particles.empty()) {
    psy::SceneDef eq37 = grains.def;
    eq37.dt = 0.0;
    psy::TimeStepChoice own = psy::choose_time_step(eq37, grains.impact);
    // /time/tolerance: every host step is a whole number of psy steps (step_control.hpp), so
    // psy's step is also the shortest host step: at most the grain-rod pair's Eq. (37) step,
    // that the steps into a grain-rod contact can shrink to what it needs
    if (st.tolerance > 0.0 && r.grain_rod && r.grain_rod->time_step > 0.0 && r.grain_rod->time_step < own.dt) {
      own.dt = r.grain_rod->time_step;
      own.reason = "the grain-rod pair's Eq. (37) step, the shortest host step of /time/tolerance";
    }
    const double min_dt = def.rods.solver.min_dt;
    if (st.tolerance > 0.0 && min_dt > 0.0 && min_dt < own.dt) {
      own.dt = min_dt;
      own.reason = "/solver/min_dt, the shortest host step of /time/tolerance";
    }
    st.dem_substeps = auto_dem_substeps(r.dt, own.dt, own.reason, r.lines);
  }
  st.dem_substeps_auto = false;  // resolved
  grains.def.dt = r.dt / st.dem_substeps;
  r.grains = std::move(grains);
}

void resolve_grain_rod_law(ResolvedCase& r) {
  if (!r.grain_rod) return;
  const GrainRodContactDef law_def = r.def.grain_rod.value_or(GrainRodContactDef{});
  const GrainRodAuto& derived = *r.grain_rod;
  r.lines.insert(r.lines.end(), derived.lines.begin(), derived.lines.end());
  GrainRodLaw& law = r.law;
  law.penalty = derived.penalty;
  law.damping = derived.damping;
  law.friction = law_def.friction;
  law.slip_regularization = law_def.slip_velocity;
  if (!(law.penalty > 0.0 && std::isfinite(law.penalty)))
    throw std::invalid_argument("/contact/grain_rod/penalty: expected a positive finite penalty, found " +
                                std::to_string(law.penalty) + (law_def.penalty_auto ? " (\"auto\", Sect. 6)" : ""));
  if (law.damping < 0.0 || law.friction < 0.0 || !(law.slip_regularization > 0.0))
    throw std::invalid_argument("/contact/grain_rod: damping and friction must be >= 0, slip_velocity > 0");
  double r_min = std::numeric_limits<double>::infinity();
  for (const psy::ParticleDef& p : r.grains->def.particles) r_min = std::min(r_min, p.radius);
  if (law_def.geometry == GrainRodGeometry::surface) {
    r.lines.push_back(
        "grain-rod geometry \"surface\"" + std::string(law_def.geometry_given ? "" : " (the default)") +
        ": a grain touches the tube of the section radius around each element's centreline at its closest point "
        "(one contact per rod and local minimum of the distance; hemispherical caps at free ends), whatever the mesh");
    return;
  }
  r.lines.push_back("grain-rod geometry \"node_spheres\": a sphere of the section radius on every rod node (Sect. 4); "
                    "the contact depends on the node spacing");
  for (std::string& line : describe(check_node_spacing(r.def.rods, r_min))) r.lines.push_back(std::move(line));
}

// What the grains add to every rod part for RodModel "auto" (giraffe::choose_rod_models): the
// weight of all grains (they may all come to rest on one part, as on the sieve screen) and the
// peak force of the heaviest grain striking a rigid rod at v_rel through the penalty spring,
// v sqrt(eps_n m) (Eq. 22; a compliant rod takes less).
giraffe::ExpectedContact expected_contact(const ResolvedCase& r) {
  giraffe::ExpectedContact c;
  if (!r.grains || !r.grain_rod) return c;
  const psy::SceneDef& s = r.grains->def;
  double mass = 0.0, heaviest = 0.0;
  for (const psy::ParticleDef& p : s.particles) {
    const double m = s.materials[static_cast<std::size_t>(p.material)].density * 4.0 / 3.0 * std::numbers::pi *
                     p.radius * p.radius * p.radius;
    mass += m;
    heaviest = std::max(heaviest, m);
  }
  c.weight = mass * s.gravity.norm();
  c.impact_force = r.grains->impact.value * std::sqrt(r.law.penalty * heaviest);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%.3g N of grains resting, %.3g N impact (v_rel %.3g m/s, eps_n %.3g N/m)", c.weight,
                c.impact_force, r.grains->impact.value, r.law.penalty);
  c.source = buf;
  return c;
}

}  // namespace

psy::ImpactSpeed case_impact_speed(const psy::SceneDef& scene, const giraffe::ModelDef& rods) {
  const RodBodies b = rod_bodies(rods);
  return psy::impact_speed(scene, b.nodes, b.speed);
}

ResolvedCase resolve_case(const CaseDef& def) {
  const bool rods = def.has_rods && !def.rods.rods.empty();
  if (!rods && !def.has_particles) throw std::invalid_argument("/: the case has neither particles nor rods");
  ResolvedCase r;
  r.def = def;
  resolve_steps(r);
  resolve_grain_rod_law(r);
  if (rods) {
    const std::vector<std::string> models = giraffe::choose_rod_models(r.def.rods, expected_contact(r));
    r.lines.insert(r.lines.end(), models.begin(), models.end());
    const std::vector<std::string> rigid = giraffe::describe_rigid_parts(r.def.rods);
    r.lines.insert(r.lines.end(), rigid.begin(), rigid.end());
  }
  if (rods && def.rods.solver.newton.reuse_factorization == giraffe::ReuseFactorization::automatic)
    r.lines.push_back(
        def.rods.solver.analysis == giraffe::Analysis::dynamic
            ? "solver.newton.reuse_factorization \"auto\": modified Newton (dynamics: the factorisation is kept "
              "while the residual contracts 5x per iteration; a solve that fails with it is redone with full Newton)"
            : "solver.newton.reuse_factorization \"auto\": full Newton (statics: load increments change the tangent)");
  return r;
}

}  // namespace coupling
