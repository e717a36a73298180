// The seam of domain decomposition (world.hpp, grain_states.hpp): a world's grains out as plain
// arrays keyed by global id, and a world rebuilt around another set of them. Nothing here
// talks to other processes (psy/src/domain/ does); a serial run never calls it.
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "pair_blocks.hpp"
#include "psy/neighbor_list.hpp"
#include "psy/world.hpp"

namespace psy {

void NeighborList::assign(std::vector<std::uint32_t> row, std::vector<std::uint32_t> second,
                          std::vector<Vec3> history, std::vector<Vec3> build_positions,
                          double skin, long builds) {
  row_ = std::move(row);
  j_ = std::move(second);
  history_ = std::move(history);
  x_at_build_ = std::move(build_positions);
  i_.resize(j_.size());
  for (std::size_t i = 0; i + 1 < row_.size(); ++i)
    for (std::uint32_t p = row_[i]; p < row_[i + 1]; ++p) i_[p] = static_cast<std::uint32_t>(i);
  skin_ = skin;
  builds_ = builds;
  candidates_ = 0;
}

GrainStates World::export_grains() const {
  if (!stable_id_.empty())
    throw std::logic_error("psy::World::export_grains: the grains are in spatial order");
  const ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const bool listed = neighbors_.build_positions().size() == n;
  const bool walls = wall_candidate_row_.size() == n + 1;
  GrainStates g;
  for (std::size_t k = 0; k < n; ++k) {
    if (!ghost_.empty() && ghost_[k]) continue;
    g.id.push_back(global_id_.empty() ? static_cast<std::uint32_t>(k) : global_id_[k]);
    g.position.push_back(p.position[k]);
    g.velocity.push_back(p.velocity[k]);
    g.angular_velocity.push_back(p.angular_velocity[k]);
    g.orientation.push_back(p.orientation[k].coeffs());
    g.force.push_back(p.force[k]);
    g.moment.push_back(p.moment[k]);
    g.external_force.push_back(external_force_[k]);
    g.external_moment.push_back(external_moment_[k]);
    g.build_position.push_back(listed ? neighbors_.build_positions()[k] : p.position[k]);
    if (listed)
      for (std::uint32_t q = neighbors_.row_begin(k); q < neighbors_.row_begin(k + 1); ++q) {
        const std::uint32_t j = neighbors_.second(q);
        g.pair_partner.push_back(global_id_.empty() ? j : global_id_[j]);
        g.pair_history.push_back(neighbors_.history()[q]);
        g.pair_state.push_back(pair_active_[q]);
      }
    g.pair_row.push_back(static_cast<std::uint32_t>(g.pair_partner.size()));
    if (walls)
      for (std::uint32_t c = wall_candidate_row_[k]; c < wall_candidate_row_[k + 1]; ++c) {
        g.wall_plane.push_back(wall_candidates_[c]);
        g.wall_history.push_back(wall_history_[c]);
        g.wall_touching.push_back(wall_touching_[c]);
      }
    g.wall_row.push_back(static_cast<std::uint32_t>(g.wall_plane.size()));
  }
  return g;
}

void World::import_grains(const GrainStates& g, std::vector<unsigned char> ghost) {
  if (!stable_id_.empty() || !applied_force_.empty() || sleep_.enabled)
    throw std::logic_error(
        "psy::World::import_grains: needs the grains in id order, no applied forces and no sleeping grains");
  spatial_order_ = false;  // the grains stay in ascending id from now on
  const std::size_t n = g.size();
  if (ghost.size() != n) throw std::invalid_argument("psy::World::import_grains: one ghost flag per grain");
  ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && !(g.id[k - 1] < g.id[k]))
      throw std::invalid_argument("psy::World::import_grains: ids not ascending");
    const ParticleDef& d = def_.particles.at(g.id[k]);
    p.add(g.position[k], g.velocity[k], g.angular_velocity[k], d.radius,
          def_.materials.at(d.material).density, d.material);
    p.orientation[k].coeffs() = g.orientation[k];
    p.force[k] = g.force[k];
    p.moment[k] = g.moment[k];
  }
  particles_ = std::move(p);
  external_force_ = g.external_force;
  external_moment_ = g.external_moment;
  global_id_ = g.id;
  ghost_ = std::move(ghost);
  dissipative_force_.assign(n, Vec3::Zero());
  wall_dissipative_power_.assign(n, 0.0);
  wall_power_.assign(n, 0.0);
  // The pairs whose partner is here, in local slots (ids ascend with the slots).
  std::vector<std::uint32_t> row(n + 1, 0), second;
  std::vector<Vec3> history;
  pair_active_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::uint32_t q = g.pair_row[k]; q < g.pair_row[k + 1]; ++q) {
      const auto it = std::lower_bound(g.id.begin() + static_cast<long>(k) + 1, g.id.end(), g.pair_partner[q]);
      if (it == g.id.end() || *it != g.pair_partner[q]) continue;  // out of reach: apart
      second.push_back(static_cast<std::uint32_t>(it - g.id.begin()));
      history.push_back(g.pair_history[q]);
      pair_active_.push_back(g.pair_state[q]);
    }
    row[k + 1] = static_cast<std::uint32_t>(second.size());
  }
  neighbors_.assign(std::move(row), std::move(second), std::move(history), g.build_position, skin_,
                    neighbors_.builds());
  pair_blocks_->clear();
  wall_candidate_row_ = g.wall_row;
  wall_candidates_ = g.wall_plane;
  wall_history_ = g.wall_history;
  wall_touching_ = g.wall_touching;
  wall_particles_.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (wall_candidate_row_[k + 1] > wall_candidate_row_[k]) wall_particles_.push_back(static_cast<std::uint32_t>(k));
  ++state_version_;
}

void World::set_kinematics(std::span<const std::uint32_t> slots, std::span<const Vec3> x,
                           std::span<const Vec3> v, std::span<const Vec3> w) {
  ParticleStore& p = particles_;
  for (std::size_t q = 0; q < slots.size(); ++q) {
    const std::uint32_t k = slots[q];
    p.position[k] = x[q], p.velocity[k] = v[q], p.angular_velocity[k] = w[q];
  }
  ++state_version_;
}

void World::finish_step() {
  if (!mid_step_) throw std::logic_error("psy::World::finish_step: begin_step() first");
  finish_stages();
}

void World::fix_skin(double skin) {
  auto_skin_ = false;
  skin_ = skin;
}

void World::set_ledger(const LedgerState& s) {
  last_power_ = {s.last_nonelastic_power, s.last_wall_power};
  dissipated_ = s.dissipated;
  wall_work_ = s.wall_work;
}

}  // namespace psy
