#include "psy/domain/distributed_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

#include "psy/domain/archive_broadcast.hpp"
#include "psy/domain/grain_pack.hpp"

namespace psy::domain {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int ghost_tag = 24;
// Cuts move when the most loaded rank holds this much more than the mean.
constexpr double rebalance_above = 1.05;

ResolvedScene in_id_order(ResolvedScene s) {
  s.def.spatial_order = SpatialOrder::off;
  return s;
}

double reach_of(const SceneDef& def, double skin) {
  double r_max = 0.0;
  for (const ParticleDef& p : def.particles) r_max = std::max(r_max, p.radius);
  return std::max(2.0 * r_max, def.grain_grain.near_field.cutoff) + skin;
}

// Collective: every rank's `buf` concatenated in rank order on rank 0 (empty elsewhere).
std::vector<double> gather_to_root(const std::vector<double>& buf, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const int count = static_cast<int>(buf.size());
  std::vector<int> counts(ranks), at(ranks);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<double> all;
  if (rank == 0) {
    int total = 0;
    for (int r = 0; r < ranks; ++r) at[r] = total, total += counts[r];
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(buf.data(), count, MPI_DOUBLE, all.data(), counts.data(), at.data(), MPI_DOUBLE, 0, comm);
  return all;
}

}  // namespace

DistributedWorld::DistributedWorld(ResolvedScene scene, MPI_Comm comm)
    : comm_(comm), scene_(in_id_order(std::move(scene))), world_(scene_) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  if (world_.sleep_thresholds().enabled)
    throw std::invalid_argument("psy::domain::DistributedWorld: sleeping grains run on one process");
  // The serial world's first skin (automatic or the case's); every rank tests and rebuilds
  // with the same one, the automatic one re-chosen at every migration.
  automatic_skin_ = !(scene_.def.neighbor_skin > 0.0) && world_.particles_as_stored().size() > 0;
  skin_ = world_.neighbors().skin();
  world_.fix_skin(skin_);
  world_.keep_step_sums(true, sums_every_);
  reach_ = reach_of(scene_.def, skin_);
  grains_ = world_.particles_as_stored().size();
  const GrainStates all = world_.export_grains();
  slabs_ = balanced_slabs(all.position, ranks_);
  distribute(all, world_.ledger());
}

DistributedWorld::~DistributedWorld() = default;

// Every rank holds all grains: each keeps its own and its ghosts (no messages).
void DistributedWorld::distribute(const GrainStates& all, const LedgerState& ledger) {
  std::vector<double> mine;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const double c = all.position[k][slabs_.axis];
    const auto [first, last] = slabs_.within(c, reach_);
    if (slabs_.owner(c) == rank_) pack_grain(all, k, 0.0, mine);
    else if (first <= rank_ && rank_ <= last) pack_grain(all, k, 1.0, mine);
  }
  std::vector<unsigned char> ghost;
  const GrainStates local = unpack_grains(mine, ghost);
  adopt(local, ghost);
  world_.set_ledger(rank_ == 0 ? ledger : LedgerState{});  // the sums over ranks are the totals
}

void DistributedWorld::adopt(const GrainStates& grains, const std::vector<unsigned char>& ghost) {
  world_.import_grains(grains, ghost);
  ids_ = grains.id;
  send_slots_.assign(ranks_, {});
  recv_slots_.assign(ranks_, {});
  owned_ = 0;
  for (std::size_t k = 0; k < grains.size(); ++k) {
    const double c = grains.position[k][slabs_.axis];
    const auto slot = static_cast<std::uint32_t>(k);
    if (ghost[k]) {
      recv_slots_[slabs_.owner(c)].push_back(slot);
      continue;
    }
    ++owned_;
    const auto [first, last] = slabs_.within(c, reach_);
    for (int r = first; r <= last; ++r)
      if (r != rank_) send_slots_[r].push_back(slot);
  }
  ghost_slots_.clear();
  for (const auto& s : recv_slots_) ghost_slots_.insert(ghost_slots_.end(), s.begin(), s.end());
  send_buf_.resize(ranks_);
  recv_buf_.resize(ranks_);
}

