#pragma once
// Where a case differs from the one a result file records: named when a checkpoint does not fit
// the case it is restored into (--restart).
#include <string>

#include "io/json_input.hpp"

namespace io {

// "/time/dt (1e-06 in the file, 1.1e-06 now), /rods/0/elements (...)": the first `most` JSON
// pointers at which `now` differs from `recorded`, each with both values in full precision;
// empty when the two are equal.
std::string case_differences(const Json& recorded, const Json& now, std::size_t most = 3);

}  // namespace io
