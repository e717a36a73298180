// Remark 3's substepping on example 6.1 (elastic): with dem_substeps = 4 the rods take host
// steps of 4 dt_DEM while psy keeps dt_DEM; with fem_substeps = 4 giraffe takes 4 steps of
// dt_host / 4 per DEM step. Both are compared with the single-rate run at the finer step.
#include <catch2/catch.hpp>

#include <cmath>

#include "coupling/coupled_simulation.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/simulation.hpp"
#include "coupling_cases.hpp"

namespace {

struct Outcome {
  Eigen::Vector3d grain_velocity;  // at the end [m/s]
  double tip_peak = 0.0;           // largest |y| of the rod tip [m]
  double worst_energy = 0.0;       // max |E - E0| / E0
};

Outcome run(double dt, int dem_substeps, int fem_substeps, double end) {
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(dt, end);
  c.stepping.dem_substeps = dem_substeps;
  c.stepping.fem_substeps = fem_substeps;
  const auto sim = coupling::make_simulation(c, true);
  const double e0 = sim->energy().total();
  const int tip = sim->rod_node_count() - 1;
  Outcome o;
  while (sim->time() < end - 0.5 * dt) {
    sim->advance();
    o.worst_energy = std::max(o.worst_energy, std::abs(sim->energy().total() - e0) / e0);
    o.tip_peak = std::max(o.tip_peak, std::abs(sim->rod_position(tip).y()));
  }
  o.grain_velocity = sim->world()->particle_snapshot().velocity[0];
  return o;
}

}  // namespace

// Both options hold one side's coupling load over a host step H (the grain's reaction over the
// DEM substeps; the rods see the grain on a straight path over the FEM substeps): their error
// against the single-rate run at the fine step grows with H. Asserted: it shrinks at least 1.6x
// when H halves. Measured (end 2 ms: impact, rebound, the grain gone; fine step 1e-6 s):
//                          max |E - E0| / E0     rebound v_y [m/s]   tip peak |y| [mm]
//   single rate, 1e-6 s    1.9e-3                44.02               10.17
//   dem_substeps 2 / 4     5.8e-2 / 2.0e-1       46.40 / 50.26       10.36 / 10.71
//   fem_substeps 2 / 4     5.1e-3 / 2.0e-2       44.07 / 44.43       10.15 / 10.09
// i.e. ~H^2; dem_substeps = 4 is far from the dt/4 result here (a 61 us contact resolved in 15
// host steps), fem_substeps = 4 within 1 %.
TEST_CASE("dem_substeps and fem_substeps converge to the single-rate run", "[coupling][substeps]") {
  const double end = 2e-3;
  const Outcome fine = run(1e-6, 1, 1, end);
  const Outcome dem2 = run(2e-6, 2, 1, end), dem4 = run(4e-6, 4, 1, end);
  const Outcome fem2 = run(2e-6, 1, 2, end), fem4 = run(4e-6, 1, 4, end);
  auto dv = [&](const Outcome& o) { return (o.grain_velocity - fine.grain_velocity).norm(); };
  INFO("energy error: fine " << fine.worst_energy << ", dem " << dem2.worst_energy << " / "
                             << dem4.worst_energy << ", fem " << fem2.worst_energy << " / "
                             << fem4.worst_energy);
  INFO("rebound v_y: fine " << fine.grain_velocity.y() << ", dem " << dem2.grain_velocity.y()
                            << " / " << dem4.grain_velocity.y() << ", fem "
                            << fem2.grain_velocity.y() << " / " << fem4.grain_velocity.y());
  INFO("tip peak: fine " << fine.tip_peak << ", dem " << dem2.tip_peak << " / " << dem4.tip_peak
                         << ", fem " << fem2.tip_peak << " / " << fem4.tip_peak);
  CHECK(fine.grain_velocity.y() > 10.0);  // thrown back
  CHECK(fine.worst_energy < 3e-3);
  // the extrapolated reaction inside the FEM step (holding it gave 0.058 and 0.20)
  CHECK(dem2.worst_energy < 2e-2);
  CHECK(dem4.worst_energy < 1e-1);
  for (const auto* pair : {&dem2, &fem2}) {
    const Outcome& half = *pair;
    const Outcome& full = pair == &dem2 ? dem4 : fem4;
    CHECK(half.worst_energy * 1.6 < full.worst_energy);  // first order: 2x for 2x H
    CHECK(dv(half) * 1.6 < dv(full));
    CHECK(std::abs(half.tip_peak - fine.tip_peak) < 5e-2 * fine.tip_peak);
  }
}

// dem_substeps "auto": the fewest psy steps per host step that keep psy's step at or below its
// own t_c/20 of Eq. (37) (6.1's grain alone: its Eq. 37 pair is the grain and a copy of it).
TEST_CASE("dem_substeps \"auto\" keeps psy's step at or below its Eq. (37) step", "[coupling]") {
  for (double dt : {1e-6, 4e-6, 2e-5}) {
    coupling::CaseDef c = coupling_test::paper_6_1_elastic(dt, 100 * dt);
    c.stepping.dem_substeps_auto = true;
    const coupling::ResolvedCase r = coupling::resolve_case(c);
    psy::SceneDef scene = r.grains->def;
    scene.dt = 0.0;
    const double own = psy::choose_time_step(scene, r.grains->impact).dt;
    const int k = r.def.stepping.dem_substeps;
    CHECK(r.grains->def.dt <= own * (1.0 + 1e-9));
    CHECK(r.grains->def.dt == Approx(dt / k).epsilon(1e-15));
    CHECK((k == 1 || dt / (k - 1) > own));  // the fewest
    CHECK(k == std::max(1, static_cast<int>(std::ceil(dt / own))));
    const auto sim = coupling::make_simulation(c, true);
    CHECK(sim->substeps() == k);
    CHECK(sim->world()->dt() == r.grains->def.dt);
  }
}
