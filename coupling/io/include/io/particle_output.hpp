#pragma once
// The /particles group of the result file (case-format.md).
#include "io/result_file.hpp"
#include "psy/particle_store.hpp"

namespace io {

// /particles/radius [N] and the series position, velocity, angular_velocity [F, N, 3], and
// their XDMF grid.
void describe_particle_output(ResultFile& file, const psy::ParticleStore& particles);
void write_particle_frame(ResultFile& file, const psy::ParticleStore& particles);

// The /energy series of a granular run: kinetic, contact, dissipated, external_work and
// total = kinetic + contact + dissipated - external_work [F].
void describe_granular_energies(ResultFile& file);
void write_granular_energies(ResultFile& file, double kinetic, double contact, double dissipated,
                             double external_work);

}  // namespace io
