#pragma once
// The support reactions of a rigid part (RodModel::rigid, giraffe/rigid_part.hpp): the resultant
// [F; M] that its motion needs (M about the centre c of its supports) split over the supports.
// Unknowns: the components r of the supports' fixed DOFs, forces f_s on fixed translations and
// moments m_s on fixed rotations, with sum f_s = F and sum (p_s - c) x f_s + m_s = M, i.e.
// A r = [F; M] with A's column [e_k; (p_s - c) x e_k] for a fixed translation k of support s and
// [0; e_k] for a fixed rotation. With one clamped support the split is unique; with more it is
// statically indeterminate, and the rule is the least-norm one: minimise
// sum |f_s|^2 + |m_s|^2 / l^2 (l: the part's size), r = W A^T (A W A^T)^-1 [F; M] with
// W = diag(1 per force, l^2 per moment). Symmetric supports under a symmetric resultant share it
// equally. A W A^T is invertible exactly when the fixed DOFs leave no rigid motion of the part free.
#include "giraffe/model_def.hpp"
#include "giraffe/section.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace giraffe {

class RigidSplit {
 public:
  struct Support {
    Eigen::Vector3d arm = Eigen::Vector3d::Zero();  ///< p_s - c in the reference configuration [m]
    std::array<bool, 6> fix{};                      ///< ux uy uz rx ry rz
  };
  RigidSplit() = default;
  /// `length`: l of the weights [m] (> 0).
  RigidSplit(std::vector<Support> supports, double length);
  /// The fixed DOFs hold every rigid motion (A W A^T invertible).
  bool holds() const { return free_motion_.empty(); }
  /// When !holds(): the rigid motion they leave free, e.g. "a rotation about [0, 1, 0]".
  const std::string& free_motion() const { return free_motion_; }
  /// Per support: [force; moment] exerted on the part (zero on free DOFs), for the resultant
  /// [F; M] about c.
  void split(const Vector6d& resultant, std::vector<Vector6d>& out) const;

 private:
  std::vector<Support> supports_;
  double length_ = 1.0;
  Eigen::Matrix<double, 6, 6> inverse_ = Eigen::Matrix<double, 6, 6>::Zero();  ///< (A W A^T)^-1
  std::string free_motion_;
};

/// The split of the rigid part made of `rods` (ascending) of `def`: its supported nodes in
/// definition order (rod, support, node; "at": "all" expanded, as Model numbers its support
/// entries), c their mean (into `center`), l the diagonal of the part's bounding box.
RigidSplit part_split(const ModelDef& def, const std::vector<int>& rods, Eigen::Vector3d& center);

}  // namespace giraffe
