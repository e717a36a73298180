#pragma once
// Rigid walls (Eq. 12): every wall becomes one or more half-spaces bounded by a plane whose
// unit normal points into the granular side. A box contributes its six inner faces minus the
// open ones. A wall's placement is its reference placement plus a prescribed rigid offset.
#include <vector>

#include "psy/scene_def.hpp"
#include "psy/vec.hpp"

namespace psy {

struct PlaneWall {
  Vec3 point = Vec3::Zero();    // a point of the plane at t = 0 [m]
  Vec3 normal = Vec3::UnitZ();  // unit, into the granular side
  int material = -1;            // index into SceneDef::materials; -1: rigid, the grain's own
  MotionDef motion;
  int source = 0;               // index of the WallDef it came from
};

// Offset of the wall from its reference placement at time t [m]:
// sine: A sin(2 pi f t); linear: v t; none: 0.
Vec3 wall_offset(const MotionDef& m, double t);
// Its time derivative [m/s].
Vec3 wall_velocity(const MotionDef& m, double t);

// Planes of all walls, in WallDef order (a box: -x,+x,-y,+y,-z,+z faces, open ones left out).
// Throws std::invalid_argument for a zero normal, an inverted box or an unknown face name.
std::vector<PlaneWall> expand_walls(const std::vector<WallDef>& walls);

// Signed distance of x from the plane at time t (positive on the granular side) [m].
inline double plane_distance(const PlaneWall& w, const Vec3& x, double t) {
  return (x - w.point - wall_offset(w.motion, t)).dot(w.normal);
}

}  // namespace psy
