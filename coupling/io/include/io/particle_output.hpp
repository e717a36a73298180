#pragma once
// The /particles group of the result file (case-format.md).
#include "io/result_file.hpp"
#include "psy/particle_store.hpp"

namespace io {

// /particles/radius [N] and the series position, velocity, angular_velocity [F, N, 3], and
// their XDMF grid.
void describe_particle_output(ResultFile& file, const psy::ParticleStore& particles);
void write_particle_frame(ResultFile& file, const psy::ParticleStore& particles);

}  // namespace io
