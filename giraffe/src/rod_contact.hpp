#pragma once
// Rod-to-rod contact (paper Sect. 3.2): straight-segment parameterisation of each element
// between its end nodes (Eq. 19), closest points (Eq. 20), gap (Eq. 21), penalty (Eq. 22) with
// the exact linearisation, the tip treatment of Remark 1 and self-contact (Remark 2).

#include <Eigen/Core>

#include <array>
#include <vector>

namespace giraffe {

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

/// Which ends of the two segments are rod tips (Remark 1). Closest points are sought on the
/// closed segments; one at a lower end that is not a rod tip is left to the preceding element
/// (whose upper end it is), so a node contact counts once.
struct SegmentTips {
  bool lo1 = false, hi1 = false, lo2 = false, hi2 = false;
};

/// Gap of two segments x = [A1, B1, A2, B2] with its gradient and Hessian w.r.t. x.
struct SegmentGap {
  bool valid = false;  ///< false: no admissible closest-point pair (outside the elements)
  double gap = 0.0;    ///< g_n = |z1 - z2| - (R1 + R2)  [m]
  double zeta1 = 0.0, zeta2 = 0.0;
  bool owned = true;   ///< the node rules below give this contact to this pair (closest_segment_gap)
  Vector12d grad = Vector12d::Zero();   ///< dg/dx
  Matrix12d hess = Matrix12d::Zero();   ///< d2g/dx2
};

SegmentGap segment_gap(const std::array<Eigen::Vector3d, 4>& x, double radius_sum, const SegmentTips& tips);
/// As above; next1 (next2), where not null, is the far end of the element that follows segment 1
/// (2) at its upper end when that is not a tip: a closest point at that upper end is then kept only
/// where it is a local minimum of the distance along the rod, i.e. not where the following element
/// comes closer (that element reports the contact). Without it an upper end is always kept.
SegmentGap segment_gap(const std::array<Eigen::Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                       const Eigen::Vector3d* next1, const Eigen::Vector3d* next2);
/// As segment_gap, but the gap of the closest points is returned whether or not the node rules
/// give the contact to this pair; `owned` tells. The rules are discontinuous (a node contact moves
/// to the neighbouring pair): a Newton solve keeps each pair's decision fixed (rod_pair_contact).
SegmentGap closest_segment_gap(const std::array<Eigen::Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                               const Eigen::Vector3d* next1, const Eigen::Vector3d* next2);

/// Penalty + normal damping response of one pair: internal-like force r = (eps g + c gdot) dg/dx
/// (only for g < 0) and its tangent for a Newmark velocity factor c_v = d xdot / dx.
struct PairResponse {
  bool active = false;
  Vector12d r = Vector12d::Zero();
  Matrix12d k = Matrix12d::Zero();
  double energy = 0.0;  ///< 1/2 eps g^2 [J]
  double power = 0.0;   ///< c gdot^2 [W]
};

PairResponse pair_response(const SegmentGap& g, const Vector12d& xdot, double penalty, double damping, double c_v);

/// Broad phase: pinball spheres (Sect. 3.2) hashed in a uniform grid (cell = largest diameter).
/// centers/radii per element; returns the pairs (i < j) whose spheres overlap.
std::vector<std::array<int, 2>> pinball_pairs(const std::vector<Eigen::Vector3d>& centers,
                                              const std::vector<double>& radii);

}  // namespace giraffe
