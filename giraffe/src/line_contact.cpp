// Line contact of nearly parallel rod elements blended with the point contact of Sect. 3.2
// (see line_contact.hpp; Meier, Popp & Wall 2016 for the line-to-line idea).
#include "line_contact.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace giraffe {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Mat3x12 = Eigen::Matrix<double, 3, 12>;

// C2 smoothstep S(t) = 6t^5 - 15t^4 + 10t^3 on [0, 1] with S', S''; S(1 - t) = 1 - S(t).
void smoothstep(double t, double& s, double& s1, double& s2) {
  if (t <= 0.0) {
    s = s1 = s2 = 0.0;
  } else if (t >= 1.0) {
    s = 1.0;
    s1 = s2 = 0.0;
  } else {
    s = t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
    s1 = 30.0 * t * t * (1.0 - t) * (1.0 - t);
    s2 = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
  }
}

// 3 x 12 maps of x: the point at xi of segment 1 minus the midpoint of segment 2, and t2 = dz2/dzeta2.
Mat3x12 offset_map(double xi) {
  Mat3x12 q = Mat3x12::Zero();
  q.block<3, 3>(0, 0).diagonal().setConstant(0.5 * (1.0 - xi));
  q.block<3, 3>(0, 3).diagonal().setConstant(0.5 * (1.0 + xi));
  q.block<3, 3>(0, 6).diagonal().setConstant(-0.5);
  q.block<3, 3>(0, 9).diagonal().setConstant(-0.5);
  return q;
}

Mat3x12 tangent_map(int segment) {
  Mat3x12 t = Mat3x12::Zero();
  t.block<3, 3>(0, 6 * segment).diagonal().setConstant(-0.5);
  t.block<3, 3>(0, 6 * segment + 3).diagonal().setConstant(0.5);
  return t;
}

// 4-point Gauss-Legendre rule on [-1, 1]
constexpr std::array<double, 4> kGaussXi{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                         0.8611363115940526};
constexpr std::array<double, 4> kGaussW{0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                        0.3478548451374538};

// Adds W(x) times the penalty (+ damping) response of one gap to out: energy W eps g^2 / 2, its
// exact gradient and Hessian; damping force W c gdot dg/dx with its tangent.
void add_weighted(PairResponse& out, const SegmentGap& g, const Scalar12& w, const Vector12d& xdot, double penalty,
                  double damping, double c_v) {
  if (!g.valid || g.gap >= 0.0) return;
  if (w.v == 0.0 && w.d.isZero(0.0)) return;
  out.active = true;
  const double gdot = g.grad.dot(xdot);
  const double s = penalty * g.gap;
  const double phi = 0.5 * penalty * g.gap * g.gap;
  const double fd = damping * gdot;
  out.r += w.v * (s + fd) * g.grad + phi * w.d;
  out.k += w.v * (penalty * g.grad * g.grad.transpose() + (s + fd) * g.hess) +
           s * (g.grad * w.d.transpose() + w.d * g.grad.transpose()) + phi * w.h +
           w.v * damping * g.grad * (c_v * g.grad + g.hess * xdot).transpose() + fd * g.grad * w.d.transpose();
  out.energy += w.v * phi;
  out.power += w.v * damping * gdot * gdot;
}

}  // namespace

