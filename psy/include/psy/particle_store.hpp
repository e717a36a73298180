#pragma once
// Particle state as a structure of arrays: one contiguous array per field.
// Hot fields (kinematics, loads) are streamed by every stage; per-particle constants follow.
#include <cstddef>
#include <vector>

#include "psy/vec.hpp"

#include <Eigen/Geometry>

namespace psy {

struct ParticleStore {
  // kinematics
  std::vector<Vec3> position;          // x [m]
  std::vector<Vec3> velocity;          // v [m/s]
  std::vector<Vec3> angular_velocity;  // omega [rad/s]
  // Total rotation since t = 0 as a unit quaternion; World integrates it only when
  // SceneDef::track_orientation is set (else it stays the identity: nothing in psy reads it).
  std::vector<Quat> orientation;
  // loads accumulated during a step
  std::vector<Vec3> force;             // f_tot of Eq. (2) [N]
  std::vector<Vec3> moment;            // m_tot of Eq. (3) [N m]
  // constants
  std::vector<double> radius;          // r [m]
  std::vector<double> mass;            // m [kg]
  std::vector<double> inv_mass;        // 1/m [1/kg]
  std::vector<double> inv_inertia;     // 1/j, j = 2/5 m r^2 (Eq. 1) [1/(kg m^2)]
  std::vector<int> material;           // index into SceneDef::materials

  std::size_t size() const { return position.size(); }
  // Total rotation vector alpha of Sect. 2 (angle in [0, pi] times the unit axis) [rad],
  // read off the orientation on demand (an atan2 per particle: not done every step).
  Vec3 rotation(std::size_t i) const;
  void add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density, int mat);
};

}  // namespace psy
