#pragma once
// Grains as flat records of doubles, to move between ranks (migration, ghosts, the gathers
// of a checkpoint). No MPI here. Ids, counts and flags travel as doubles: exact below 2^53.
//
// A record: id, flag, pairs P, walls W; position, velocity, angular velocity, orientation (4),
// force, moment, external force and moment, build position; P x (partner, history, state);
// W x (plane, history, touching).
#include <span>
#include <vector>

#include "psy/grain_states.hpp"

namespace psy::domain {

// Grain k of g with `flag` (the receiver's: 0 owned, 1 ghost) at the end of out.
void pack_grain(const GrainStates& g, std::size_t k, double flag, std::vector<double>& out);
// Every record of buf, in ascending id, with their flags.
GrainStates unpack_grains(std::span<const double> buf, std::vector<unsigned char>& flags);

}  // namespace psy::domain
