// The coupled step of Sect. 5 on small systems: momentum exchange in an impact, the energy
// balance of example 6.1 (elastic), and a grain passing between two rods.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "coupling/coupled_simulation.hpp"
#include "coupling/simulation.hpp"
#include "coupling_cases.hpp"

using coupling::CoupledSimulation;
using Eigen::Vector3d;

namespace {

std::unique_ptr<CoupledSimulation> make(const coupling::CaseDef& c) { return coupling::make_simulation(c, true); }

void run(CoupledSimulation& sim, double end) {
  while (sim.time() < end - 0.5 * sim.dt()) sim.advance();
}

// Linear momentum of the rods of group 0: int rhoA v ds with the element's own 2-point rule.
Vector3d rod_momentum(const CoupledSimulation& sim, double rhoA) {
  const giraffe::Model& m = sim.group_model(0);
  Vector3d p = Vector3d::Zero();
  const double xg = 1.0 / std::sqrt(3.0);
  for (int e = 0; e < m.element_count(); ++e) {
    const auto& nd = m.element_nodes(e);
    const double J = 0.5 * (m.definition().rods[0].nodes[2] - m.definition().rods[0].nodes[0]).norm();
    for (double xi : {-xg, xg}) {
      const double N[3] = {0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)};
      for (int a = 0; a < 3; ++a) p += rhoA * J * N[a] * m.velocity(nd[static_cast<std::size_t>(a)]);
    }
  }
  return p;
}

Vector3d grain_momentum(const CoupledSimulation& sim) {
  const psy::ParticleStore p = sim.world()->particle_snapshot();
  Vector3d q = Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) q += p.mass[i] * p.velocity[i];
  return q;
}

}  // namespace

TEST_CASE("impact on a free rod exchanges momentum exactly", "[coupling]") {
  // 6.1's grain on a free-floating steel rod (no supports, no drag): grain + rod momentum is
  // conserved by velocity-Verlet + trapezoidal Newmark fed the same converged pair forces.
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 4e-4);
  c.scene.drag = 0.0;
  c.scene.particles[0].position = {0.0, 0.0125 + 0.002, 0.04};
  c.rods.rods[0].supports.clear();
  auto sim = make(c);
  const double rhoA = 8000 * std::numbers::pi * 0.0025 * 0.0025;
  const Vector3d p0 = grain_momentum(*sim) + rod_momentum(*sim, rhoA);
  run(*sim, 4e-4);
  const Vector3d pg = grain_momentum(*sim), pr = rod_momentum(*sim, rhoA);
  INFO("grain " << pg.transpose() << "  rod " << pr.transpose());
  CHECK(sim->stats().active_contacts > 10);
  CHECK(pr.norm() > 0.2 * p0.norm());  // a real exchange took place
  CHECK((pg + pr - p0).norm() < 1e-6 * p0.norm());
}

TEST_CASE("example 6.1 elastic: energy balance of the coupled system", "[coupling]") {
  auto sim = make(coupling_test::paper_6_1_elastic(1e-6, 4e-3));
  const coupling::SystemEnergy e0 = sim->energy();
  double worst = 0.0, worst_coupling = 0.0, peak_strain = 0.0;
  while (sim->time() < 4e-3 - 0.5e-6) {
    sim->advance();
    const coupling::SystemEnergy e = sim->energy();
    worst = std::max(worst, std::abs(e.total() - e0.total()));
    worst_coupling = std::max(worst_coupling, std::abs(e.grain_rod_work_on_grains +
                                                       e.grain_rod_work_on_rods +
                                                       e.grain_rod_contact));
    peak_strain = std::max(peak_strain, e.rod_strain);
  }
  const coupling::SystemEnergy e = sim->energy();
  INFO("E0 " << e0.total() << " J, max |E - E0| " << worst << " J, max coupling error "
             << worst_coupling << " J, peak rod strain energy " << peak_strain << " J");
  CHECK(peak_strain > 0.1 * e0.total());  // the rod took a good part of the energy
  CHECK(worst < 2e-3 * e0.total());
  CHECK(worst_coupling < 2e-3 * e0.total());
  CHECK(e.grain_rod_contact < 1e-6 * e0.total());  // separated by the end
}

TEST_CASE("a grain passes between two rods only when the gap is large enough", "[coupling]") {
  // Two clamped rods at x = +-a; the grain (R = 0.01 m) flies through the middle along -y.
  // Node spheres (r = 2.5 mm) are touched iff a < R + r = 12.5 mm.
  auto pass = [](double a) {
    coupling::CaseDef c = coupling_test::paper_6_1_elastic(2e-6, 1e-3);
    c.scene.drag = 0.0;
    c.scene.particles[0].position = {0.0, 0.02, 0.03};
    c.scene.particles[0].velocity = {0.0, -40.0, 0.0};
    const int steel = c.rods.rods[0].material;
    c.rods.rods.clear();
    c.rods.rods.push_back(coupling_test::straight_rod("left", {-a, 0, 0}, {-a, 0, 0.05}, 10, 0.005, true));
    c.rods.rods.push_back(coupling_test::straight_rod("right", {a, 0, 0}, {a, 0, 0.05}, 10, 0.005, true));
    for (giraffe::RodDef& rod : c.rods.rods) rod.material = steel;
    auto sim = make(c);
    REQUIRE(sim->group_count() == 2);  // independent rods: one model each
    run(*sim, 1e-3);
    return std::pair(sim->world()->particle_snapshot().velocity[0], sim->stats());
  };
  const auto [v_free, s_free] = pass(0.0125 * 1.002);
  CHECK(s_free.active_contacts == 0);
  CHECK(v_free.y() == Approx(-40.0).epsilon(1e-12));
  CHECK(s_free.group_solves == 0);  // rods at rest, never touched: never solved
  CHECK(s_free.group_skips == 2 * 500);
  const auto [v_hit, s_hit] = pass(0.0125 * 0.98);
  CHECK(s_hit.active_contacts > 0);
  CHECK(v_hit.y() > -40.0 + 0.5);     // slowed down by both rods
  CHECK(std::abs(v_hit.x()) < 1e-6);  // symmetric squeeze
}

