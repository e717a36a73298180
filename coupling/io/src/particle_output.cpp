#include "io/particle_output.hpp"

namespace io {

static_assert(sizeof(psy::Vec3) == 3 * sizeof(double), "Vec3 arrays are written as [N, 3] doubles");

void describe_particle_output(ResultFile& file, const psy::ParticleStore& p) {
  const hsize_t n = p.size();
  if (n == 0) return;
  file.write_static("particles/radius", {n}, p.radius.data());
  for (const char* name : {"particles/position", "particles/velocity", "particles/angular_velocity"})
    file.add_series(name, {n, 3});
  file.add_xdmf_grid({.name = "particles", .points = n, .elements = 0, .nodes_per_element = 2,
                      .static_scalars = {"radius"}, .vectors = {"velocity", "angular_velocity"}});
}

void write_particle_frame(ResultFile& file, const psy::ParticleStore& p) {
  if (p.size() == 0) return;
  file.append("particles/position", p.position.data()->data());
  file.append("particles/velocity", p.velocity.data()->data());
  file.append("particles/angular_velocity", p.angular_velocity.data()->data());
}

void describe_granular_energies(ResultFile& file) {
  for (const char* name : {"energy/kinetic", "energy/contact", "energy/dissipated",
                           "energy/external_work", "energy/total"})
    file.add_series(name, {});
}

void write_granular_energies(ResultFile& file, double kinetic, double contact, double dissipated,
                             double external_work) {
  const double total = kinetic + contact + dissipated - external_work;
  file.append("energy/kinetic", &kinetic);
  file.append("energy/contact", &contact);
  file.append("energy/dissipated", &dissipated);
  file.append("energy/external_work", &external_work);
  file.append("energy/total", &total);
}

}  // namespace io
