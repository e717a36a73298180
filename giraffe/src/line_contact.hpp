#pragma once
// Rod-to-rod contact of nearly parallel elements. The single closest point of Eq. 20 is
// ill-conditioned there (det = a c - b^2 -> 0): it jumps along the elements, between the edges of
// the closed segments and between neighbouring element pairs, so the contact force moves and
// Newton cannot converge. Below a chord angle the pair is therefore treated as a line contact
// (line-to-line idea of Meier, Popp & Wall 2016, CMAME 308): Gauss points of segment 1, each
// projected onto the line of segment 2, each with a share of the penalty eps_n of Eq. 22 (a
// uniform gap over the pair gives eps_n g_n in total, as one point contact). The two models are
// blended with a smooth weight of the angle; the blended energy is differentiated exactly, so the
// penalty stays conservative.

#include "rod_contact.hpp"

#include <array>
#include <limits>

namespace giraffe {

/// A function of the 12 segment coordinates x = [A1, B1, A2, B2] with gradient and Hessian.
struct Scalar12 {
  double v = 0.0;
  Vector12d d = Vector12d::Zero();
  Matrix12d h = Matrix12d::Zero();
};

/// Chord angles [rad]: line contact alone below kLineAngle, point contact (Eq. 19-22) alone above
/// kPointAngle, a C2 blend in sin^2 of the angle between.
constexpr double kLineAngle = 0.1;
constexpr double kPointAngle = 0.2;

/// Weight w of the line contact (1 - w is that of the point contact) from the chord angle.
Scalar12 line_weight(const std::array<Eigen::Vector3d, 4>& x);

/// Share of segment 2 in a point whose projection on its line is at zeta: 1 for |zeta| <= 1 - b,
/// 0 for |zeta| >= 1 + b, a C2 ramp between that adds up to 1 with the neighbouring element's
/// share across each end (for equal element lengths on a straight rod). b = kShareBand.
constexpr double kShareBand = 0.25;
/// Returns the share, with its first and second derivatives in d1 and d2.
double element_share(double zeta, double& d1, double& d2);

/// Point xi (fixed) of segment 1 to the line of segment 2: gap (Eq. 21) with gradient and Hessian
/// (zeta eliminated, as in segment_gap), and the coordinate zeta of the projection with its
/// gradient and Hessian; the derivatives only where the point penetrates (gap < 0). gap.valid is
/// false where the point lies on the line, and where the projection falls at |zeta| >= zeta_reach
/// (the caller's share of it vanishes there with its derivatives: element_share beyond 1 + b).
struct PointLineGap {
  SegmentGap gap;
  Scalar12 zeta;
};
PointLineGap point_line_gap(const std::array<Eigen::Vector3d, 4>& x, double xi, double radius_sum,
                            double zeta_reach = std::numeric_limits<double>::infinity());

/// The response of one element pair: (1 - w) times the point contact of segment_gap (same tips and
/// next-element rule) plus w times the sum over the Gauss points of segment 1 of their line-contact
/// shares. Penalty eps, normal damping c (force c gdot along the gap gradient of each point,
/// weighted like the penalty) and Newmark velocity factor c_v as in pair_response.
/// ownership (may be null): the node-rule decision of the point contact (closest_segment_gap) to
/// use, 0 or 1; where it is negative, the rule decides and the decision is stored there.
PairResponse rod_pair_contact(const std::array<Eigen::Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                              const Eigen::Vector3d* next1, const Eigen::Vector3d* next2, const Vector12d& xdot,
                              double penalty, double damping, double c_v, signed char* ownership = nullptr);

}  // namespace giraffe
