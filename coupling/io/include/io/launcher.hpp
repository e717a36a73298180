#pragma once
// The rank count a parallel launcher gave this process (mpirun of Open MPI, or a PMI launcher),
// read from its environment before MPI is started: 1 outside one. The executables start MPI
// only under a launcher, so that a plain run never touches it.
#include <algorithm>
#include <cstdlib>

namespace io {

inline int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  return 1;
}

}  // namespace io