void DistributedWorld::exchange_ghosts(double& d2) {
  const double t0 = MPI_Wtime();
  const ParticleStore& p = world_.particles_as_stored();
  std::vector<MPI_Request> requests(1);
  // the rebuild test's reduction in flight with the ghosts: one wait for both
  MPI_Iallreduce(MPI_IN_PLACE, &d2, 1, MPI_DOUBLE, MPI_MAX, comm_, &requests[0]);
  for (int r = 0; r < ranks_; ++r) {
    if (recv_slots_[r].empty()) continue;
    recv_buf_[r].resize(9 * recv_slots_[r].size());
    requests.emplace_back();
    MPI_Irecv(recv_buf_[r].data(), static_cast<int>(recv_buf_[r].size()), MPI_DOUBLE, r, ghost_tag,
              comm_, &requests.back());
  }
  for (int r = 0; r < ranks_; ++r) {
    if (send_slots_[r].empty()) continue;
    std::vector<double>& b = send_buf_[r];
    b.clear();
    for (std::uint32_t k : send_slots_[r]) {
      const Vec3 &x = p.position[k], &v = p.velocity[k], &w = p.angular_velocity[k];
      b.insert(b.end(), {x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z()});
    }
    requests.emplace_back();
    MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_DOUBLE, r, ghost_tag, comm_, &requests.back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  ghost_x_.clear(), ghost_v_.clear(), ghost_w_.clear();
  for (int r = 0; r < ranks_; ++r)
    for (std::size_t q = 0; q < recv_slots_[r].size(); ++q) {
      const double* d = recv_buf_[r].data() + 9 * q;
      ghost_x_.emplace_back(d[0], d[1], d[2]);
      ghost_v_.emplace_back(d[3], d[4], d[5]);
      ghost_w_.emplace_back(d[6], d[7], d[8]);
    }
  world_.set_kinematics(ghost_slots_, ghost_x_, ghost_v_, ghost_w_);
  cost_.communication_seconds += MPI_Wtime() - t0;
}

void DistributedWorld::step() {
  const double t0 = MPI_Wtime();
  world_.begin_step();
  // the largest displacement of the owned grains since the build (the ghosts' are their owners')
  const ParticleStore& p = world_.particles_as_stored();
  const std::span<const Vec3> built = world_.neighbors().build_positions();
  const std::span<const unsigned char> ghost = world_.ghosts();
  double d2 = built.size() == p.size() ? 0.0 : inf;  // no list yet: rebuild
  if (built.size() == p.size())
    for (std::size_t k = 0; k < p.size(); ++k)
      if (!ghost[k]) d2 = std::max(d2, (p.position[k] - built[k]).squaredNorm());
  exchange_ghosts(d2);  // d2 becomes the largest over all ranks
  if (rebuild_due_ || !(d2 <= 0.25 * skin_ * skin_)) {
    world_.set_rebuild_displacement(d2);  // the automatic skin reads it
    migrate();
    world_.set_rebuild_displacement(inf);
    rebuild_due_ = false;
  } else {
    world_.set_rebuild_displacement(d2);
  }
  world_.finish_step();
  cost_.busy_seconds += MPI_Wtime() - t0;
}

void DistributedWorld::keep_step_sums(long energies_every) {
  world_.keep_step_sums(true, energies_every);
  sums_every_ = energies_every;
}

std::optional<std::string> DistributedWorld::runaway_grain() const {
  const double start = MPI_Wtime();
  std::string problem = world_.runaway_particle().value_or("");  // the grain named by its id
  int finder = problem.empty() ? ranks_ : rank_;
  const double t0 = MPI_Wtime();
  MPI_Allreduce(MPI_IN_PLACE, &finder, 1, MPI_INT, MPI_MIN, comm_);
  if (finder < ranks_) {
    int length = static_cast<int>(problem.size());
    MPI_Bcast(&length, 1, MPI_INT, finder, comm_);
    problem.resize(static_cast<std::size_t>(length));
    MPI_Bcast(problem.data(), length, MPI_CHAR, finder, comm_);
  }
  cost_.communication_seconds += MPI_Wtime() - t0;
  cost_.busy_seconds += MPI_Wtime() - start;
  if (finder == ranks_) return std::nullopt;
  return problem;
}

void DistributedWorld::rebalance(const GrainStates& mine) {
  std::vector<std::int64_t> load(ranks_);
  const std::int64_t n = static_cast<std::int64_t>(mine.size());
  MPI_Allgather(&n, 1, MPI_INT64_T, load.data(), 1, MPI_INT64_T, comm_);
  cost_.imbalance = imbalance(load);
  if (!(cost_.imbalance > rebalance_above)) return;
  const int a = slabs_.axis;
  double lo = inf, hi = -inf;
  for (const Vec3& x : mine.position)
    if (std::isfinite(x[a])) lo = std::min(lo, x[a]), hi = std::max(hi, x[a]);
  MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, comm_);
  MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, comm_);
  if (!(hi > lo)) return;
  const std::size_t bins = std::min<std::size_t>(65536, 256 * static_cast<std::size_t>(ranks_));
  std::vector<std::int64_t> counts(bins, 0);
  for (const Vec3& x : mine.position) {
    if (!std::isfinite(x[a])) continue;
    const double b = (x[a] - lo) / (hi - lo) * static_cast<double>(bins);
    ++counts[std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, b)))];
  }
  MPI_Allreduce(MPI_IN_PLACE, counts.data(), static_cast<int>(bins), MPI_INT64_T, MPI_SUM, comm_);
  slabs_.cuts = cuts_from_histogram(counts, lo, hi, ranks_);
  ++cost_.rebalances;
}

