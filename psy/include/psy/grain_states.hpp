#pragma once
// The whole state of a set of grains as plain arrays, keyed by global id: what a grain carries
// when it moves between worlds (domain decomposition, psy/include/psy/domain/). One entry per
// grain in ascending id; the pairs and wall candidates of grain k are the CSR rows
// [pair_row[k], pair_row[k + 1]) and [wall_row[k], wall_row[k + 1]).
//
// A pair belongs to its first grain (the lower id), as in the Verlet list (neighbor_list.hpp):
// grain k lists the partners of higher id that its world's list holds, with the pair's
// tangential history and contact state. No MPI here: World::export_grains / import_grains
// (psy/src/grain_exchange.cpp) are the seam; the serial engine never calls them.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "psy/vec.hpp"

namespace psy {

struct GrainStates {
  std::vector<std::uint32_t> id;  // global id: the index into SceneDef::particles
  // kinematics, and the loads of the last step (the next opening kick's)
  std::vector<Vec3> position, velocity, angular_velocity;  // [m], [m/s], [rad/s]
  std::vector<Eigen::Vector4d> orientation;                // unit quaternion, coeffs (x y z w)
  std::vector<Vec3> force, moment;                         // [N], [N m]
  std::vector<Vec3> external_force, external_moment;       // f_str, m_str of Eq. (2-3)
  std::vector<Vec3> build_position;  // at the neighbour list's last build [m]
  // Listed pairs whose first grain is this one: partner id, history h [m], state
  // (detail::pair_touching | pair_interacting, psy/src/pair_collect.hpp).
  std::vector<std::uint32_t> pair_row{0};
  std::vector<std::uint32_t> pair_partner;
  std::vector<Vec3> pair_history;
  std::vector<unsigned char> pair_state;
  // Wall candidates: plane index, stick-slip history [m], touching last step.
  std::vector<std::uint32_t> wall_row{0};
  std::vector<std::uint16_t> wall_plane;
  std::vector<Vec3> wall_history;
  std::vector<unsigned char> wall_touching;

  std::size_t size() const { return id.size(); }
  void clear() { *this = GrainStates{}; }
};

// The energy ledger of a world (World::dissipated_energy, wall_work) with the load powers of
// its last closing kick, which the next opening kick books (the trapezoidal rule's).
struct LedgerState {
  double last_nonelastic_power = 0.0, last_wall_power = 0.0;  // [W]
  double dissipated = 0.0, wall_work = 0.0;                   // [J]
};

}  // namespace psy
