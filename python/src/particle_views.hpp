#pragma once
// The read-only numpy views of a psy::ParticleStore, for any holder T with `store()` (the
// particles in id order) and `owner` (the Python object that keeps them alive): the grains of
// a Simulation and the particles of a psy.World.
#include <type_traits>

#include "bindings.hpp"
#include "psy/particle_store.hpp"

namespace granular_rods {

template <class T, class Field>
py::cpp_function particle_field(Field field) {
  return py::cpp_function([field](const T& holder) -> py::array {
    const auto& values = holder.store().*field;
    if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<Eigen::Vector3d>>)
      return vec3_view(values, holder.owner);
    else
      return scalar_view(values, holder.owner);
  });
}

template <class T>
void bind_particle_arrays(py::class_<T>& c) {
  c.def("__len__", [](const T& h) { return h.store().size(); })
      .def_property_readonly("position", particle_field<T>(&psy::ParticleStore::position), "(N, 3) centres [m]")
      .def_property_readonly("velocity", particle_field<T>(&psy::ParticleStore::velocity), "(N, 3) [m/s]")
      .def_property_readonly("angular_velocity", particle_field<T>(&psy::ParticleStore::angular_velocity),
                             "(N, 3) [rad/s]")
      .def_property_readonly("force", particle_field<T>(&psy::ParticleStore::force),
                             "(N, 3) total force of the last step, f_tot of Eq. (2) [N] (the drag "
                             "of Eq. (4) aside: psy takes it implicitly)")
      .def_property_readonly("moment", particle_field<T>(&psy::ParticleStore::moment),
                             "(N, 3) total moment of the last step, m_tot of Eq. (3) [N m]")
      .def_property_readonly("radius", particle_field<T>(&psy::ParticleStore::radius), "(N,) [m]")
      .def_property_readonly("mass", particle_field<T>(&psy::ParticleStore::mass), "(N,) [kg]");
}

}  // namespace granular_rods