// Every grain to its owner, its copies to the ranks within reach; the worlds rebuilt.
void DistributedWorld::migrate() {
  const double t0 = MPI_Wtime();
  if (automatic_skin_) {  // the largest of the worlds' choices, for all
    skin_ = world_.automatic_skin();
    MPI_Allreduce(MPI_IN_PLACE, &skin_, 1, MPI_DOUBLE, MPI_MAX, comm_);
    world_.fix_skin(skin_);
    reach_ = reach_of(scene_.def, skin_);
  }
  const GrainStates mine = world_.export_grains();
  rebalance(mine);
  std::vector<std::vector<double>> out(ranks_);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const double c = mine.position[k][slabs_.axis];
    const int owner = slabs_.owner(c);
    pack_grain(mine, k, 0.0, out[owner]);
    const auto [first, last] = slabs_.within(c, reach_);
    for (int r = first; r <= last; ++r)
      if (r != owner) pack_grain(mine, k, 1.0, out[r]);
  }
  std::vector<int> send_count(ranks_), recv_count(ranks_), send_at(ranks_), recv_at(ranks_);
  for (int r = 0; r < ranks_; ++r) send_count[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm_);
  std::vector<double> send, recv;
  for (int r = 0; r < ranks_; ++r) {
    send_at[r] = static_cast<int>(send.size());
    send.insert(send.end(), out[r].begin(), out[r].end());
  }
  int total = 0;
  for (int r = 0; r < ranks_; ++r) recv_at[r] = total, total += recv_count[r];
  recv.resize(static_cast<std::size_t>(total));
  MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), MPI_DOUBLE, recv.data(),
                recv_count.data(), recv_at.data(), MPI_DOUBLE, comm_);
  std::vector<unsigned char> ghost;
  const GrainStates local = unpack_grains(recv, ghost);
  cost_.communication_seconds += MPI_Wtime() - t0;  // packing and unpacking included
  adopt(local, ghost);
  ++cost_.migrations;
}

void DistributedWorld::gather_kinematics(std::vector<Vec3>& x, std::vector<Vec3>& v,
                                         std::vector<Vec3>& w) const {
  const double t0 = MPI_Wtime();
  const ParticleStore& p = world_.particles_as_stored();
  const std::span<const unsigned char> ghost = world_.ghosts();
  std::vector<double> buf;
  buf.reserve(10 * owned_);
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (ghost[k]) continue;
    const Vec3 &a = p.position[k], &b = p.velocity[k], &c = p.angular_velocity[k];
    buf.insert(buf.end(), {static_cast<double>(ids_[k]), a.x(), a.y(), a.z(), b.x(), b.y(), b.z(),
                           c.x(), c.y(), c.z()});
  }
  const std::vector<double> all = gather_to_root(buf, comm_);
  x.clear(), v.clear(), w.clear();
  if (rank_ == 0) {
    x.resize(grains_), v.resize(grains_), w.resize(grains_);
    for (std::size_t q = 0; q + 10 <= all.size(); q += 10) {
      const auto id = static_cast<std::size_t>(all[q]);
      x[id] = {all[q + 1], all[q + 2], all[q + 3]};
      v[id] = {all[q + 4], all[q + 5], all[q + 6]};
      w[id] = {all[q + 7], all[q + 8], all[q + 9]};
    }
  }
  cost_.communication_seconds += MPI_Wtime() - t0;
  cost_.busy_seconds += MPI_Wtime() - t0;
  cost_.gather_seconds += MPI_Wtime() - t0;
  ++cost_.gathers;
}

GlobalEnergies DistributedWorld::energies(bool with_contact) const {
  const double start = MPI_Wtime();
  std::optional<World::StepSums> step = world_.step_sums();  // the owned grains' (ghosts left out)
  if (!step) {  // their own passes: velocity-Verlet's shadow term (verlet_shadow_term) likewise
    const ParticleStore& p = world_.particles_as_stored();
    const std::span<const unsigned char> ghost = world_.ghosts();
    double s = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!ghost[i])
        s += p.force[i].squaredNorm() * p.inv_mass[i] + p.moment[i].squaredNorm() * p.inv_inertia[i];
    step = World::StepSums{world_.kinetic_energy(), world_.potential_energy(),
                           0.125 * world_.dt() * world_.dt() * s, false};
  }
  double e[6] = {step->kinetic, step->potential, with_contact ? world_.contact_energy() : 0.0,
                 world_.dissipated_energy(), world_.wall_work(), step->verlet_shadow};
  const double t0 = MPI_Wtime();
  MPI_Allreduce(MPI_IN_PLACE, e, 6, MPI_DOUBLE, MPI_SUM, comm_);
  cost_.communication_seconds += MPI_Wtime() - t0;
  cost_.busy_seconds += MPI_Wtime() - start;
  const GlobalEnergies sums{e[0], e[1], e[2], e[3], e[4], e[5]};
  return sums;
}

