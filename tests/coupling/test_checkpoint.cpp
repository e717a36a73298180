// Restart checkpoint of the coupled step: paper 6.1 with two DEM substeps (the reaction
// extrapolated from the last two FEM steps), checkpointed during the grain-rod contact and
// restored into a simulation built from the same case, takes the same steps to the bit.
#include "coupling/coupled_simulation.hpp"
#include "coupling/simulation.hpp"

#include <catch2/catch.hpp>

#include <cstring>

#include "coupling_cases.hpp"

namespace {

bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

}  // namespace

TEST_CASE("coupling checkpoint: 6.1 restored during the contact takes the same steps to the bit",
          "[checkpoint]") {
  coupling::CaseDef def = coupling_test::paper_6_1_elastic(2e-6, 0.0016);
  def.stepping.dem_substeps = 2;
  const auto a = coupling::make_simulation(def, true);
  const auto b = coupling::make_simulation(def, true);
  const coupling::CoupledSimulation& ca = *a;
  const coupling::CoupledSimulation& cb = *b;
  // to a few steps into the contact (first contact at t = 0.000625 s)
  int touching = 0;
  for (int k = 0; k < 600 && touching < 5; ++k) {
    a->advance();
    touching += ca.grain_rod_loads().force[0].norm() > 0.0;
  }
  REQUIRE(touching == 5);  // checkpointed in contact, with a previous reaction to extrapolate from
  psy::StateArchive state;
  a->save_state(state);
  b->restore_state(state);
  for (int k = 0; k < 400; ++k) {
    a->advance();
    b->advance();
  }
  CHECK(a->steps() == b->steps());
  CHECK(a->time() == b->time());
  CHECK(same_bits(ca.world()->particle_snapshot().position[0], cb.world()->particle_snapshot().position[0]));
  CHECK(same_bits(ca.world()->particle_snapshot().velocity[0], cb.world()->particle_snapshot().velocity[0]));
  CHECK(same_bits(ca.grain_rod_loads().force[0], cb.grain_rod_loads().force[0]));
  for (int n = 0; n < ca.rod_node_count(); ++n) {
    CHECK(same_bits(ca.rod_position(n), cb.rod_position(n)));
    CHECK(same_bits(ca.rod_velocity(n), cb.rod_velocity(n)));
  }
  const coupling::SystemEnergy ea = ca.energy(), eb = cb.energy();
  CHECK(std::memcmp(&ea, &eb, sizeof ea) == 0);
  CHECK(ca.stats().newton_iterations == cb.stats().newton_iterations);
}

TEST_CASE("coupling checkpoint: a checkpoint of another case is refused", "[checkpoint]") {
  const auto a = coupling::make_simulation(coupling_test::paper_6_1_elastic(2e-6, 0.0016), true);
  a->advance();
  psy::StateArchive state;
  a->save_state(state);
  coupling::CaseDef other = coupling_test::paper_6_1_elastic(2e-6, 0.0016);
  const int steel = other.rods.rods[0].material;
  other.rods.rods[0] = coupling_test::straight_rod("post", {0, 0, 0}, {0, 0, 0.05}, 12, 0.005, true);
  other.rods.rods[0].material = steel;
  const auto b = coupling::make_simulation(other, true);
  CHECK_THROWS_AS(b->restore_state(state), std::invalid_argument);
}

TEST_CASE("coupling checkpoint: counters beyond 2^53 are refused", "[checkpoint]") {
  const auto a = coupling::make_simulation(coupling_test::paper_6_1_elastic(2e-6, 0.0016), true);
  a->advance();
  psy::StateArchive state;
  a->save_state(state);
  state.integers["coupling/stats/counters"][9] = std::int64_t{1} << 62;  // its sum would overflow
  const auto b = coupling::make_simulation(coupling_test::paper_6_1_elastic(2e-6, 0.0016), true);
  CHECK_THROWS_WITH(b->restore_state(state), Catch::Contains("coupling/stats/counters holds 4611686018427387904 at 9"));
}
