#pragma once
// Vector and orientation types used throughout psy: a plain 3-vector of doubles (SI units).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace psy {
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;  // unit quaternions: orientations
}
