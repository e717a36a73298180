#include "psy/walls.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace psy {

Vec3 wall_offset(const MotionDef& m, double t) {
  switch (m.type) {
    case MotionDef::Type::sine:
      return m.amplitude * std::sin(2.0 * std::numbers::pi * m.frequency * t);
    case MotionDef::Type::linear:
      return m.velocity * t;
    case MotionDef::Type::none:
      break;
  }
  return Vec3::Zero();
}

Vec3 wall_velocity(const MotionDef& m, double t) {
  switch (m.type) {
    case MotionDef::Type::sine: {
      const double w = 2.0 * std::numbers::pi * m.frequency;
      return m.amplitude * (w * std::cos(w * t));
    }
    case MotionDef::Type::linear:
      return m.velocity;
    case MotionDef::Type::none:
      break;
  }
  return Vec3::Zero();
}

std::vector<PlaneWall> expand_walls(const std::vector<WallDef>& walls) {
  static const std::array<const char*, 6> faces = {"-x", "+x", "-y", "+y", "-z", "+z"};
  std::vector<PlaneWall> planes;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const WallDef& w = walls[k];
    const int src = static_cast<int>(k);
    if (w.type == WallDef::Type::plane) {
      const double len = w.normal.norm();
      if (!(len > 0.0)) throw std::invalid_argument("psy: plane wall with a zero normal");
      planes.push_back({w.point, w.normal / len, w.material, w.motion, src});
      continue;
    }
    if (!(w.min.array() < w.max.array()).all())
      throw std::invalid_argument("psy: box wall needs min < max on every axis");
    for (const std::string& o : w.open)
      if (std::find(faces.begin(), faces.end(), o) == faces.end())
        throw std::invalid_argument("psy: unknown open face '" + o + "' of a box wall");
    for (int f = 0; f < 6; ++f) {
      if (std::find(w.open.begin(), w.open.end(), faces[f]) != w.open.end()) continue;
      const int axis = f / 2;
      const bool upper = f % 2 == 1;
      Vec3 n = Vec3::Zero();
      n[axis] = upper ? -1.0 : 1.0;  // inner faces point into the box
      planes.push_back({upper ? w.max : w.min, n, w.material, w.motion, src});
    }
  }
  return planes;
}

}  // namespace psy
