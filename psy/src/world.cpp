#include "psy/world.hpp"

#include <stdexcept>

#include "psy/body_forces.hpp"
#include "psy/integrator.hpp"

namespace psy {

World::World(const SceneDef& def) : def_(def), dt_(def.dt) {
  if (!(dt_ > 0.0)) throw std::invalid_argument("psy::World: time step must be positive");
  for (const ParticleDef& p : def_.particles)
    particles_.add(p.position, p.velocity, p.angular_velocity, p.radius,
                   def_.materials.at(p.material).density, p.material);
  external_force_.assign(particles_.size(), Vec3::Zero());
  external_moment_.assign(particles_.size(), Vec3::Zero());
  compute_forces();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    particles_.force[i] += drag_force(def_.drag, particles_.velocity[i], def_.fluid_velocity);
}

void World::set_external_loads(std::span<const Vec3> forces, std::span<const Vec3> moments) {
  if (forces.size() != particles_.size() || moments.size() != particles_.size())
    throw std::invalid_argument("psy::World::set_external_loads: one load per particle expected");
  external_force_.assign(forces.begin(), forces.end());
  external_moment_.assign(moments.begin(), moments.end());
}

void World::compute_forces() {
  ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.force[i] = gravity_force(p.mass[i], def_.gravity) + external_force_[i];
    p.moment[i] = external_moment_[i];
  }
}

void World::step() {
  const std::size_t n = particles_.size();
  kick_half(particles_, dt_, 0, n);
  drift(particles_, dt_, 0, n);
  compute_forces();
  kick_half_with_drag(particles_, dt_, def_.drag, def_.fluid_velocity, 0, n);
  time_ += dt_;
  ++steps_;
}

double World::kinetic_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
         0.5 / p.inv_inertia[i] * p.angular_velocity[i].squaredNorm();
  return e;
}

double World::potential_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) e -= p.mass[i] * def_.gravity.dot(p.position[i]);
  return e;
}

}  // namespace psy
