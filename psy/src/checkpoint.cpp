// Restart checkpoints of psy (world.hpp, neighbor_list.hpp): the state a step reads that the
// definition does not give, written into and read back from a psy::StateArchive.
#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "psy/neighbor_list.hpp"
#include "psy/world.hpp"
#include "pair_blocks.hpp"
#include "pair_collect.hpp"

namespace psy {

namespace {

// The shortest text that reads back as `v` (so that two different steps never print alike).
std::string exact(double v) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

std::invalid_argument mismatch(const std::string& what) {
  return std::invalid_argument("the checkpoint does not belong to this case: " + what);
}

}  // namespace

void NeighborList::save_state(psy::StateArchive& out, const std::string& prefix) const {
  out.put_integers(prefix + "first", i_);
  out.put_integers(prefix + "second", j_);
  out.put_integers(prefix + "row", row_);
  out.put_all(prefix + "history", history_);
  out.put_all(prefix + "build_positions", x_at_build_);
  out.put(prefix + "skin", skin_);
  out.put_integer(prefix + "builds", builds_);
  out.put_integer(prefix + "candidates", static_cast<std::int64_t>(candidates_));
}

namespace {

// CSR rows: from 0, never decreasing, ending at `entries`.
void check_rows(const std::vector<std::uint32_t>& row, std::size_t entries, const std::string& what) {
  if (row.empty()) return;
  bool ordered = row.front() == 0 && row.back() == entries;
  for (std::size_t k = 1; ordered && k < row.size(); ++k) ordered = row[k] >= row[k - 1];
  if (!ordered) throw mismatch("its " + what + " rows do not run from 0 to the " + std::to_string(entries) + " entries");
}

}  // namespace

void NeighborList::restore_state(const psy::StateArchive& in, const std::string& prefix,
                                 std::size_t particles) {
  const auto last = static_cast<std::int64_t>(particles) - 1;
  in.get_integers_in(prefix + "first", i_, -1, 0, last);
  const long pairs = static_cast<long>(i_.size());
  in.get_integers_in(prefix + "second", j_, pairs, 0, last);
  in.get_integers_in(prefix + "row", row_, -1, 0, pairs);
  in.get_all(prefix + "history", history_, pairs);
  in.get_all(prefix + "build_positions", x_at_build_);
  if (!row_.empty() && row_.size() != particles + 1)
    throw mismatch("its neighbour list has " + std::to_string(row_.size() - 1) + " rows for " +
                   std::to_string(particles) + " particles");
  check_rows(row_, i_.size(), "neighbour list");
  skin_ = in.real(prefix + "skin");
  builds_ = static_cast<long>(in.integer_in(prefix + "builds", 0, kMaxRestoredCount));
  // absent from checkpoints written before the automatic skin: its first choice then
  // counts no distance tests of the build
  const bool counted = in.integers.count(prefix + "candidates") != 0;
  candidates_ = counted ? static_cast<std::size_t>(in.integer_in(prefix + "candidates", 0, kMaxRestoredCount)) : 0;
}

void World::save_state(psy::StateArchive& out) const {
  const ParticleStore& p = particles_;  // in slot order (reorder.cpp)
  out.put_integers("stable_id", stable_id_);
  out.put_integer("spatial_order", spatial_order_ ? 1 : 0);
  out.put_integer("rebuilds_since_order", rebuilds_since_order_);
  out.put_all("position", p.position);
  out.put_all("velocity", p.velocity);
  out.put_all("angular_velocity", p.angular_velocity);
  std::vector<Eigen::Vector4d> q(p.orientation.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = p.orientation[i].coeffs();
  out.put_all("orientation", q);
  out.put_all("force", p.force);  // of the previous step: the opening half-kick's
  out.put_all("moment", p.moment);
  out.put_all("external_force", external_force_);
  out.put_all("external_moment", external_moment_);
  out.put_integer("external_loads", external_loads_ ? 1 : 0);
  if (!applied_force_.empty()) {  // only when set: the checkpoints of other runs are unchanged
    out.put_all("applied_force", applied_force_);
    out.put("applied_work", applied_work_);
  }
  out.put_integer("spin_free", spin_free_ ? 1 : 0);
  neighbors_.save_state(out, "neighbors/");
  out.put_integer("neighbors/built_at_step", built_at_step_);
  out.put_all("neighbors/skin_stats", std::vector<double>(skin_stats_.begin(), skin_stats_.end()));
  out.put_integers("pair_state", pair_active_);
  out.put_integers("wall/candidate_row", wall_candidate_row_);
  out.put_integers("wall/candidates", wall_candidates_);
  out.put_integers("wall/particles", wall_particles_);
  out.put_all("wall/history", wall_history_);
  out.put_integers("wall/touching", wall_touching_);
  // the ledger (its last load powers: the trapezoidal rule's), the rebuild test, the clock
  out.put_all("scalars", std::vector<double>{last_power_.nonelastic, last_power_.wall, dissipated_, wall_work_,
                                             max_displacement2_, position_time_, time_});
  out.put("dt", dt_);
  out.put_integer("steps", steps_);
  save_sleep_state(out);
}

// Sleeping grains (sleep_stage.cpp): only when on, so that other checkpoints are unchanged.
void World::save_sleep_state(psy::StateArchive& out) const {
  if (!sleep_.enabled) return;
  out.put_integers("sleep/asleep", asleep_);
  out.put_all("sleep/quiet_since", quiet_since_);
  out.put_all("sleep/rest_force", rest_force_);
  out.put_all("sleep/quiet_position", quiet_position_);
  out.put_all("sleep/check_velocity", check_velocity_);
  out.put_all("sleep/unbalance", unbalance_);
  std::vector<std::uint32_t> pairs;
  std::vector<Vec3> force;
  std::vector<double> energy;
  for (const FrozenPair& e : frozen_) {
    pairs.push_back(e.i), pairs.push_back(e.j);
    force.push_back(e.force), energy.push_back(e.energy);
  }
  out.put_integers("sleep/frozen_pairs", pairs);
  out.put_all("sleep/frozen_force", force);
  out.put_all("sleep/frozen_energy", energy);
  out.put_all("sleep/scalars", std::vector<double>{frozen_energy_, grain_steps_asleep_});
  out.put_integers("sleep/counts", std::vector<std::int64_t>{sleep_events_, wake_events_, sleep_changed_ ? 1 : 0,
                                                             wakes_by_contact_, wakes_by_force_});
}

void World::restore_sleep_state(const psy::StateArchive& in) {
  const long n = static_cast<long>(particles_.size());
  const bool saved = in.integers.count("sleep/asleep") != 0;
  if (saved && !sleep_.enabled)
    throw mismatch("it holds sleeping grains, and sleep is off in this case");
  frozen_.clear();
  asleep_.assign(particles_.size(), 0);
  sleepers_ = 0;
  if (!saved) {  // written with sleep off: every grain awake, at rest since now
    quiet_since_.assign(particles_.size(), time_);
    quiet_position_ = particles_.position;
    check_velocity_ = particles_.velocity;
    unbalance_.assign(particles_.size(), Vec3::Zero());
    list_sleep_boundary();
    return;
  }
  in.get_integers_in("sleep/asleep", asleep_, n, 0, 1);
  in.get_all("sleep/quiet_since", quiet_since_, n);
  in.get_all("sleep/rest_force", rest_force_, n);
  in.get_all("sleep/quiet_position", quiet_position_, n);
  in.get_all("sleep/check_velocity", check_velocity_, n);
  in.get_all("sleep/unbalance", unbalance_, n);
  std::vector<std::uint32_t> pairs;
  in.get_integers_in("sleep/frozen_pairs", pairs, -1, 0, n - 1);
  const long count = static_cast<long>(pairs.size() / 2);
  std::vector<Vec3> force;
  std::vector<double> energy, scalars;
  in.get_all("sleep/frozen_force", force, count);
  in.get_all("sleep/frozen_energy", energy, count);
  for (long k = 0; k < count; ++k) frozen_.push_back({pairs[2 * k], pairs[2 * k + 1], force[k], energy[k]});
  in.get_all("sleep/scalars", scalars, 2);
  frozen_energy_ = scalars[0], grain_steps_asleep_ = scalars[1];
  std::vector<std::int64_t> counts;
  in.get_integers("sleep/counts", counts, 5);
  sleep_events_ = static_cast<long>(counts[0]), wake_events_ = static_cast<long>(counts[1]);
  wakes_by_contact_ = static_cast<long>(counts[3]), wakes_by_force_ = static_cast<long>(counts[4]);
  awake_.clear();
  for (long i = 0; i < n; ++i) {
    if (asleep_[i]) ++sleepers_;
    else awake_.push_back(static_cast<std::uint32_t>(i));
  }
  list_sleep_boundary();
  sleep_changed_ = counts[2] != 0;
}

void World::restore_state(const psy::StateArchive& in) {
  sums_version_ = health_version_ = -1;  // the step sums are of the next step's state
  ParticleStore& p = particles_;
  const long n = static_cast<long>(p.size());
  if (in.real("dt") != dt_)
    throw mismatch("its psy step " + exact(in.real("dt")) + " s differs from the case's " + exact(dt_) + " s");
  std::vector<std::uint32_t> ids;
  in.get_integers_in("stable_id", ids, -1, 0, n - 1);
  restore_slot_order(ids);
  spatial_order_ = in.integer_in("spatial_order", 0, 1) != 0;
  rebuilds_since_order_ = static_cast<long>(in.integer_in("rebuilds_since_order", 0, kMaxRestoredCount));
  in.get_all("position", p.position, n);
  in.get_all("velocity", p.velocity, n);
  in.get_all("angular_velocity", p.angular_velocity, n);
  std::vector<Eigen::Vector4d> q;
  in.get_all("orientation", q, n);
  for (std::size_t i = 0; i < q.size(); ++i) p.orientation[i].coeffs() = q[i];
  in.get_all("force", p.force, n);
  in.get_all("moment", p.moment, n);
  in.get_all("external_force", external_force_, n);
  in.get_all("external_moment", external_moment_, n);
  external_loads_ = in.integer_in("external_loads", 0, 1) != 0;
  applied_force_.clear();
  applied_work_ = 0.0;
  if (in.reals.count("applied_force") != 0) {
    in.get_all("applied_force", applied_force_, n);
    applied_work_ = in.real("applied_work");
  }
  spin_free_ = in.integer_in("spin_free", 0, 1) != 0;
  neighbors_.restore_state(in, "neighbors/", p.size());
  if (neighbors_.builds() > 0) skin_ = neighbors_.skin();  // the automatic one may differ from the first
  steps_ = static_cast<long>(in.integer_in("steps", 0, kMaxRestoredCount));
  // Absent from checkpoints written before the automatic skin: the list's life then counts
  // from the restart, and the skin statistics start from the list's skin.
  built_at_step_ = in.integers.count("neighbors/built_at_step") != 0
                       ? static_cast<long>(in.integer_in("neighbors/built_at_step", 0, steps_))
                       : steps_;
  if (in.reals.count("neighbors/skin_stats") != 0) {
    std::vector<double> stats;
    in.get_all("neighbors/skin_stats", stats, static_cast<long>(skin_stats_.size()));
    std::copy(stats.begin(), stats.end(), skin_stats_.begin());
  } else {
    skin_stats_ = {1.0, skin_, skin_, skin_};
  }
  pair_blocks_->clear();
  in.get_integers_in("pair_state", pair_active_, static_cast<long>(neighbors_.size()), 0,
                     detail::pair_interacting | detail::pair_touching);
  in.get_integers_in("wall/candidates", wall_candidates_, -1, 0, static_cast<std::int64_t>(walls_.size()) - 1);
  const long candidates = static_cast<long>(wall_candidates_.size());
  in.get_integers_in("wall/candidate_row", wall_candidate_row_, n + 1, 0, candidates);
  check_rows(wall_candidate_row_, wall_candidates_.size(), "wall candidate");
  in.get_integers_in("wall/particles", wall_particles_, -1, 0, n - 1);
  in.get_all("wall/history", wall_history_, candidates);
  in.get_integers_in("wall/touching", wall_touching_, candidates, 0, 1);
  std::vector<double> v;
  in.get_all("scalars", v, 7);
  last_power_ = {v[0], v[1]};
  dissipated_ = v[2], wall_work_ = v[3], max_displacement2_ = v[4], position_time_ = v[5], time_ = v[6];
  restore_sleep_state(in);
}

}  // namespace psy
