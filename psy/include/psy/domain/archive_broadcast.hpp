#pragma once
// A StateArchive from the root to every rank (a restart reads the checkpoint on the root).
#include <mpi.h>

#include "psy/state_archive.hpp"

namespace psy::domain {

void broadcast_archive(psy::StateArchive& a, int root, MPI_Comm comm);

}  // namespace psy::domain
