#pragma once
// The psy executable's simulation on MPI ranks (psy/include/psy/domain/distributed_world.hpp):
// the same result file as the serial one, written by rank 0 from the gathered grains in id
// order, with the root attribute `ranks`.
#include <memory>

#include "io/run_loop.hpp"
#include "psy/scene_def.hpp"

namespace io {

std::unique_ptr<Simulation> make_distributed_granular(const psy::SceneDef& scene, bool quiet);
// The rank's role for run_program (share and barrier on MPI_COMM_WORLD).
RankRole world_rank_role();

}  // namespace io
