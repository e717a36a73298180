// Spatial order of the grains in memory: at neighbour-list rebuilds the slots are re-sorted
// along a Morton (Z-order) curve of cells one neighbour reach wide, so that the grains a pair
// loop touches together sit close in every per-particle array. Behind stable ids
// (World::stable_id_): particle_snapshot(), set_external_loads, the result file and every
// index a user sees stay in id order; pair and wall histories move with their grains.
// The sums over a particle's contacts then run in another order than without the sort: the
// results agree to rounding, not to the bit (tests/psy/test_spatial_order.cpp).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "psy/world.hpp"

#include "pair_collect.hpp"

namespace psy {

namespace {

// Bytes per grain that the pair stage reads or writes at random: x, v, omega, f, m, the
// non-elastic force (3 doubles each) and r.
constexpr double pair_stage_bytes = 6 * 24 + 8;
// Rebuilds between two sorts: grains travel about skin/2 between rebuilds, so the order decays
// over many; the sort (O(N log N) and a copy of every array) then costs well under 1 %.
constexpr long rebuilds_per_sort = 20;
// Mean distance between consecutive slots, in neighbour reaches, past which the order is lost
// (a lattice stored row by row: about 2; grains in random order: about the box size).
constexpr double lost_order_reaches = 4.0;
// Pair-stage data per L2 cache above which the pair loop prefetches (see choose_spatial_order).
constexpr double prefetch_l2_factor = 4.0;

double l2_cache_bytes() {
  const long l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
  return l2 > 0 ? static_cast<double>(l2) : 1024.0 * 1024.0;  // 1 MiB when not reported
}

// Spreads the low 21 bits of v to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// order[k]: the current slot that goes to slot k (by Morton code of the cell, then slot).
std::vector<std::uint32_t> morton_order(std::span<const Vec3> x, double cell) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  for (const Vec3& p : x) lo = lo.cwiseMin(p);
  const double inv = 1.0 / cell;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::clamp((x[i][a] - lo[a]) * inv, 0.0, double(0x1fffff));
      code |= spread_bits(static_cast<std::uint64_t>(c == c ? c : 0.0)) << a;  // NaN: cell 0
    }
    key[i] = {code, static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<std::uint32_t> order(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) order[k] = key[k].second;
  return order;
}

template <class T>
void gather(std::vector<T>& v, std::span<const std::uint32_t> order) {
  if (v.size() != order.size()) return;  // not sized for the particles (unused)
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

void gather(ParticleStore& p, std::span<const std::uint32_t> order) {
  gather(p.position, order), gather(p.velocity, order), gather(p.angular_velocity, order);
  gather(p.orientation, order), gather(p.force, order), gather(p.moment, order);
  gather(p.radius, order), gather(p.mass, order), gather(p.inv_mass, order);
  gather(p.inv_inertia, order), gather(p.material, order);
}

}  // namespace

void World::choose_spatial_order() {
  const std::size_t n = particles_.size();
  const double bytes = pair_stage_bytes * static_cast<double>(n), l2 = l2_cache_bytes();
  rebuilds_since_order_ = rebuilds_per_sort - 1;  // the first rebuild checks
  char line[320];
  switch (def_.spatial_order) {
    case SpatialOrder::off:
      spatial_order_ = false;
      std::snprintf(line, sizeof line,
                    "grains stored in id order (spatial order off in the definition)");
      break;
    case SpatialOrder::on:
      spatial_order_ = n > 1;
      std::snprintf(line, sizeof line,
                    "grains stored along a Morton curve, re-sorted every %ld neighbour-list "
                    "rebuilds (spatial order on in the definition)", rebuilds_per_sort);
      break;
    case SpatialOrder::automatic:
      spatial_order_ = bytes > l2;
      if (spatial_order_)
        std::snprintf(line, sizeof line,
                      "grains re-sorted along a Morton curve when their order has lost its "
                      "locality (mean gap between slots > %g neighbour reaches; checked every "
                      "%ld neighbour-list rebuilds): their pair-stage data (%.3g MB) exceed the "
                      "L2 cache (%.3g MB)", lost_order_reaches, rebuilds_per_sort, bytes / 1e6,
                      l2 / 1e6);
      else
        std::snprintf(line, sizeof line,
                      "grains stored in id order: their pair-stage data (%.3g MB) fit the L2 "
                      "cache (%.3g MB)", bytes / 1e6, l2 / 1e6);
      break;
  }
  spatial_order_reason_ = line;
  // Prefetching the second grains' data in the pair loop pays once the grains' data are well
  // beyond the L2 cache (50k grains, 7.6 MB: 8 % less CPU time) and costs about 1 % where they
  // nearly fit (10k, 1.5 MB).
  pair_prefetch_ = bytes > prefetch_l2_factor * l2;
  std::snprintf(line, sizeof line,
                "; the pair loop %s the second grains' data (pair-stage data %s %g x the L2 "
                "cache); %s",
                pair_prefetch_ ? "prefetches" : "does not prefetch",
                pair_prefetch_ ? "exceed" : "within", prefetch_l2_factor,
                detail::collect_pairs_path());
  prefetch_reason_ = line;
  spatial_order_reason_ += prefetch_reason_;
}

// External loads are set by index every step by their owner (the coupling), which reads the
// grains by index every step too: the id-order copy of particle_snapshot() would then be made
// every step. The grains stay in their present order from then on.
void World::stop_spatial_order() {
  if (!spatial_order_) return;
  spatial_order_ = false;
  spatial_order_reason_ = stable_id_.empty()
                              ? "grains stored in id order: external loads are set by index"
                              : "grains kept in their last spatial order: external loads are "
                                "set by index";
  spatial_order_reason_ += prefetch_reason_;
}

// Checked at the first rebuild of a run and every rebuilds_per_sort-th after it. Automatic:
// only once the stored order has lost its locality, i.e. consecutive slots lie farther apart
// than lost_order_reaches neighbour reaches on average. An order that has it (a lattice in
// rows, a sorted bed) is kept: its pair partners form regular streams that the prefetcher
// follows, and a Morton order measured slower there (1M-grain lattice: pair stage 8.2 ->
// 14.4 s) but faster on the same grains in random order (50k: 3.5-4.1 -> 2.7-3.0 CPU s).
bool World::spatial_order_due() {
  if (!spatial_order_ || sleepers_ > 0) return false;  // waits while grains sleep (frozen pairs by slot)
  if (++rebuilds_since_order_ < rebuilds_per_sort) return false;
  rebuilds_since_order_ = 0;
  if (def_.spatial_order == SpatialOrder::on) return true;
  const std::vector<Vec3>& x = particles_.position;
  double gap = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) gap += (x[k] - x[k - 1]).norm();
  double r_max = 0.0;
  for (double r : particles_.radius) r_max = std::max(r_max, r);
  const double reach = std::max(2.0 * r_max, near_field_cutoff_) + skin_;
  return gap > lost_order_reaches * reach * static_cast<double>(x.size() - 1);
}

