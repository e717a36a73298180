// Restart checkpoints of psy::World: a world restored from another's archive takes the same
// steps to the bit (README, "Restart"), with stick-slip histories on grain pairs and walls, a
// moving wall and neighbour-list rebuilds in play; an archive of another scene is refused.
#include "psy/world.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include "scene_helpers.hpp"

using namespace psy;

namespace {

// psy_test::shaken_column with the grains' orientation tracked (it is part of the state).
SceneDef shaken_column(int layers) {
  SceneDef s = psy_test::shaken_column(layers);
  s.track_orientation = true;
  return s;
}

using psy_test::same_bits;

}  // namespace

TEST_CASE("psy checkpoint: a restored world takes the same steps to the bit", "[checkpoint]") {
  SceneDef def = shaken_column(4);
  // Grains stored along the Morton curve (reorder.cpp) or in id order: the slots are saved too.
  def.spatial_order = GENERATE(SpatialOrder::off, SpatialOrder::on);
  World a(def);
  for (int k = 0; k < 3000; ++k) a.step();
  psy::StateArchive state;
  a.save_state(state);
  World b(def);
  b.restore_state(state);
  const long builds = a.neighbors().builds();
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
  }
  CHECK(a.neighbors().builds() > builds);  // the list was rebuilt after the checkpoint
  CHECK(a.pair_contacts() > 0);
  CHECK(a.wall_contacts() > 0);
  CHECK(a.steps() == b.steps());
  CHECK(a.time() == b.time());
  CHECK(same_bits(a.particle_snapshot().position, b.particle_snapshot().position));
  CHECK(same_bits(a.particle_snapshot().velocity, b.particle_snapshot().velocity));
  CHECK(same_bits(a.particle_snapshot().angular_velocity, b.particle_snapshot().angular_velocity));
  CHECK(same_bits(a.particle_snapshot().force, b.particle_snapshot().force));
  CHECK(same_bits(a.neighbors().history(), b.neighbors().history()));
  CHECK(a.dissipated_energy() == b.dissipated_energy());
  CHECK(a.wall_work() == b.wall_work());
  CHECK(std::equal(a.stable_ids().begin(), a.stable_ids().end(), b.stable_ids().begin(), b.stable_ids().end()));
  if (def.spatial_order == SpatialOrder::on) CHECK(!a.stable_ids().empty());
}

TEST_CASE("psy checkpoint: an archive of another scene is refused", "[checkpoint]") {
  World a(shaken_column(4));
  a.step();
  psy::StateArchive state;
  a.save_state(state);
  World b(shaken_column(3));
  CHECK_THROWS_AS(b.restore_state(state), std::invalid_argument);
  SceneDef finer = shaken_column(4);
  finer.dt = 1e-5;
  World c(finer);
  CHECK_THROWS_AS(c.restore_state(state), std::invalid_argument);
}

TEST_CASE("psy checkpoint: indices, flags and counters out of this scene's range are refused", "[checkpoint]") {
  World a(shaken_column(4));
  for (int k = 0; k < 5; ++k) a.step();
  psy::StateArchive saved;
  a.save_state(saved);
  REQUIRE_FALSE(saved.integers["neighbors/first"].empty());
  const auto refused = [&](const std::string& name, std::size_t at, std::int64_t value) {
    psy::StateArchive state = saved;
    REQUIRE(state.integers[name].size() > at);
    state.integers[name][at] = value;
    World b(shaken_column(4));
    CHECK_THROWS_AS(b.restore_state(state), std::invalid_argument);
  };
  refused("neighbors/first", 0, (std::int64_t{1} << 32) + 1);  // would wrap to grain 1
  refused("neighbors/second", 0, -1);
  refused("neighbors/row", 1, 1 << 20);
  refused("pair_state", 0, 9);
  refused("steps", 0, -5);
  refused("steps", 0, std::int64_t{1} << 60);
  refused("spin_free", 0, 2);
  World b(shaken_column(4));
  CHECK_NOTHROW(b.restore_state(saved));
}
