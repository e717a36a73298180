#pragma once
// The DEM system of Sect. 2 advanced in time. A step is a fixed sequence of named stages:
//   kick_half -> drift -> forces (body, external) -> kick_half_with_drag.
#include <cstddef>
#include <span>

#include "psy/particle_store.hpp"
#include "psy/scene_def.hpp"

namespace psy {

class World {
 public:
  explicit World(const SceneDef& def);

  void step();  // advance by dt()

  double time() const { return time_; }
  double dt() const { return dt_; }
  long steps() const { return steps_; }
  const ParticleStore& particles() const { return particles_; }
  const SceneDef& definition() const { return def_; }

  // f_str and m_str of Eq. (2-3): loads from neighbouring structures, one per particle,
  // held until replaced. Sizes must equal particles().size().
  void set_external_loads(std::span<const Vec3> forces, std::span<const Vec3> moments);

  double kinetic_energy() const;   // translational + rotational [J]
  double potential_energy() const; // gravity, relative to the origin [J]

 private:
  void compute_forces();  // f_tot, m_tot at the current state, drag excluded

  SceneDef def_;
  ParticleStore particles_;
  std::vector<Vec3> external_force_, external_moment_;
  double dt_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0;
};

}  // namespace psy