Scalar12 line_weight(const std::array<Vector3d, 4>& x) {
  // f = cos^2 = b^2 / (a c) of the chords u = t1, v = t2 (y = [u; v] = M x), sin^2 = 1 - f.
  const Vector3d u = 0.5 * (x[1] - x[0]), v = 0.5 * (x[3] - x[2]);
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v);
  const double f = b * b / (a * c);
  const double s0 = std::sin(kLineAngle) * std::sin(kLineAngle), s1 = std::sin(kPointAngle) * std::sin(kPointAngle);
  double st, st1, st2;
  smoothstep((1.0 - f - s0) / (s1 - s0), st, st1, st2);
  Scalar12 w;
  w.v = 1.0 - st;
  if (st1 == 0.0 && st2 == 0.0) return w;
  using V6 = Eigen::Matrix<double, 6, 1>;
  using M6 = Eigen::Matrix<double, 6, 6>;
  V6 da, db, dc;
  da << 2.0 * u, Vector3d::Zero();
  db << v, u;
  dc << Vector3d::Zero(), 2.0 * v;
  M6 ha = M6::Zero(), hb = M6::Zero(), hc = M6::Zero();
  ha.topLeftCorner<3, 3>().diagonal().setConstant(2.0);
  hb.topRightCorner<3, 3>().diagonal().setConstant(1.0);
  hb.bottomLeftCorner<3, 3>().diagonal().setConstant(1.0);
  hc.bottomRightCorner<3, 3>().diagonal().setConstant(2.0);
  // grad f = p - f q with p = 2 b grad b / (a c), q = grad(ln a c)
  const V6 q = da / a + dc / c;
  const M6 hq = ha / a - da * da.transpose() / (a * a) + hc / c - dc * dc.transpose() / (c * c);
  const V6 p = 2.0 * b * db / (a * c);
  const V6 df = p - f * q;
  const M6 hf = 2.0 * (db * db.transpose() + b * hb) / (a * c) - p * q.transpose() - q * df.transpose() - f * hq;
  Eigen::Matrix<double, 6, 12> m = Eigen::Matrix<double, 6, 12>::Zero();
  m.topRows<3>() = tangent_map(0);
  m.bottomRows<3>() = tangent_map(1);
  // w = 1 - S(t), t = (1 - f - s0) / (s1 - s0): dw/df = S' / (s1 - s0), d2w/df2 = -S'' / (s1 - s0)^2
  const double k = 1.0 / (s1 - s0);
  const V6 dw = st1 * k * df;
  w.d = m.transpose() * dw;
  const M6 hw = st1 * k * hf - st2 * k * k * df * df.transpose();
  w.h = m.transpose().lazyProduct(hw.lazyProduct(m));
  return w;
}

double element_share(double zeta, double& d1, double& d2) {
  // m = 1 - S((|zeta| - 1 + b) / (2 b)): m(1 + e) + m(1 - e) = 1 by the symmetry of S
  const double sign = zeta < 0.0 ? -1.0 : 1.0;
  double s, s1, s2;
  smoothstep((std::abs(zeta) - 1.0 + kShareBand) / (2.0 * kShareBand), s, s1, s2);
  d1 = -sign * s1 / (2.0 * kShareBand);
  d2 = -s2 / (4.0 * kShareBand * kShareBand);
  return 1.0 - s;
}