void World::apply_spatial_order() {
  const std::size_t n = particles_.size();
  double r_max = 0.0;
  for (double r : particles_.radius) r_max = std::max(r_max, r);
  const std::vector<std::uint32_t> order =
      morton_order(particles_.position, std::max(2.0 * r_max, near_field_cutoff_) + skin_);
  std::vector<std::uint32_t> new_of_old(n);
  for (std::size_t k = 0; k < n; ++k) new_of_old[order[k]] = static_cast<std::uint32_t>(k);

  if (stable_id_.empty()) {
    stable_id_.resize(n);
    std::iota(stable_id_.begin(), stable_id_.end(), 0u);
  }
  gather(stable_id_, order);
  gather(particles_, order);
  gather(external_force_, order), gather(external_moment_, order);
  if (!applied_force_.empty()) gather(applied_force_, order);
  gather(dissipative_force_, order);
  gather(wall_dissipative_power_, order), gather(wall_power_, order);
  if (sleep_.enabled)  // no sleepers now (spatial_order_due): the rest checks' state only
    gather(quiet_since_, order), gather(quiet_position_, order), gather(check_velocity_, order);
  neighbors_.renumber(new_of_old);

  // Wall candidates: row k is the old row of order[k]; each candidate keeps its history.
  if (wall_candidate_row_.size() == n + 1) {
    std::vector<std::uint32_t> row(n + 1, 0);
    std::vector<std::uint16_t> cand;
    std::vector<Vec3> history;
    std::vector<unsigned char> touching;
    cand.reserve(wall_candidates_.size());
    history.reserve(wall_candidates_.size());
    touching.reserve(wall_candidates_.size());
    for (std::size_t k = 0; k < n; ++k) {
      for (std::uint32_t c = wall_candidate_row_[order[k]]; c < wall_candidate_row_[order[k] + 1];
           ++c) {
        cand.push_back(wall_candidates_[c]);
        history.push_back(wall_history_[c]);
        touching.push_back(wall_touching_[c]);
      }
      row[k + 1] = static_cast<std::uint32_t>(cand.size());
    }
    wall_candidate_row_.swap(row);
    wall_candidates_.swap(cand);
    wall_history_.swap(history);
    wall_touching_.swap(touching);
  }
}

void World::restore_slot_order(const std::vector<std::uint32_t>& ids) {
  const std::size_t n = particles_.size();
  if (!ids.empty() && ids.size() != n) throw std::invalid_argument("the checkpoint's grain order holds another grain count");
  std::vector<std::uint32_t> slot_of_id(n, static_cast<std::uint32_t>(n));
  for (std::size_t k = 0; k < n; ++k) slot_of_id[stable_id_.empty() ? k : stable_id_[k]] = static_cast<std::uint32_t>(k);
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t id = ids.empty() ? static_cast<std::uint32_t>(k) : ids[k];
    if (id >= n || slot_of_id[id] >= n) throw std::invalid_argument("the checkpoint's grain order is not a permutation");
    order[k] = slot_of_id[id];
    slot_of_id[id] = static_cast<std::uint32_t>(n);  // each id once
  }
  gather(particles_, order);  // the static data (radius, mass, material) into the saved slots
  stable_id_ = ids;
  ++state_version_;
}

ParticleStore World::particle_snapshot() const {
  ParticleStore out;
  snapshot_particles(out);
  return out;
}

void World::snapshot_particles(ParticleStore& out) const {
  snapshot_field(&ParticleStore::position, out.position);
  snapshot_field(&ParticleStore::velocity, out.velocity);
  snapshot_field(&ParticleStore::angular_velocity, out.angular_velocity);
  snapshot_field(&ParticleStore::orientation, out.orientation);
  snapshot_field(&ParticleStore::force, out.force), snapshot_field(&ParticleStore::moment, out.moment);
  snapshot_field(&ParticleStore::radius, out.radius), snapshot_field(&ParticleStore::mass, out.mass);
  snapshot_field(&ParticleStore::inv_mass, out.inv_mass);
  snapshot_field(&ParticleStore::inv_inertia, out.inv_inertia);
  snapshot_field(&ParticleStore::material, out.material);
}

}  // namespace psy
