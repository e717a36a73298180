// Restart checkpoints of giraffe::Model: a model restored from another's archive takes the same
// steps to the bit (README, "Restart"), with modified Newton, Rayleigh damping and rod-rod
// contact in play; an archive of another model is refused.
#include "giraffe/model.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// Two steel cantilevers 0.1 m long, 2 mm apart; the first is pushed onto the second by a sine
// tip load, with Rayleigh damping and modified Newton.
ModelDef touching_cantilevers(int elements) {
  ModelDef d;
  d.materials.push_back({"steel", 210e9, 0.3, 8000});
  for (double x : {0.0, 0.007}) {
    RodDef rod;
    rod.material = 0;
    rod.diameter = 0.005;
    rod.nodes = straight_nodes(Vector3d(x, 0, 0), Vector3d(x, 0, 0.1), elements, ElementType::quadratic);
    rod.supports.push_back(SupportDef{});
    rod.rayleigh.beta = 1e-5;
    d.rods.push_back(rod);
  }
  LoadDef push;
  push.rod = 0;
  push.node = 2 * elements;
  push.force = Vector3d(300, 0, 0);
  push.history.type = HistoryType::sine;
  push.history.frequency = 50;
  d.loads.push_back(push);
  d.rod_rod.enabled = true;
  d.rod_rod.penalty = 1e6;
  d.solver.newton.reuse_factorization = ReuseFactorization::always;
  return d;
}

bool same_bits(const Vector3d& a, const Vector3d& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

}  // namespace

TEST_CASE("giraffe checkpoint: a restored model takes the same steps to the bit", "[checkpoint]") {
  const ModelDef def = touching_cantilevers(8);
  const double dt = 1e-4;
  Model a(def);
  double contact = 0.0;
  for (int k = 0; k < 40; ++k) {
    REQUIRE(a.step(dt).converged);
    contact = std::max(contact, a.energies().contact);
  }
  giraffe::StateArrays state;
  a.save_state(state);  // drops a's factorisations: both continue from a fresh one
  Model b(def);
  b.restore_state(state);
  for (int k = 0; k < 60; ++k) {
    const StepStatus sa = a.step(dt), sb = b.step(dt);
    REQUIRE(sa.converged);
    REQUIRE(sb.converged);
    CHECK(sa.iterations == sb.iterations);
    CHECK(sa.factorizations == sb.factorizations);
    contact = std::max(contact, a.energies().contact);
  }
  CHECK(contact > 0.0);  // the rods touched
  CHECK(a.time() == b.time());
  for (int n = 0; n < a.node_count(); ++n) {
    CHECK(same_bits(a.position(n), b.position(n)));
    CHECK(same_bits(a.velocity(n), b.velocity(n)));
    CHECK(same_bits(a.angular_velocity(n), b.angular_velocity(n)));
    CHECK(same_bits(a.acceleration(n), b.acceleration(n)));
    CHECK(std::memcmp(a.triad(n).data(), b.triad(n).data(), sizeof(double) * 9) == 0);
  }
  const Energies ea = a.energies(), eb = b.energies();
  CHECK(std::memcmp(&ea, &eb, sizeof ea) == 0);
  CHECK(a.reactions()[0].values == b.reactions()[0].values);
}

TEST_CASE("giraffe checkpoint: an archive of another mesh is refused", "[checkpoint]") {
  Model a(touching_cantilevers(8));
  REQUIRE(a.step(1e-4).converged);
  giraffe::StateArrays state;
  a.save_state(state);
  Model b(touching_cantilevers(6));
  CHECK_THROWS_AS(b.restore_state(state), std::invalid_argument);
}

TEST_CASE("giraffe checkpoint: flags and counts this model cannot hold are refused", "[checkpoint]") {
  Model a(touching_cantilevers(8));  // exact rods: no linear elements
  REQUIRE(a.step(1e-4).converged);
  giraffe::StateArrays saved;
  a.save_state(saved);
  const auto refused = [&](const std::string& name, std::vector<std::int64_t> values) {
    giraffe::StateArrays state = saved;
    state.integers[name] = std::move(values);
    Model b(touching_cantilevers(8));
    CHECK_THROWS_AS(b.restore_state(state), std::invalid_argument);
  };
  refused("solved_linear", {1, 0});  // would read a linear element the rod does not have
  refused("linear_limit_passed", {0, 2});
  refused("step_count", {-1});
  refused("step_count", {std::int64_t{1} << 40});
  refused("initial_acceleration_done", {7});
  Model b(touching_cantilevers(8));
  CHECK_NOTHROW(b.restore_state(saved));
}

TEST_CASE("giraffe checkpoint: a linear model restored over one that has stepped takes the same steps", "[checkpoint]") {
  // The committed rotations of linear nodes are formed once per committed triad (RodState::theta):
  // a restore must not keep those of the model's own earlier state.
  ModelDef def = touching_cantilevers(8);
  for (RodDef& rod : def.rods) rod.model = RodModel::linear;
  def.rod_rod.enabled = false;
  const double dt = 1e-4;
  Model a(def), b(def);
  for (int k = 0; k < 30; ++k) REQUIRE(a.step(dt).converged);
  for (int k = 0; k < 7; ++k) REQUIRE(b.step(dt).converged);  // b's own rotations, then a's state
  giraffe::StateArrays state;
  a.save_state(state);
  b.restore_state(state);
  for (int k = 0; k < 40; ++k) {
    REQUIRE(a.step(dt).converged);
    REQUIRE(b.step(dt).converged);
  }
  double rotation = 0.0;
  for (int n = 0; n < a.node_count(); ++n) {
    CHECK(same_bits(a.position(n), b.position(n)));
    CHECK(same_bits(a.angular_velocity(n), b.angular_velocity(n)));
    CHECK(std::memcmp(a.triad(n).data(), b.triad(n).data(), sizeof(double) * 9) == 0);
    rotation = std::max(rotation, a.rotation(n).norm());
  }
  CHECK(rotation > 1e-3);  // the rod turned: its rotations enter the linear elements
}