PointLineGap point_line_gap(const std::array<Vector3d, 4>& x, double xi, double radius_sum, double zeta_reach) {
  PointLineGap out;
  // q = offset_map(xi) x and t2 = tangent_map(1) x, formed directly: most calls end at the gap
  const Vector3d q = 0.5 * (1.0 - xi) * x[0] + 0.5 * (1.0 + xi) * x[1] - 0.5 * (x[2] + x[3]);
  const Vector3d t2 = 0.5 * (x[3] - x[2]);
  const double c = t2.dot(t2);
  // zeta = q.t2 / c (second relation of Eq. 20 with zeta1 = xi fixed) and its derivatives:
  // c zeta = q.t2 differentiated once and twice
  const double zeta = q.dot(t2) / c;
  out.zeta.v = zeta;
  if (std::abs(zeta) >= zeta_reach) return out;
  // d = z1(xi) - z2(zeta) = (qm - zeta tm) x
  const Vector3d d = q - zeta * t2;
  const double dist = d.norm();
  if (!(dist > 1e-14 * std::sqrt(c))) return out;
  SegmentGap& g = out.gap;
  g.valid = true;
  g.zeta1 = xi;
  g.zeta2 = zeta;
  g.gap = dist - radius_sum;
  if (g.gap >= 0.0) return out;  // no contact: the derivatives are not needed
  const Mat3x12 qm = offset_map(xi), tm = tangent_map(1);
  const Mat3x12 gm = qm - zeta * tm;
  const Vector12d dn = qm.transpose() * t2 + tm.transpose() * q, dcv = 2.0 * tm.transpose() * t2;
  const Matrix12d hn = qm.transpose().lazyProduct(tm) + tm.transpose().lazyProduct(qm),
                  hc = 2.0 * tm.transpose().lazyProduct(tm);
  out.zeta.d = (dn - zeta * dcv) / c;
  out.zeta.h = (hn - zeta * hc - out.zeta.d * dcv.transpose() - dcv * out.zeta.d.transpose()) / c;
  // phi = |d|^2 / 2 with zeta eliminated (envelope): Hessian phi_xx - phi_xz phi_xz^T / phi_zz,
  // phi_xz = -(qm - zeta tm)^T t2 - tm^T d, phi_zz = c
  const Vector12d pxz = -gm.transpose() * t2 - tm.transpose() * d;
  const Matrix12d h = gm.transpose().lazyProduct(gm) - pxz * pxz.transpose() / c;
  g.grad = gm.transpose() * d / dist;
  g.hess = (h - g.grad * g.grad.transpose()) / dist;
  return out;
}

PairResponse rod_pair_contact(const std::array<Vector3d, 4>& x, double radius_sum, const SegmentTips& tips,
                              const Vector3d* next1, const Vector3d* next2, const Vector12d& xdot, double penalty,
                              double damping, double c_v, signed char* ownership) {
  PairResponse out;
  // no point of segment 1 within reach of segment 2 or of its line over the share band
  const Vector3d t1 = 0.5 * (x[1] - x[0]), t2 = 0.5 * (x[3] - x[2]);
  if ((0.5 * (x[0] + x[1] - x[2] - x[3])).norm() - t1.norm() - (1.0 + kShareBand) * t2.norm() >= radius_sum)
    return out;
  const Scalar12 w = line_weight(x);
  if (w.v < 1.0) {
    SegmentGap g = closest_segment_gap(x, radius_sum, tips, next1, next2);
    if (ownership != nullptr) {
      if (*ownership < 0) *ownership = g.owned ? 1 : 0;
      g.owned = *ownership > 0;
    }
    Scalar12 wp;
    wp.v = 1.0 - w.v;
    wp.d = -w.d;
    wp.h = -w.h;
    if (g.owned) add_weighted(out, g, wp, xdot, penalty, damping, c_v);
  }
  if (w.v > 0.0) {
    for (std::size_t k = 0; k < kGaussXi.size(); ++k) {
      // a straight rod's own elements lie on each other's lines: most points project beyond the
      // share band and cost only their zeta
      const PointLineGap p = point_line_gap(x, kGaussXi[k], radius_sum, 1.0 + kShareBand);
      if (!p.gap.valid || p.gap.gap >= 0.0) continue;
      double m1, m2;
      const double m = element_share(p.zeta.v, m1, m2);
      if (m == 0.0 && m1 == 0.0) continue;
      // W = share w m(zeta): product rule for its gradient and Hessian
      const double share = 0.5 * kGaussW[k];
      Scalar12 pw;
      pw.v = share * w.v * m;
      pw.d = share * (m * w.d + w.v * m1 * p.zeta.d);
      pw.h = share * (m * w.h + m1 * (w.d * p.zeta.d.transpose() + p.zeta.d * w.d.transpose()) +
                      w.v * (m2 * p.zeta.d * p.zeta.d.transpose() + m1 * p.zeta.h));
      add_weighted(out, p.gap, pw, xdot, penalty, damping, c_v);
    }
  }
  return out;
}

}  // namespace giraffe
