#pragma once
// The psy executable's simulation on MPI ranks (psy/include/psy/domain/distributed_world.hpp):
// the same result file as the serial one, written by rank 0 from the gathered grains in id
// order, with the root attribute `ranks`.
#include <memory>
#include <string>

#include "io/run_loop.hpp"
#include "psy/scene_def.hpp"

namespace io {

// Sleeping grains (/solver/sleep) are refused (CaseError naming `case_file`).
std::unique_ptr<Simulation> make_distributed_granular(const psy::SceneDef& scene, bool quiet,
                                                     const std::string& case_file);
// The rank's role for run_program (share and barrier on MPI_COMM_WORLD).
RankRole world_rank_role();

}  // namespace io
