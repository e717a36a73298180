#pragma once
// The grains' side of the coupled step (coupled_simulation.hpp): psy's world and what the
// coupling keeps of its grains, per grain in id order (psy::World::snapshot_field).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "psy/scene_setup.hpp"
#include "psy/world.hpp"

namespace coupling {

// The grains' energy books beside psy's own (SystemEnergy).
struct GrainBooks {
  double initial_potential = 0.0;  // psy's gravity potential at the start [J]
  double work_of_rods = 0.0;       // of f_str (trapezoidal) and m_str on the grains [J]
  double drag_dissipated = 0.0;    // the drag of Eq. (4), time-integrated [J]
};

struct GrainSide {
  std::unique_ptr<psy::World> world;  // null: rods only
  std::vector<double> radius;         // [m], constant
  std::vector<double> inv_mass;       // 1/m [1/kg], constant
  double radius_max = 0.0;            // [m]
  // The host step under way: positions at its start and end [m].
  std::vector<Eigen::Vector3d> x_start, x_end;
  // The psy (sub)step under way: positions before and after its drift [m], omega_{n+1/2}
  // [rad/s] and the rotation dt omega_{n+1/2} [rad].
  std::vector<Eigen::Vector3d> x_before, x_after, omega, rotation;
  double drag_power_before = 0.0;         // at the psy step's start [W]
  std::vector<Eigen::Vector3d> velocity;  // the drag power's: velocities [m/s]
  GrainBooks books;
};

// psy's world of `scene` (its step sums kept) and the grains' constants; quiet: psy's choice of
// skin not printed.
GrainSide build_grain_side(const psy::ResolvedScene& scene, bool quiet);

}  // namespace coupling
