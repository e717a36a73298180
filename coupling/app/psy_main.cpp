// psy: runs a pure granular case (no rods) with the DEM engine alone.
#include <cmath>
#include <iostream>

#include "psy/integrator.hpp"
#include "io/case_keys.hpp"
#include "io/energy_guard.hpp"
#include "io/grain_health.hpp"
#include "io/particle_output.hpp"
#include "io/prescribed_motion.hpp"
#include "io/run_loop.hpp"
#include "io/scene_checks.hpp"
#include "psy/world.hpp"

#ifdef GRANULAR_RODS_MPI
#include <mpi.h>

#include "io/distributed_granular.hpp"
#include "io/launcher.hpp"
#endif

namespace {

using namespace psy;
using namespace io;

class GranularSimulation final : public Simulation {
 public:
  GranularSimulation(const SceneDef& scene, bool quiet) : world_(scene) {
    // the health check's flag every step and the guard's energies on the steps it checks, in
    // the step's pass
    world_.keep_step_sums(true, EnergyGuard::kLowerEvery);
    if (!quiet)
      std::cerr << "psy: " << world_.particles_as_stored().size() << " particles; " << world_.dt_reason()
                << "\npsy: " << world_.spatial_order_reason() << "\npsy: " << world_.skin_reason()
                << "\npsy: " << world_.sleep_thresholds().reason << "\n";
    if (!quiet && world_.spin_free())
      std::cerr << "psy: no friction anywhere: no moment acts, the angular velocities stay as given and "
                   "their update is skipped\n";
  }

  void advance() override {
    world_.step();
    check_grains(world_, world_.steps(), world_.time());
  }
  std::string cost_summary() const override {
    return world_.neighbor_summary() + "; " + world_.sleep_summary();
  }
  double time() const override { return world_.time(); }
  long steps() const override { return world_.steps(); }
  double dt() const override { return world_.dt(); }
  ThreadChoice threads_that_pay(int available) const override {
    return grain_threads(available, world_.particles_as_stored().size());
  }

  void save_state(psy::StateArchive& out) override { world_.save_state(out); }
  void restore_state(const psy::StateArchive& in) override { world_.restore_state(in); }

  void describe_output(ResultFile& file) const override {
    describe_particle_output(file, world_.particle_snapshot());
    file.set_attribute("ranks", "1");
    describe_granular_energies(file);
  }

  std::vector<StepLimit> step_limits() const override {
    return granular_step_limits(world_.definition(), world_.dt(), world_.impact_speed());
  }

  // Balance: kinetic + contact + dissipated - external_work stays at its initial value
  // (external work: gravity and moving walls; drag is not booked, see World).
  // From the step sums when they are fresh: the same ledger to rounding (World::StepSums).
  std::optional<EnergyLedger> energy_ledger(bool lower_bound) const override {
    const std::optional<World::StepSums> sums = world_.step_sums();
    const double kinetic = sums ? sums->kinetic : world_.kinetic_energy();
    const double potential = sums ? sums->potential : world_.potential_energy();
    const double shadow = sums ? sums->verlet_shadow : verlet_shadow_term(world_.particles_as_stored(), world_.dt());
    EnergyLedger e;
    e.stored = kinetic + (lower_bound ? 0.0 : world_.contact_energy());
    e.external_work = initial_potential_ - potential + world_.wall_work();
    e.total = e.stored + world_.dissipated_energy() - e.external_work - shadow;
    return e;
  }

  void write_frame(ResultFile& file) const override {
    write_particle_frame(file, world_.particle_snapshot());
    write_granular_energies(file, world_.kinetic_energy(), world_.contact_energy(),
                            world_.dissipated_energy(), external_work());
  }

 private:
  double external_work() const {
    return initial_potential_ - world_.potential_energy() + world_.wall_work();
  }

  World world_;
  double initial_potential_ = world_.potential_energy();
};

}  // namespace

int main(int argc, char** argv) {
  RankRole role;
#ifdef GRANULAR_RODS_MPI
  // Under mpirun with more than one rank: domain decomposition; one rank, or a plain run,
  // runs the serial code (and a plain run never starts MPI).
  const bool mpi = io::launched_ranks() > 1;
  if (mpi) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    role = world_rank_role();
  }
#endif
  const int status = run_program(argc, argv, "psy", "Runs a pure granular case (particles, walls; no rods) with the DEM engine.",
                     [&role](CaseInput& in) -> std::unique_ptr<Simulation> {
                       JsonNode root = in.document.root();
                       root.at("time");  // a granular run needs its duration
                       if (auto rods = root.find("rods"))
                         rods->fail("psy runs pure granular cases; run cases with rods with the giraffe host");
                       if (!root.has("particles"))
                         root.fail("a case needs \"particles\" (psy runs pure granular cases)");
                       const auto materials = read_materials(root);
                       SceneDef scene = read_scene(root, materials, in.run);
                       io::reject_unread_keys(in.document);
                       in.size.grains = scene.particles.size();
                       check_memory(in.size, in.run.case_file, "/particles",
                                    std::to_string(in.size.grains) + " grains");
                       in.warnings = scene_warnings(scene);
                       std::unique_ptr<Simulation> sim;
#ifdef GRANULAR_RODS_MPI
                       if (role.ranks > 1) sim = make_distributed_granular(scene, in.quiet, in.run.case_file);
#endif
                       if (!sim) sim = std::make_unique<GranularSimulation>(scene, in.quiet);
                       for (std::string& w : check_prescribed_frequencies(wall_frequencies(scene, sim->dt()),
                                                                          in.run.case_file))
                         in.warnings.push_back(std::move(w));
                       return sim;
                     },
                     role);
#ifdef GRANULAR_RODS_MPI
  // A rank that fails may leave the others waiting in a collective call: it ends them all.
  if (mpi && status != 0) MPI_Abort(MPI_COMM_WORLD, status);
  if (mpi) MPI_Finalize();
#endif
  return status;
}
