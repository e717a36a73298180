#pragma once
// The prescribed sine motions of a whole case with the step that samples each
// (io/prescribed_motion.hpp): walls by psy's step, rod supports and load histories by
// giraffe's.
#include <vector>

#include "coupling/coupling_def.hpp"
#include "io/prescribed_motion.hpp"

namespace coupling {

std::vector<io::PrescribedFrequency> prescribed_frequencies(const CaseDef& def, double dem_dt, double fem_dt);

}  // namespace coupling