// 6.1's grain hits the post and is then hit obliquely by a second grain; a wall closing in at
// 20 m/s sweeps both back. Grain-grain and grain-wall contacts are damped (xi = 0.3) and rough
// (mu = 0.4): their dissipation and the wall's work come from psy (World::dissipated_energy,
// wall_work), so /energy/total stays constant to the integrator's error. Measured max
// |E - E0| / E0: 1.9e-3 (9.8e-4 without the coupling error), and 3.8e-4 (2.3e-4) at dt/2:
// O(dt^2), from the stiff 60 m/s Hertz impacts resolved in ~20 steps. Without psy's ledger
// the error would be the grains' dissipation and the wall work, 0.9 E0 and 0.4 E0.
TEST_CASE("damped rough grains, a moving wall and a rod: total energy conserved", "[coupling]") {
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 4e-3);
  psy::ParticleDef b = c.scene.particles[0];
  b.position = {0.002, 0.08, 0.052};
  c.scene.particles.push_back(b);
  for (psy::ContactLawDef* law : {&c.scene.grain_grain, &c.scene.grain_wall}) {
    law->damping_ratio = 0.3;
    law->friction = 0.4;
  }
  psy::WallDef wall;
  wall.point = {0, 0.16, 0};
  wall.normal = {0, -1, 0};
  wall.motion.type = psy::MotionDef::Type::linear;
  wall.motion.velocity = {0, -20, 0};
  c.scene.walls.push_back(wall);
  auto sim = make(c);
  const coupling::SystemEnergy e0 = sim->energy();
  // Also the balance without the grain-rod coupling's own error (/energy/coupling_error,
  // ~2e-3 E0 in the elastic 6.1 test above): what is left is psy's.
  auto coupling_error = [](const coupling::SystemEnergy& e) {
    return e.grain_rod_work_on_grains + e.grain_rod_work_on_rods + e.grain_rod_contact +
           e.grain_rod_dissipated;
  };
  double worst = 0.0, worst_grains = 0.0;
  while (sim->time() < 4e-3 - 0.5e-6) {
    sim->advance();
    const coupling::SystemEnergy e = sim->energy();
    worst = std::max(worst, std::abs(e.total() - e0.total()));
    worst_grains = std::max(worst_grains, std::abs(e.total() - coupling_error(e) - e0.total()));
  }
  const coupling::SystemEnergy e = sim->energy();
  INFO("E0 " << e0.total() << " J, max |E - E0| " << worst << " J, without the coupling error "
             << worst_grains << " J, dissipated by grains " << e.grain_dissipated
             << " J, wall work " << e.grain_wall_work << " J");
  CHECK(e.grain_dissipated > 0.05 * e0.total());
  CHECK(std::abs(e.grain_wall_work) > 0.05 * e0.total());
  CHECK(worst < 3e-3 * e0.total());
  CHECK(worst_grains < 2e-3 * e0.total());
}

// 6.1 with a spinning grain that grazes the post with grain-rod friction mu = 0.3: the friction
// moment goes to the rod (ContributionSink::add_moment) and to the grain (m_str), and the energy
// balance, friction dissipation included, still closes to first order in dt: the spins of the
// grain and the rod are held over the step. Measured max |E - E0| / E0 at dt = 1e-6 s: 8.0e-3,
// as without the moment on the rod (which then spins 30 rad/s instead of 9500).
TEST_CASE("grain-rod friction twists the rod and keeps the energy balance", "[coupling]") {
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 2e-3);
  c.scene.particles[0].position = {0.008, 0.05, 0.04};
  c.scene.particles[0].angular_velocity = {0, 0, 2000};
  c.grain_rod->friction = 0.3;
  auto sim = make(c);
  const coupling::SystemEnergy e0 = sim->energy();
  double worst = 0.0, twist = 0.0;
  while (sim->time() < 2e-3 - 0.5e-6) {
    sim->advance();
    worst = std::max(worst, std::abs(sim->energy().total() - e0.total()));
    for (int n = 0; n < sim->group_model(0).node_count(); ++n)
      twist = std::max(twist, std::abs(sim->group_model(0).angular_velocity(n).z()));
  }
  const coupling::SystemEnergy e = sim->energy();
  INFO("E0 " << e0.total() << " J, max |E - E0| " << worst << " J, grain-rod dissipated "
             << e.grain_rod_dissipated << " J, peak rod spin about z " << twist << " rad/s");
  CHECK(e.grain_rod_dissipated > 1e-3 * e0.total());
  CHECK(twist > 1000.0);  // without add_moment: ~30 rad/s
  CHECK(worst < 1e-2 * e0.total());
}