void DistributedWorld::save_state(psy::StateArchive& out) const {
  const GrainStates mine = world_.export_grains();
  std::vector<double> buf;
  for (std::size_t k = 0; k < mine.size(); ++k) pack_grain(mine, k, 0.0, buf);
  const LedgerState own = world_.ledger();
  double ledger[4] = {own.last_nonelastic_power, own.last_wall_power, own.dissipated, own.wall_work};
  MPI_Reduce(rank_ == 0 ? MPI_IN_PLACE : ledger, ledger, 4, MPI_DOUBLE, MPI_SUM, 0, comm_);
  const std::vector<double> all = gather_to_root(buf, comm_);
  if (rank_ != 0) return;
  // The serial world of all grains, written as World::save_state writes it; the clock, the
  // list's counters and the skin are the local world's (the same on every rank).
  std::vector<unsigned char> flags;
  const GrainStates grains = unpack_grains(all, flags);
  World whole(scene_);
  whole.fix_skin(skin_);
  whole.import_grains(grains, std::vector<unsigned char>(grains.size(), 0));
  whole.set_ledger({ledger[0], ledger[1], ledger[2], ledger[3]});
  whole.save_state(out);
  psy::StateArchive here;
  world_.save_state(here);
  for (const char* name : {"steps", "rebuilds_since_order", "spin_free", "external_loads",
                           "neighbors/builds", "neighbors/candidates", "neighbors/built_at_step"})
    out.integers[name] = here.integers.at(name);
  for (const char* name : {"dt", "neighbors/skin", "neighbors/skin_stats"}) out.reals[name] = here.reals.at(name);
  std::vector<double> scalars = here.reals.at("scalars");
  std::copy(ledger, ledger + 4, scalars.begin());
  if (!std::isfinite(scalars[4])) scalars[4] = 0.0;  // a forced rebuild's displacement
  out.reals["scalars"] = scalars;
}

void DistributedWorld::restore_state(const psy::StateArchive& in) {
  psy::StateArchive a;
  if (rank_ == 0) a = in;
  broadcast_archive(a, 0, comm_);
  const auto order = a.integers.find("stable_id");
  if (order != a.integers.end() && !order->second.empty())
    throw std::invalid_argument("the checkpoint keeps its grains in spatial order (a serial run's "
                                "choice): continue it without mpirun");
  World whole(scene_);
  whole.restore_state(a);
  whole.fix_skin(skin_);
  const GrainStates all = whole.export_grains();
  const LedgerState ledger = whole.ledger();
  world_ = std::move(whole);
  world_.keep_step_sums(true, sums_every_);
  slabs_ = balanced_slabs(all.position, ranks_);
  distribute(all, ledger);
  rebuild_due_ = true;  // the checkpoint's list may have another skin
}

std::string DistributedWorld::cost_line() const {
  double mine[2] = {cost_.communication_seconds, cost_.busy_seconds};
  std::vector<double> all(2 * static_cast<std::size_t>(ranks_));
  MPI_Gather(mine, 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, 0, comm_);
  char gathers[160] = "";
  if (cost_.gathers > 0)
    std::snprintf(gathers, sizeof gathers, "frames gathered to rank 0 in %.3g s each (%ld); ",
                  cost_.gather_seconds / static_cast<double>(cost_.gathers), cost_.gathers);
  if (rank_ != 0) return {};
  double comm = 0.0, step = 0.0, slowest = 0.0;
  for (int r = 0; r < ranks_; ++r) {
    comm += all[2 * r], step += all[2 * r + 1];
    slowest = std::max(slowest, all[2 * r + 1] - all[2 * r]);
  }
  const double mean_compute = (step - comm) / ranks_;
  char line[400];
  std::snprintf(line, sizeof line,
                "%d ranks (slabs along %c): communication %.1f %% of the ranks' time (waits for "
                "slower ranks included), load imbalance %.3f in compute time (slowest rank over "
                "the mean) and %.3f in grains at the last migration, %ld migrations, %ld cut "
                "moves; ",
                ranks_, "xyz"[slabs_.axis], step > 0.0 ? 100.0 * comm / step : 0.0,
                mean_compute > 0.0 ? slowest / mean_compute : 0.0, cost_.imbalance, cost_.migrations,
                cost_.rebalances);
  return line + std::string(gathers) + world_.neighbor_summary();
}

}  // namespace psy::domain
