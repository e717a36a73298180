// CoupledSimulation::set_applied_forces: a user's force on the grains acts from the moment it
// is set, through psy's own step (psy::World::set_applied_forces), and its work is external
// work of the system's ledger. Paper 6.1 before the grain reaches the rod (first contact at
// t = 0.000625 s): the grain flies under its drag c_F and a constant push F along +x, so
//   m dv_x/dt = F - c_F v_x,   v_x(t) = F / c_F (1 - exp(-c_F t / m)),
// and the total energy (drag dissipation and the push's work booked) stays at its start.
#include "coupling/coupled_simulation.hpp"
#include "coupling/simulation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "coupling_cases.hpp"

TEST_CASE("coupling: an applied force on a grain follows the closed form and is booked", "[applied_forces]") {
  const coupling::CaseDef def = coupling_test::paper_6_1_elastic(1e-6, 0.0005);
  const auto sim = coupling::make_simulation(def, true);
  const double m = sim->world()->particle_snapshot().mass[0], c = def.scene.drag, F = 0.5;  // [kg], [N s/m], [N]
  const double x0 = sim->world()->particle_snapshot().position[0].x();
  const double total0 = sim->energy().total();
  sim->set_applied_forces(std::vector<Eigen::Vector3d>{Eigen::Vector3d(F, 0, 0)});
  for (int k = 0; k < 500; ++k) sim->advance();
  const double t = sim->time();
  const double vx = F / c * (1.0 - std::exp(-c * t / m));
  const double x = x0 + F / c * (t - m / c * (1.0 - std::exp(-c * t / m)));
  const psy::ParticleStore p = sim->world()->particle_snapshot();
  CHECK(p.velocity[0].x() == Approx(vx).epsilon(1e-6));
  CHECK(p.position[0].x() == Approx(x).epsilon(1e-6));
  const coupling::SystemEnergy e = sim->energy();
  CHECK(e.grain_applied_work == Approx(F * (p.position[0].x() - x0)).epsilon(1e-9));
  CHECK(std::abs(e.total() - total0) <= 1e-3 * e.grain_applied_work);  // unbooked: the whole work
  CHECK(sim->applied_forces().front() == Eigen::Vector3d(F, 0, 0));
}

TEST_CASE("coupling: applied forces of zero leave the run's bits as they were", "[applied_forces]") {
  const coupling::CaseDef def = coupling_test::paper_6_1_elastic(2e-6, 0.0008);
  const auto plain = coupling::make_simulation(def, true);
  const auto zero = coupling::make_simulation(def, true);
  zero->set_applied_forces(std::vector<Eigen::Vector3d>(1, Eigen::Vector3d::Zero()));
  for (int k = 0; k < 400; ++k) plain->advance(), zero->advance();  // through the contact
  CHECK(zero->world()->particle_snapshot().position[0] == plain->world()->particle_snapshot().position[0]);
  CHECK(zero->world()->particle_snapshot().velocity[0] == plain->world()->particle_snapshot().velocity[0]);
  CHECK(zero->rod_position(20) == plain->rod_position(20));
}
