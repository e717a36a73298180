// The MPI-free parts of the domain decomposition (psy/include/psy/domain/): slab ownership
// (a grain on a cut belongs to the slab above), cuts at the grains' quantiles, records that
// carry a grain's whole state, and World's seam (export_grains / import_grains), which must
// leave the trajectories unchanged to the bit. The runs on MPI ranks are tests/mpi.
#include <catch2/catch.hpp>

#include <limits>

#include "psy/domain/grain_pack.hpp"
#include "psy/domain/slabs.hpp"
#include "psy/world.hpp"
#include "scene_helpers.hpp"

using namespace psy;
using namespace psy::domain;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// psy_test::shaken_column in id order.
SceneDef column(int layers) {
  SceneDef s = psy_test::shaken_column(layers);
  s.spatial_order = SpatialOrder::off;
  return s;
}

using psy_test::same_bits;

}  // namespace

TEST_CASE("slabs: owners, grains on a cut, ranks within reach", "[domain]") {
  Slabs s;
  s.axis = 0;
  s.cuts = {-inf, 1.0, 2.0, inf};
  CHECK(s.ranks() == 3);
  CHECK(s.owner(-5.0) == 0);
  CHECK(s.owner(0.999) == 0);
  CHECK(s.owner(1.0) == 1);  // exactly on a cut: the slab above
  CHECK(s.owner(2.0) == 2);
  CHECK(s.owner(1e300) == 2);
  CHECK(s.within(1.5, 0.2) == std::pair<int, int>{1, 1});
  CHECK(s.within(1.9, 0.1) == std::pair<int, int>{1, 2});  // 2.0 is reached
  CHECK(s.within(0.9, 1.5) == std::pair<int, int>{0, 2});
}

TEST_CASE("slabs: cuts at the quantiles, moving with a pile", "[domain]") {
  std::vector<std::int64_t> uniform(100, 10);
  const std::vector<double> even = cuts_from_histogram(uniform, 0.0, 1.0, 4);
  REQUIRE(even.size() == 5);
  CHECK(even[1] == Approx(0.25));
  CHECK(even[2] == Approx(0.5));
  CHECK(even[3] == Approx(0.75));
  // the grains settle into the lower tenth: the cuts follow them there
  std::vector<std::int64_t> pile(100, 0);
  for (int b = 0; b < 10; ++b) pile[b] = 100;
  const std::vector<double> low = cuts_from_histogram(pile, 0.0, 1.0, 2);
  CHECK(low[1] == Approx(0.05));
  CHECK(imbalance(std::vector<std::int64_t>{10, 30}) == Approx(1.5));
  // quantile slabs of a lattice: the cut is a grain's coordinate, and it belongs above
  std::vector<Vec3> x;
  for (int i = 0; i < 8; ++i) x.emplace_back(0.1 * i, 0.0, 0.01 * i);
  const Slabs s = balanced_slabs(x, 2);
  CHECK(s.axis == 0);
  CHECK(s.cuts[1] == x[4].x());
  CHECK(s.owner(x[4].x()) == 1);
}

TEST_CASE("grain records carry the whole state, in id order", "[domain]") {
  World w(column(3));
  for (int k = 0; k < 500; ++k) w.step();
  const GrainStates g = w.export_grains();
  REQUIRE(g.size() == 48);
  REQUIRE(g.pair_partner.size() > 0);
  std::vector<double> buf;
  for (std::size_t k = g.size(); k-- > 0;) pack_grain(g, k, k % 2 ? 1.0 : 0.0, buf);  // reversed
  std::vector<unsigned char> flags;
  const GrainStates back = unpack_grains(buf, flags);
  CHECK(back.id == g.id);
  CHECK(same_bits(back.position, g.position));
  CHECK(same_bits(back.velocity, g.velocity));
  CHECK(same_bits(back.force, g.force));
  CHECK(same_bits(back.build_position, g.build_position));
  CHECK(back.pair_row == g.pair_row);
  CHECK(back.pair_partner == g.pair_partner);
  CHECK(same_bits(back.pair_history, g.pair_history));
  CHECK(back.pair_state == g.pair_state);
  CHECK(back.wall_row == g.wall_row);
  CHECK(same_bits(back.wall_history, g.wall_history));
  for (std::size_t k = 0; k < flags.size(); ++k) CHECK(flags[k] == (k % 2 ? 1 : 0));
}

TEST_CASE("a world rebuilt from its own grains goes on to the bit", "[domain]") {
  const SceneDef def = column(4);
  World a(def), b(def);
  for (int k = 0; k < 1500; ++k) a.step(), b.step();
  b.import_grains(b.export_grains(), std::vector<unsigned char>(b.particles_as_stored().size(), 0));
  for (int k = 0; k < 3000; ++k) a.step(), b.step();
  CHECK(same_bits(a.particle_snapshot().position, b.particle_snapshot().position));
  CHECK(same_bits(a.particle_snapshot().velocity, b.particle_snapshot().velocity));
  CHECK(same_bits(a.particle_snapshot().angular_velocity, b.particle_snapshot().angular_velocity));
  CHECK(a.dissipated_energy() == b.dissipated_energy());
}

TEST_CASE("the skin and the rebuild times never change which pairs interact", "[domain]") {
  // What lets every rank rebuild with one skin at its own times (distributed_world.hpp).
  SceneDef def = column(4);
  def.neighbor_skin = 0.0005;
  World a(def);
  def.neighbor_skin = 0.004;
  World b(def);
  for (int k = 0; k < 4000; ++k) a.step(), b.step();
  REQUIRE(a.neighbors().builds() > b.neighbors().builds());
  CHECK(same_bits(a.particle_snapshot().position, b.particle_snapshot().position));
  CHECK(same_bits(a.particle_snapshot().velocity, b.particle_snapshot().velocity));
  CHECK(same_bits(a.particle_snapshot().angular_velocity, b.particle_snapshot().angular_velocity));
}
