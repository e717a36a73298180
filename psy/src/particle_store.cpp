#include "psy/particle_store.hpp"

#include <numbers>

#include "psy/quaternion.hpp"

namespace psy {

void ParticleStore::add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
                        int mat) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  orientation.push_back(Quat::Identity());
  force.push_back(Vec3::Zero());
  moment.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  material.push_back(mat);
}

Vec3 ParticleStore::rotation(std::size_t i) const { return rotation_vector_of(orientation[i]); }

}  // namespace psy
