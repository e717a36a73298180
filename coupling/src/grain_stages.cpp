// The grains' stages of the host step (host_stages.hpp): psy's steps in their two halves
// (World::begin_step, finish_step) with the books of the grain-rod work and the drag.
#include <algorithm>
#include <cmath>
#include <utility>

#include "coupling/host_stages.hpp"
#include "io/grain_health.hpp"
#include "scoped_seconds.hpp"

namespace coupling {

namespace {

// Eq. (4): c_F |v - v_F|^2 summed over grains [W]; psy takes the drag trapezoidally (implicit
// closing half-kick), so the trapezoidal rule on this power is its discrete dissipation.
double drag_power(const psy::SceneDef& scene, GrainSide& grains) {
  const double c = scene.drag;
  if (c == 0.0) return 0.0;
  grains.world->snapshot_field(&psy::ParticleStore::velocity, grains.velocity);
  double P = 0.0;
  for (const Eigen::Vector3d& v : grains.velocity) P += c * (v - scene.fluid_velocity).squaredNorm();
  return P;
}

// psy's step begins (opening kick and drift): the grains before and after the drift.
void begin_psy_step(const CoupledSetup& setup, GrainSide& grains, CouplingStats& stats) {
  psy::World& world = *grains.world;
  world.snapshot_field(&psy::ParticleStore::position, grains.x_before);
  grains.drag_power_before = drag_power(setup.def.scene, grains);
  {
    const ScopedSeconds timer(stats.dem_seconds);
    world.begin_step();
  }
  world.snapshot_field(&psy::ParticleStore::position, grains.x_after);
  world.snapshot_field(&psy::ParticleStore::angular_velocity, grains.omega);  // omega_{n+1/2}
  const double h = world.dt();
  grains.rotation.resize(grains.omega.size());
  for (std::size_t i = 0; i < grains.omega.size(); ++i) grains.rotation[i] = h * grains.omega[i];
}

// psy's step ends with the grain-rod loads `loads` (which then become last_applied), booking
// their work and the drag's.
void finish_psy_step(const HostStep& step, const CoupledSetup& setup, const GrainLoads& loads, GrainSide& grains,
                     GrainLoads& last_applied, CouplingStats& stats) {
  psy::World& world = *grains.world;
  {
    const ScopedSeconds timer(stats.dem_seconds);
    world.finish_step(loads.force, loads.moment);
  }
  GrainBooks& books = grains.books;
  books.drag_dissipated += 0.5 * world.dt() * (grains.drag_power_before + drag_power(setup.def.scene, grains));
  // trapezoidal work of the grain-rod loads: last_applied at the step's start, loads at its end
  for (std::size_t i = 0; i < grains.x_after.size(); ++i)
    books.work_of_rods +=
        0.5 * (last_applied.force[i] + loads.force[i]).dot(grains.x_after[i] - grains.x_before[i]) +
        0.5 * (last_applied.moment[i] + loads.moment[i]).dot(grains.rotation[i]);
  last_applied = loads;
  io::check_grains(world, step.number, step.t0 + setup.dt);  // psy's own run's check, of the host step
}

// A DEM substep ending theta host steps after t0 (theta in units of the previous host step:
// the reactions' extrapolation). The reaction at its end is extrapolated linearly from the last
// two FEM steps (the rods are solved for the step's end only): a contact that has just started
// (no previous reaction) holds its reaction; an extrapolation that would reverse it ends at zero.
void dem_substep(const HostStep& step, const CoupledSetup& setup, double theta, GrainSide& grains,
                 GrainRodReactions& reactions, CouplingStats& stats) {
  const auto extrapolate = [theta](const Eigen::Vector3d& now, const Eigen::Vector3d& before) {
    if (now.squaredNorm() == 0.0 || before.squaredNorm() == 0.0) return Eigen::Vector3d(now);
    const Eigen::Vector3d f = now + theta * (now - before);
    return f.dot(now) > 0.0 ? f : Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  const GrainLoads& now = reactions.at_step_start;
  const GrainLoads& before = reactions.at_previous_step_start;
  GrainLoads& sub = reactions.at_substep_end;
  for (std::size_t i = 0; i < now.force.size(); ++i) {
    sub.force[i] = extrapolate(now.force[i], before.force[i]);
    sub.moment[i] = extrapolate(now.moment[i], before.moment[i]);
  }
  begin_psy_step(setup, grains, stats);
  finish_psy_step(step, setup, sub, grains, reactions.last_applied, stats);
}

}  // namespace

void take_dem_substeps(const HostStep& step, const CoupledSetup& setup, GrainSide& grains,
                       GrainRodReactions& reactions, CouplingStats& stats) {
  const psy::World& world = *grains.world;
  world.snapshot_field(&psy::ParticleStore::position, grains.x_start);
  if (step.adaptive) {
    // as many psy steps as fit: the substeps follow the host step (step_control.hpp); the
    // extrapolation of the reactions runs over the previous host step
    const long n = std::max(1L, static_cast<long>(std::llround((step.t1 - step.t0) / world.dt())));
    for (long k = 1; k < n; ++k)
      dem_substep(step, setup, step.previous_h > 0.0 ? static_cast<double>(k) * world.dt() / step.previous_h : 0.0,
                  grains, reactions, stats);
  } else {
    for (int k = 1; k < setup.dem_substeps; ++k)
      dem_substep(step, setup, static_cast<double>(k) / setup.dem_substeps, grains, reactions, stats);
  }
}

void drift_grains(const CoupledSetup& setup, GrainSide& grains, CouplingStats& stats) {
  begin_psy_step(setup, grains, stats);
  grains.x_end = grains.x_after;  // x(t1): psy's drift of its last (sub)step
}

void close_grain_step(const HostStep& step, const CoupledSetup& setup, GrainSide& grains,
                      GrainRodReactions& reactions, CouplingStats& stats) {
  finish_psy_step(step, setup, reactions.at_step_end, grains, reactions.last_applied, stats);
  std::swap(reactions.at_previous_step_start, reactions.at_step_start);
  reactions.at_step_start = reactions.at_step_end;
}

}  // namespace coupling
