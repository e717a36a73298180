// Grains stored along a Morton curve (psy/src/reorder.cpp) behind stable ids: the same run with
// and without the sort agrees per id to rounding, and ids, pair and wall histories and
// external loads follow their grains.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

#include <omp.h>

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;

namespace {

// 800 polydisperse grains generated at random places (so their ids are in no spatial order)
// settling into an open box, stick-slip friction on grains and walls.
SceneDef settling_bed(SpatialOrder order) {
  SceneDef def;
  def.materials = {psy_test::material(1e7, 0.3, 2500.0)};
  GenerateDef g = psy_test::generator(Vec3(0.0, 0.0, 0.0), Vec3(0.05, 0.05, 0.08), 0.002, 0.0003, 7);
  g.count = 800;
  def.generate = g;
  WallDef box;
  box.type = WallDef::Type::box;
  box.min = Vec3(0.0, 0.0, 0.0);
  box.max = Vec3(0.05, 0.05, 0.1);
  box.open = {"+z"};
  def.walls = {box};
  def.gravity = Vec3(0.0, 0.0, -9.81);
  def.dt = 2e-5;
  for (ContactLawDef* law : {&def.grain_grain, &def.grain_wall}) {
    law->damping_ratio = damping_ratio_for_restitution(0.5);
    law->friction = 0.3;
    law->tangential = TangentialLaw::stick_slip;
  }
  def.spatial_order = order;
  def.neighbor_skin = 0.0004;  // 0.2 r_mean: rebuilt often enough to sort several times
  return def;
}

double largest_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

}  // namespace

TEST_CASE("spatial order: the same run per id as without it, ids and loads follow the grains",
          "[psy][spatial_order]") {
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);  // 800 grains: one thread is faster
  World sorted(settling_bed(SpatialOrder::on)), plain(settling_bed(SpatialOrder::off));
  const std::size_t n = plain.particle_snapshot().size();
  REQUIRE(n == 800);
  CHECK(plain.stable_ids().empty());
  // 0.07 s: falling and colliding. The two runs part like any two runs of a granular gas a
  // rounding error apart (about 10x per 250 steps here, from 1e-18 m at step 2250 on), so they
  // are compared before that grows past 1e-10 m.
  for (int s = 0; s < 3500; ++s) sorted.step(), plain.step();
  REQUIRE(plain.neighbors().builds() > 100);  // sorted at least 5 times (every 20 rebuilds)
  REQUIRE(plain.pair_contacts() > 150);
  REQUIRE(plain.wall_contacts() > 30);

  // Stable ids: a permutation that moved most grains; particle_snapshot() is in id order.
  std::vector<std::uint32_t> ids(sorted.stable_ids().begin(), sorted.stable_ids().end());
  REQUIRE(ids.size() == n);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < n; ++k) moved += ids[k] != k;
  CHECK(moved > n / 2);
  std::sort(ids.begin(), ids.end());
  std::vector<std::uint32_t> iota(n);
  std::iota(iota.begin(), iota.end(), 0u);
  CHECK(ids == iota);
  const ParticleStore s = sorted.particle_snapshot();
  for (std::size_t i = 0; i < n; ++i) CHECK(s.radius[i] == sorted.definition().particles[i].radius);

  // Per id to rounding: the sums over each grain's contacts run in another order.
  // Measured: positions 9e-14 m, velocities 1e-10 m/s, spins 3e-8 rad/s apart (grains 4 mm,
  // up to 0.74 m/s; 194 grain and 67 wall contacts).
  const ParticleStore ps = plain.particle_snapshot();
  CHECK(largest_gap(s.position, ps.position) < 1e-10);
  CHECK(largest_gap(s.velocity, ps.velocity) < 1e-7);
  CHECK(largest_gap(s.angular_velocity, ps.angular_velocity) < 1e-4);
  CHECK(sorted.pair_contacts() == plain.pair_contacts());
  CHECK(sorted.wall_contacts() == plain.wall_contacts());
  CHECK(sorted.dissipated_energy() == Approx(plain.dissipated_energy()).epsilon(1e-9));
  CHECK(sorted.kinetic_energy() == Approx(plain.kinetic_energy()).epsilon(1e-9));

  // External loads are given by id: the same push on grain 17 moves it the same in both runs.
  std::vector<Vec3> f(n, Vec3::Zero()), m(n, Vec3::Zero());
  f[17] = Vec3(0.0, 0.0, 2.0 * 9.81 * sorted.particle_snapshot().mass[17]);
  sorted.set_external_loads(f, m), plain.set_external_loads(f, m);
  const double before = plain.particle_snapshot().velocity[17].z();
  for (int s = 0; s < 250; ++s) sorted.step(), plain.step();
  CHECK(plain.particle_snapshot().velocity[17].z() - before > 0.02);  // net g upwards for 5 ms: 0.049
  CHECK(largest_gap(sorted.particle_snapshot().position, plain.particle_snapshot().position) < 1e-10);
  omp_set_num_threads(saved_threads);
}
