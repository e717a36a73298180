#pragma once
// psy on MPI ranks: spatial domain decomposition of a World (Plimpton 1995; the ghost and
// exchange pattern of LAMMPS' Comm, read as a reference). Each rank runs a psy::World over
// the grains of its slab (slabs.hpp) and the ghosts within the neighbour reach of it
// (max(2 r_max, near-field cut-off) + skin: every partner a grain of the slab can touch before
// the next rebuild). A step:
//   1. the opening kick and drift of the local world;
//   2. the owners send x_{n+1}, v_{n+1/2}, omega_{n+1/2} of their grains to the ranks that hold
//      them as ghosts (point to point, the neighbours of the slab);
//   3. the rebuild test on the largest displacement over all ranks (an all-reduce in flight
//      with the ghosts' messages), so that all ranks rebuild together; at a rebuild the cuts move when the grains are out of balance,
//      every grain goes to its owner and its copies to the ranks within reach (one all-to-all)
//      and each rank's world is rebuilt around its new grains (World::import_grains);
//   4. the rest of the step in the local world.
// Identical to serial, bit for bit: the local world keeps its grains in ascending global id,
// so the Verlet list (pairs by first then second slot) sums each grain's pair loads over its
// partners in ascending id, as the serial world in id order does, whatever the slab; walls
// come in plane order, and every pair's law sees the same two states. The rebuild times and the
// skin (the case's, or the automatic one as the largest of the ranks' choices at each
// migration) change which pairs are listed, never which interact. Only the sums over all grains (the energy ledger, the contact energy) are added
// per rank and then across ranks: their rounding differs from serial's (relative 1e-15).
#include <mpi.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "psy/domain/slabs.hpp"
#include "psy/scene_setup.hpp"
#include "psy/state_archive.hpp"
#include "psy/world.hpp"

namespace psy::domain {

// Sums over all grains (collective).
struct GlobalEnergies {
  double kinetic = 0.0, potential = 0.0, contact = 0.0, dissipated = 0.0, wall_work = 0.0;  // [J]
  double shadow = 0.0;  // velocity-Verlet's shadow term (verlet_shadow_term) [J]
};

// What the decomposition cost, per rank and over the ranks.
struct DomainCost {
  double communication_seconds = 0.0;  // this rank: ghost exchange, reductions, migration, gathers
  double busy_seconds = 0.0;           // this rank: steps, energy sums and gathers, whole
  double gather_seconds = 0.0;          // this rank: gathers of the frames and checkpoints to the root
  long gathers = 0;
  long migrations = 0, rebalances = 0;
  double imbalance = 0.0;  // largest over mean owned grains at the last migration
};

class DistributedWorld {
 public:
  // Every rank passes the same resolved scene; spatial order is turned off (the slab is the
  // locality). Collective. Throws std::invalid_argument for a scene with sleeping grains.
  DistributedWorld(ResolvedScene scene, MPI_Comm comm);
  ~DistributedWorld();

  void step();  // collective
  double time() const { return world_.time(); }
  double dt() const { return world_.dt(); }
  long steps() const { return world_.steps(); }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  const World& local() const { return world_; }
  const Slabs& slabs() const { return slabs_; }
  std::size_t owned() const { return owned_; }
  std::size_t grains() const { return grains_; }
  double skin() const { return skin_; }

  // Collective: on the root (rank 0) the kinematics of every grain in id order; empty elsewhere.
  void gather_kinematics(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<Vec3>& w) const;
  // The local worlds keep their step sums (World::keep_step_sums): the health flag after every
  // step, the energies after the steps whose count is a multiple of `energies_every` (1 unless
  // set; kept across restore_state).
  void keep_step_sums(long energies_every);
  // Collective: the energies, on every rank, summed per rank (kinetic, potential and the shadow
  // term from the step sums where they are of this state) and then over the ranks.
  GlobalEnergies energies(bool with_contact) const;
  // Collective: a grain that ran away in the last step (psy::find_runaway_particle, from the
  // step sums' health flag without a pass where no grain is suspect), named by its id, on every
  // rank alike: the lowest rank's that found one.
  std::optional<std::string> runaway_grain() const;
  // Collective: the checkpoint of the serial world in id order, filled on the root only (the
  // same entries World::save_state writes, so that 1 rank, N ranks or a build without MPI
  // continue it).
  void save_state(psy::StateArchive& out) const;
  // Collective: `in` read on the root (ignored elsewhere), a checkpoint of this scene.
  void restore_state(const psy::StateArchive& in);
  // Collective: the cost over all ranks (communication share and imbalance on the root's line).
  std::string cost_line() const;
  const DomainCost& cost() const { return cost_; }

 private:
  void distribute(const GrainStates& all, const LedgerState& ledger);
  void adopt(const GrainStates& grains, const std::vector<unsigned char>& ghost);
  void exchange_ghosts(double& d2);  // and d2 reduced to the largest over the ranks
  void migrate();
  void rebalance(const GrainStates& mine);
  bool in_reach_of_others(double c, int& first, int& last) const;

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  ResolvedScene scene_;  // to rebuild a world for a restart
  World world_;
  Slabs slabs_;
  double skin_ = 0.0, reach_ = 0.0;
  bool automatic_skin_ = false;  // no skin in the case
  std::size_t owned_ = 0, grains_ = 0;
  bool rebuild_due_ = false;
  std::vector<std::uint32_t> ids_;  // per local slot
  // per rank: the local slots whose kinematics go there each step, and those that come from it
  std::vector<std::vector<std::uint32_t>> send_slots_, recv_slots_;
  std::vector<std::uint32_t> ghost_slots_;  // recv_slots_ concatenated
  std::vector<std::vector<double>> send_buf_, recv_buf_;
  std::vector<Vec3> ghost_x_, ghost_v_, ghost_w_;
  mutable DomainCost cost_;  // timers only: the const collective calls (gathers, sums) count too
  long sums_every_ = 1;                 // keep_step_sums
};

}  // namespace psy::domain
