// Least-norm split of a rigid part's resultant over its supports (rigid_split.hpp).
#include "rigid_split.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace giraffe {

namespace {

/// Scaled eigenvalues of A W A^T below this share of the largest leave a rigid motion free.
constexpr double kFreeMotion = 1e-10;

/// Column of A for fixed DOF k of a support at `arm`.
Vector6d column(const Eigen::Vector3d& arm, int k) {
  Vector6d a = Vector6d::Zero();
  if (k < 3) {
    a[k] = 1.0;
    a.tail<3>() = arm.cross(Eigen::Vector3d::Unit(k));
  } else {
    a[k] = 1.0;
  }
  return a;
}

}  // namespace

RigidSplit::RigidSplit(std::vector<Support> supports, double length) : supports_(std::move(supports)), length_(length) {
  Eigen::Matrix<double, 6, 6> g = Eigen::Matrix<double, 6, 6>::Zero();
  for (const Support& s : supports_)
    for (int k = 0; k < 6; ++k)
      if (s.fix[static_cast<std::size_t>(k)]) {
        const Vector6d a = column(s.arm, k);
        g += (k < 3 ? 1.0 : length_ * length_) * a * a.transpose();
      }
  // scaled to forces and moments / l, so that both halves compare
  Vector6d d;
  d << 1.0, 1.0, 1.0, 1.0 / length_, 1.0 / length_, 1.0 / length_;
  const Eigen::Matrix<double, 6, 6> scaled = d.asDiagonal() * g * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(scaled);
  const double largest = eig.eigenvalues()[5];
  if (!(largest > 0.0) || !(eig.eigenvalues()[0] > kFreeMotion * largest)) {
    // the eigenvector of the smallest eigenvalue is the free motion [v; l omega]
    const Vector6d m = eig.eigenvectors().col(0);
    const bool translation = m.head<3>().norm() >= m.tail<3>().norm();
    Eigen::Vector3d dir = (translation ? m.head<3>() : m.tail<3>()).normalized();
    Eigen::Index big = 0;
    dir.cwiseAbs().maxCoeff(&big);
    if (dir[big] < 0.0) dir = -dir;  // one sign for the message
    for (Eigen::Index k = 0; k < 3; ++k)
      if (std::abs(dir[k]) < 1e-9) dir[k] = 0.0;  // no "-0"
    char buf[160];
    std::snprintf(buf, sizeof buf, "a %s [%.3g, %.3g, %.3g]", translation ? "translation along" : "rotation about",
                  dir.x(), dir.y(), dir.z());
    free_motion_ = buf;
    return;
  }
  inverse_ = g.inverse();
}

void RigidSplit::split(const Vector6d& resultant, std::vector<Vector6d>& out) const {
  const Vector6d lambda = inverse_ * resultant;
  out.assign(supports_.size(), Vector6d::Zero());
  for (std::size_t s = 0; s < supports_.size(); ++s)
    for (int k = 0; k < 6; ++k)
      if (supports_[s].fix[static_cast<std::size_t>(k)])
        out[s][k] = (k < 3 ? 1.0 : length_ * length_) * column(supports_[s].arm, k).dot(lambda);
}

RigidSplit part_split(const ModelDef& def, const std::vector<int>& rods, Eigen::Vector3d& center) {
  std::vector<RigidSplit::Support> supports;
  std::vector<Eigen::Vector3d> at;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (int r : rods) {
    const RodDef& rod = def.rods[static_cast<std::size_t>(r)];
    for (const Eigen::Vector3d& x : rod.nodes) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    for (const SupportDef& s : rod.supports) {
      const int first = s.node == kAllNodes ? 0 : s.node;
      const int last = s.node == kAllNodes ? static_cast<int>(rod.nodes.size()) - 1 : s.node;
      for (int a = first; a <= last; ++a) {
        at.push_back(rod.nodes[static_cast<std::size_t>(a)]);
        supports.push_back({Eigen::Vector3d::Zero(), s.fix});
      }
    }
  }
  center.setZero();
  for (const Eigen::Vector3d& x : at) center += x / static_cast<double>(at.size());
  for (std::size_t k = 0; k < at.size(); ++k) supports[k].arm = at[k] - center;
  return RigidSplit(std::move(supports), std::max((hi - lo).norm(), 1e-300));
}

}  // namespace giraffe
