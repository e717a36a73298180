#pragma once
// The host's entry point: a whole case (grains only, rods only, or both) as one simulation.
#include <memory>

#include "coupling/coupled_simulation.hpp"
#include "coupling/coupling_def.hpp"
#include "io/run_loop.hpp"

namespace coupling {

// Builds the coupled simulation of `def` (Sect. 5). Unless `quiet`, prints to stderr what it
// derived: the time step (Eq. 37 when time.dt is "auto"), the grain-rod epsilon_n and c_n when
// "auto" (Sect. 6), and the node-spacing warnings of Sect. 4. Definition problems that the case
// reader cannot see (also those found by psy or giraffe) are thrown as std::invalid_argument,
// the message opening with the JSON pointer where known; a step that fails later throws
// io::RunFailure.
std::unique_ptr<CoupledSimulation> make_simulation(const CaseDef& def, bool quiet);

// The host's reading of a case (giraffe's executable and the Python module): the whole case
// (read_case), every key read, its size against the machine's memory and its warnings into
// `in`, then make_simulation. Bad input throws as above.
std::unique_ptr<CoupledSimulation> make_host_simulation(io::CaseInput& in);

}  // namespace coupling
