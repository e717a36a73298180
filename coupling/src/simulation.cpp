#include "coupling/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include "coupling/auto_parameters.hpp"
#include "coupling/coupled_simulation.hpp"
#include "coupling/spacing_check.hpp"
#include "coupling/stability_report.hpp"

namespace coupling {

namespace {

void say(bool quiet, const std::string& line) {
  if (!quiet) std::cerr << "coupling: " << line << "\n";
}

std::string seconds(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

std::unique_ptr<psy::io::Simulation> build(const CaseDef& def, bool quiet) {
  const bool rods = def.has_rods && !def.rods.rods.empty();
  const bool grains = def.has_particles;
  if (!rods && !grains) throw std::invalid_argument("/: the case has neither particles nor rods");
  const SteppingDef& st = def.stepping;
  if (st.dem_substeps < 1 || st.fem_substeps < 1 || (st.dem_substeps > 1 && st.fem_substeps > 1))
    throw std::invalid_argument("/coupling: dem_substeps and fem_substeps must be >= 1, at most one > 1");
  const GrainRodContactDef law_def = def.grain_rod.value_or(GrainRodContactDef{});

  double dt = def.run.dt;
  std::unique_ptr<psy::World> world;
  GrainRodAuto derived;
  bool have_derived = false;
  if (grains) {
    psy::SceneDef scene = def.scene;
    if (def.run.dt_auto) {
      // Eq. (37) over grain-grain and grain-wall pairs (psy) and grain-rod pairs (here).
      scene.dt = 0.0;
      const psy::World probe(scene);
      say(quiet, "psy " + probe.dt_reason());
      scene = probe.definition();  // generated grains are now in the list
      double dt_dem = probe.dt();
      dt = st.fem_substeps > 1 ? dt_dem : dt_dem * st.dem_substeps;
      if (rods) {
        derived = derive_grain_rod(law_def, scene, scene.particles, def.rods);
        have_derived = true;
        dt = std::min(dt, derived.time_step);
      }
      say(quiet, "time.dt \"auto\": host step dt = " + seconds(dt) +
                     (st.dem_substeps > 1 ? " with " + std::to_string(st.dem_substeps) + " DEM substeps"
                      : st.fem_substeps > 1 ? " with " + std::to_string(st.fem_substeps) + " FEM substeps"
                                            : std::string(" (same step for DEM and FEM)")));
    }
    if (!(dt > 0.0)) throw std::invalid_argument("/time/dt: the step must be positive");
    scene.dt = dt / st.dem_substeps;
    world = std::make_unique<psy::World>(scene);
    if (rods && !have_derived && !world->definition().particles.empty()) {
      derived = derive_grain_rod(law_def, world->definition(), world->definition().particles, def.rods);
      have_derived = true;
    }
  } else if (def.run.dt_auto) {
    throw std::invalid_argument("/time/dt: \"auto\" (Eq. 37) needs grains; give a number for a rod-only case");
  }
  if (!(dt > 0.0)) throw std::invalid_argument("/time/dt: the step must be positive");

  GrainRodLaw law;
  if (have_derived && world->particles().size() > 0) {
    for (const std::string& line : derived.lines) say(quiet, line);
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
    for (double r : world->particles().radius) r_min = std::min(r_min, r);
    for (const SpacingFinding& f : check_node_spacing(def.rods, r_min)) say(quiet, describe(f));
  }
  if (rods && def.rods.solver.newton.reuse_factorization == giraffe::ReuseFactorization::automatic)
    say(quiet, def.rods.solver.analysis == giraffe::Analysis::dynamic
                   ? "solver.newton.reuse_factorization \"auto\": modified Newton (dynamics: the factorisation is kept "
                     "while the residual contracts 5x per iteration; a solve that fails with it is redone with full Newton)"
                   : "solver.newton.reuse_factorization \"auto\": full Newton (statics: load increments change the tangent)");
  auto sim = std::make_unique<CoupledSimulation>(def, std::move(world), law, dt, quiet);
  sim->set_step_limits(coupled_step_limits(def, *sim, law, have_derived ? &derived : nullptr));
  return sim;
}

}  // namespace

std::unique_ptr<psy::io::Simulation> make_simulation(const CaseDef& def, bool quiet) {
  return build(def, quiet);
}

}  // namespace coupling
