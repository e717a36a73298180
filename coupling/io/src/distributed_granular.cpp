#include "io/distributed_granular.hpp"

#include <mpi.h>

#include <iostream>
#include <sstream>

#include "psy/domain/archive_broadcast.hpp"
#include "psy/domain/distributed_world.hpp"
#include "io/energy_guard.hpp"
#include "io/errors.hpp"
#include "io/particle_output.hpp"
#include "io/scene_checks.hpp"

namespace {

using namespace psy;
using namespace io;

// Every rank alike, before any set-up: sleeping grains run on one process.
const SceneDef& refuse_sleep(const SceneDef& scene, const std::string& case_file) {
  if (scene.sleep.mode != SleepDef::Mode::off)
    throw CaseError(case_file, "/solver/sleep",
                    "sleeping grains run on one process: set it false, or run psy without mpirun");
  return scene;
}

class DistributedGranular final : public Simulation {
 public:
  DistributedGranular(const SceneDef& scene, bool quiet, const std::string& case_file)
      : world_(resolve_scene(refuse_sleep(scene, case_file)), MPI_COMM_WORLD) {
    // the health check's flag every step and the guard's energies on the steps it checks, in
    // the step's pass
    world_.keep_step_sums(EnergyGuard::kLowerEvery);
    const SceneDef& def = world_.local().definition();
    for (const ParticleDef& p : def.particles)  // the constants, as World's store holds them
      constants_.add(p.position, p.velocity, p.angular_velocity, p.radius,
                     def.materials.at(p.material).density, p.material);
    initial_potential_ = world_.energies(false).potential;
    if (!quiet && world_.rank() == 0)
      std::cerr << "psy: " << world_.grains() << " particles on " << world_.ranks()
                << " MPI ranks, slabs along " << "xyz"[world_.slabs().axis] << " (" << world_.owned()
                << " on rank 0); " << world_.local().dt_reason()
                << "\npsy: grains stored in id order on each rank\npsy: Verlet skin "
                << 1e3 * world_.skin() << " mm now"
                << (scene.neighbor_skin > 0.0 ? " (/neighbor/skin)"
                                              : ", automatic: the largest of the ranks' choices at each rebuild")
                << "\n";
  }

  void advance() override {
    world_.step();
    check_state();
  }
  std::string cost_summary() const override { return world_.cost_line(); }
  double time() const override { return world_.time(); }
  long steps() const override { return world_.steps(); }
  double dt() const override { return world_.dt(); }
  ThreadChoice threads_that_pay(int available) const override {
    return grain_threads(available, world_.local().particles_as_stored().size());
  }
  void save_state(psy::StateArchive& out) override { world_.save_state(out); }
  void restore_state(const psy::StateArchive& in) override { world_.restore_state(in); }

  void describe_output(ResultFile& file) const override {
    describe_particle_output(file, constants_);
    describe_granular_energies(file);
    file.set_attribute("ranks", std::to_string(world_.ranks()));
  }

  std::vector<StepLimit> step_limits() const override {
    const World& w = world_.local();
    return granular_step_limits(w.definition(), w.dt(), w.impact_speed());
  }

  // As the serial run's; every term summed per rank and then over the ranks (the same value
  // on every rank, so that every rank's guard decides alike).
  std::optional<EnergyLedger> energy_ledger(bool lower_bound) const override {
    const domain::GlobalEnergies e = world_.energies(!lower_bound);
    EnergyLedger l;
    l.stored = e.kinetic + e.contact;
    l.external_work = initial_potential_ - e.potential + e.wall_work;
    l.total = l.stored + e.dissipated - l.external_work - e.shadow;
    return l;
  }

  // Kinematics gathered in id order; kinetic and potential energy summed over them in id
  // order as the serial world does (the same bits), the other energies over the ranks.
  void write_frame(ResultFile& file) const override {
    std::vector<Vec3> x, v, w;
    world_.gather_kinematics(x, v, w);
    const domain::GlobalEnergies e = world_.energies(true);
    if (world_.rank() != 0) return;
    if (!x.empty()) {
      file.append("particles/position", x.data()->data());
      file.append("particles/velocity", v.data()->data());
      file.append("particles/angular_velocity", w.data()->data());
    }
    const SceneDef& def = world_.local().definition();
    double kinetic = 0.0, potential = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      kinetic += 0.5 * constants_.mass[i] * v[i].squaredNorm() +
                 0.5 / constants_.inv_inertia[i] * w[i].squaredNorm();
    for (std::size_t i = 0; i < x.size(); ++i) potential -= constants_.mass[i] * def.gravity.dot(x[i]);
    write_granular_energies(file, kinetic, e.contact, e.dissipated,
                            initial_potential_ - potential + e.wall_work);
  }

 private:
  // A runaway grain on any rank stops every rank, with the same message (rank 0 prints it).
  void check_state() const {
    const std::optional<std::string> problem = world_.runaway_grain();
    if (!problem) return;
    std::ostringstream msg;
    msg << "diverged at step " << world_.steps() << ", t = " << world_.time() << " s: " << *problem;
    throw RunFailure(msg.str());
  }

  domain::DistributedWorld world_;
  ParticleStore constants_;  // every grain's mass and inertia, in id order
  double initial_potential_ = 0.0;
};

}  // namespace

namespace io {

std::unique_ptr<Simulation> make_distributed_granular(const SceneDef& scene, bool quiet,
                                                     const std::string& case_file) {
  return std::make_unique<DistributedGranular>(scene, quiet, case_file);
}

RankRole world_rank_role() {
  RankRole role;
  MPI_Comm_rank(MPI_COMM_WORLD, &role.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &role.ranks);
  role.share = [](psy::StateArchive& a) { psy::domain::broadcast_archive(a, 0, MPI_COMM_WORLD); };
  role.barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
  return role;
}

}  // namespace io
