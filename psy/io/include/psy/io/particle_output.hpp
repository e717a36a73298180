#pragma once
// The /particles group of the result file (case-format.md).
#include "psy/io/result_file.hpp"
#include "psy/particle_store.hpp"

namespace psy::io {

// /particles/radius [N] and the series position, velocity, angular_velocity [F, N, 3], and
// their XDMF grid.
void describe_particle_output(ResultFile& file, const ParticleStore& particles);
void write_particle_frame(ResultFile& file, const ParticleStore& particles);

}  // namespace psy::io
