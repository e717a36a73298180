#include "coupling/grain_loads.hpp"

#include <algorithm>

namespace coupling {

void GrainLoads::assign_zero(std::size_t grains) {
  force.assign(grains, Eigen::Vector3d::Zero());
  moment.assign(grains, Eigen::Vector3d::Zero());
}

void GrainLoads::set_zero() {
  std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
  std::fill(moment.begin(), moment.end(), Eigen::Vector3d::Zero());
}

}  // namespace coupling
