// Rod element: strains (FORMULATION.md §4), residual (§5), tangent (§6), inertia (§8), initial triad (§11).
#include "element.hpp"

#include "rotation.hpp"

#include <cmath>

namespace giraffe {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

template <int NN>
struct Shape {
  std::array<double, NN> n{}, dn{};  // dn: d/dxi
};

template <int NN>
Shape<NN> shape(double xi) {
  Shape<NN> s;
  if constexpr (NN == 2) {
    s.n = {0.5 * (1.0 - xi), 0.5 * (1.0 + xi)};
    s.dn = {-0.5, 0.5};
  } else {
    s.n = {0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)};
    s.dn = {xi - 0.5, -2.0 * xi, xi + 0.5};
  }
  return s;
}

template <int N>
struct Rule {
  std::array<double, N> xi{}, w{};
};

template <int N>
Rule<N> gauss_rule() {
  Rule<N> r;
  if constexpr (N == 1) {
    r.xi = {0.0};
    r.w = {2.0};
  } else if constexpr (N == 2) {
    const double a = 1.0 / std::sqrt(3.0);
    r.xi = {-a, a};
    r.w = {1.0, 1.0};
  } else {
    const double a = std::sqrt(0.6);
    r.xi = {-a, 0.0, a};
    r.w = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  }
  return r;
}

template <int NN>
Vector3d interpolate(const std::array<double, NN>& n, const std::array<Vector3d, NN>& v) {
  Vector3d s = Vector3d::Zero();
  for (int a = 0; a < NN; ++a) s += n[a] * v[a];
  return s;
}

// Reference triad field of the element (FORMULATION.md §11, step 2): Lambda_r(xi) = Q(beta) Lambda_b,
// beta = sum N_a rodrigues(Lambda_a Lambda_b^T); also returns beta' (per unit xi).
template <int NN>
void reference_triad(const std::array<Matrix3d, NN>& triads, const Shape<NN>& s, Matrix3d& lambda,
                     Vector3d& beta, Vector3d& dbeta) {
  beta.setZero();
  dbeta.setZero();
  for (int a = 0; a < NN; ++a) {
    const Vector3d ba = rodrigues_vector(triads[a] * triads[0].transpose());
    beta += s.n[a] * ba;
    dbeta += s.dn[a] * ba;
  }
  lambda = rotation_matrix(beta) * triads[0];
}

}  // namespace

template <int NN>
RodElement<NN>::RodElement(const std::array<Vector3d, NN>& xr, const std::array<Matrix3d, NN>& triads) {
  const Rule<kGauss> rule = gauss_rule<kGauss>();
  for (int g = 0; g < kGauss; ++g) {
    const Shape<NN> s = shape<NN>(rule.xi[g]);
    const Vector3d dz = interpolate<NN>(s.dn, xr);  // dz_r/dxi
    const double jac = dz.norm();
    GaussPoint& gp = gauss_[g];
    gp.n = s.n;
    for (int a = 0; a < NN; ++a) gp.dn[a] = s.dn[a] / jac;
    gp.wj = rule.w[g] * jac;
    Vector3d beta, dbeta;
    reference_triad<NN>(triads, s, gp.lambda, beta, dbeta);
    gp.kappa0 = gp.lambda.transpose() * xi_matrix(beta) * (dbeta / jac);
    gp.gamma0 = gp.lambda.transpose() * (dz / jac);
    gp.k = gp.kappa0;
  }
  const Rule<kMassPoints> mrule = gauss_rule<kMassPoints>();
  for (int g = 0; g < kMassPoints; ++g) {
    const Shape<NN> s = shape<NN>(mrule.xi[g]);
    MassPoint& mp = mass_[g];
    mp.n = s.n;
    mp.wj = mrule.w[g] * interpolate<NN>(s.dn, xr).norm();
    Vector3d beta, dbeta;
    reference_triad<NN>(triads, s, mp.lambda, beta, dbeta);
  }
}

template <int NN>
double RodElement<NN>::internal(const RodSection& section, const ElementTrial<NN>& t, Vec& r, Mat* k) const {
  double energy = 0.0;
  for (const GaussPoint& gp : gauss_) {
    const Vector3d da = interpolate<NN>(gp.n, t.dalpha);
    const Vector3d dda = interpolate<NN>(gp.dn, t.dalpha);
    // z' = sum N_a' (x_a + Du_a); relative to node 0 (sum N_a' = 0) to avoid cancellation
    Vector3d dz = Vector3d::Zero();
    for (int a = 1; a < NN; ++a) dz += gp.dn[a] * ((t.x[a] - t.x[0]) + (t.du[a] - t.du[0]));
    const Matrix3d q = rotation_matrix(da);
    const Matrix3d xi = xi_matrix(da);
    const Matrix3d dxi = xi_derivative(da, dda);
    const Matrix3d lambda = q * gp.lambda;
    // strains (FORMULATION.md §4): eta_r = Lambda^T z' - Gamma_0, kappa_r = Lambda_i^T Xi^T Delta alpha' + k_i - K_0
    Vector6d strain;
    strain.head<3>() = lambda.transpose() * dz - gp.gamma0;
    strain.tail<3>() = gp.lambda.transpose() * (xi.transpose() * dda) + gp.k - gp.kappa0;
    const SectionResponse resp = section.respond(strain);
    energy += gp.wj * resp.energy;
    const Vector3d n = lambda * resp.stress.head<3>();
    const Vector3d m = lambda * resp.stress.tail<3>();
    const Matrix3d zs = skew(dz);
    // Psi^T sigma (FORMULATION.md §5), blocks (u', alpha', alpha)
    const Vector3d s_du = n;
    const Vector3d s_dda = xi.transpose() * m;
    const Vector3d s_da = -xi.transpose() * dz.cross(n) + dxi.transpose() * m;
    for (int a = 0; a < NN; ++a) {
      r.template segment<3>(6 * a) += gp.wj * gp.dn[a] * s_du;
      r.template segment<3>(6 * a + 3) += gp.wj * (gp.dn[a] * s_dda + gp.n[a] * s_da);
    }
    if (k == nullptr) continue;
    // Psi (6x9) and the spatial material tangent diag(L,L) D diag(L^T,L^T)
    Eigen::Matrix<double, 6, 9> psi = Eigen::Matrix<double, 6, 9>::Zero();
    psi.block<3, 3>(0, 0).setIdentity();
    psi.block<3, 3>(0, 6) = zs * xi;
    psi.block<3, 3>(3, 3) = xi;
    psi.block<3, 3>(3, 6) = dxi;
    Matrix6d rot = Matrix6d::Zero();
    rot.block<3, 3>(0, 0) = lambda;
    rot.block<3, 3>(3, 3) = lambda;
    const Matrix6d ds = rot * resp.tangent * rot.transpose();
    Eigen::Matrix<double, 9, 9> kg = psi.transpose() * (ds * psi).eval();
    // geometric part G (FORMULATION.md §6)
    const Matrix3d nt = skew(n);
    const Matrix3d mt = skew(m);
    const Matrix3d vm = v_matrix(da, m);
    kg.block<3, 3>(0, 6) -= nt * xi;
    kg.block<3, 3>(3, 6) += vm - xi.transpose() * mt * xi;
    kg.block<3, 3>(6, 0) += xi.transpose() * nt;
    kg.block<3, 3>(6, 3) += vm;
    kg.block<3, 3>(6, 6) += xi.transpose() * zs * nt * xi - v_matrix(da, dz.cross(n)) +
                            v_prime_matrix(da, dda, m) - dxi.transpose() * mt * xi;
    // K_e += w J Delta N^T kg Delta N, using the block structure of Delta N (FORMULATION.md §5): node a's
    // columns are [N_a' I, 0; 0, N_a' I; 0, N_a I] in the rows (u', alpha', alpha)
    for (int a = 0; a < NN; ++a) {
      Eigen::Matrix<double, 6, 9> p;  // Delta N_a^T kg
      p.template topRows<3>() = gp.dn[a] * kg.template topRows<3>();
      p.template bottomRows<3>() = gp.dn[a] * kg.template middleRows<3>(3) + gp.n[a] * kg.template bottomRows<3>();
      for (int b = 0; b < NN; ++b) {
        auto blk = k->template block<6, 6>(6 * a, 6 * b);
        blk.template leftCols<3>() += (gp.wj * gp.dn[b]) * p.template leftCols<3>();
        blk.template rightCols<3>() +=
            gp.wj * (gp.dn[b] * p.template middleCols<3>(3) + gp.n[b] * p.template rightCols<3>());
      }
    }
  }
  return energy;
}

template <int NN>
void RodElement<NN>::inertia(const SectionInertia& m, const ElementTrial<NN>& t, const ElementRates<NN>& rates,
                             Vec& r, Mat* k) const {
  for (const MassPoint& mp : mass_) {
    const Vector3d du = interpolate<NN>(mp.n, t.du);
    const Vector3d da = interpolate<NN>(mp.n, t.dalpha);
    const Vector3d acc = rates.c_a * du + interpolate<NN>(mp.n, rates.a_pred);
    const Vector3d wt = rates.c_v * da + interpolate<NN>(mp.n, rates.w_pred);     // w~
    const Vector3d at = rates.c_a * da + interpolate<NN>(mp.n, rates.wdot_pred);  // a~
    const Matrix3d q = rotation_matrix(da);
    const Matrix3d xi = xi_matrix(da);
    const Matrix3d ji = mp.lambda * m.rhoJ.asDiagonal() * mp.lambda.transpose();  // J_i
    const Vector3d jw = ji * wt;
    const Vector3d m_in = q * (ji * at + wt.cross(jw));
    const Vector3d f_u = m.rhoA * acc;
    const Vector3d f_a = xi.transpose() * m_in;
    for (int a = 0; a < NN; ++a) {
      r.template segment<3>(6 * a) += mp.wj * mp.n[a] * f_u;
      r.template segment<3>(6 * a + 3) += mp.wj * mp.n[a] * f_a;
    }
    if (k == nullptr) continue;
    const Matrix3d kaa = v_matrix(da, m_in) - xi.transpose() * skew(m_in) * xi +
                         xi.transpose() * q * (rates.c_a * ji + rates.c_v * (skew(wt) * ji - skew(jw)));
    for (int a = 0; a < NN; ++a) {
      for (int b = 0; b < NN; ++b) {
        const double nn = mp.wj * mp.n[a] * mp.n[b];
        k->template block<3, 3>(6 * a, 6 * b).diagonal().array() += nn * m.rhoA * rates.c_a;
        k->template block<3, 3>(6 * a + 3, 6 * b + 3) += nn * kaa;
      }
    }
  }
}

template <int NN>
double RodElement<NN>::kinetic_energy(const SectionInertia& m, const std::array<Vector3d, NN>& v,
                                      const std::array<Vector3d, NN>& w) const {
  double e = 0.0;
  for (const MassPoint& mp : mass_) {
    const Vector3d vg = interpolate<NN>(mp.n, v);
    const Vector3d wm = mp.lambda.transpose() * interpolate<NN>(mp.n, w);  // material W
    e += 0.5 * mp.wj * (m.rhoA * vg.squaredNorm() + wm.dot(m.rhoJ.cwiseProduct(wm)));
  }
  return e;
}

template <int NN>
typename RodElement<NN>::Mat RodElement<NN>::mass_matrix(const SectionInertia& m) const {
  Mat mm = Mat::Zero();
  for (const MassPoint& mp : mass_) {
    const Matrix3d ji = mp.lambda * m.rhoJ.asDiagonal() * mp.lambda.transpose();
    for (int a = 0; a < NN; ++a) {
      for (int b = 0; b < NN; ++b) {
        const double nn = mp.wj * mp.n[a] * mp.n[b];
        mm.template block<3, 3>(6 * a, 6 * b).diagonal().array() += nn * m.rhoA;
        mm.template block<3, 3>(6 * a + 3, 6 * b + 3) += nn * ji;
      }
    }
  }
  return mm;
}

template <int NN>
typename RodElement<NN>::Vec RodElement<NN>::distributed_load(const Vector3d& f) const {
  Vec r = Vec::Zero();
  for (const MassPoint& mp : mass_)
    for (int a = 0; a < NN; ++a) r.template segment<3>(6 * a) += mp.wj * mp.n[a] * f;
  return r;
}

template <int NN>
void RodElement<NN>::commit(const ElementTrial<NN>& t) {
  for (GaussPoint& gp : gauss_) {
    const Vector3d da = interpolate<NN>(gp.n, t.dalpha);
    const Vector3d dda = interpolate<NN>(gp.dn, t.dalpha);
    gp.k += gp.lambda.transpose() * (xi_matrix(da).transpose() * dda);
    gp.lambda = retract(gp.lambda, da);
  }
  for (MassPoint& mp : mass_)
    mp.lambda = retract(mp.lambda, interpolate<NN>(mp.n, t.dalpha));
}

template <int NN>
typename RodElement<NN>::Frames RodElement<NN>::frames() const {
  Frames f;
  for (int g = 0; g < kGauss; ++g) {
    f.lambda[g] = gauss_[g].lambda;
    f.k[g] = gauss_[g].k;
  }
  for (int g = 0; g < kMassPoints; ++g) f.mass_lambda[g] = mass_[g].lambda;
  return f;
}

template <int NN>
void RodElement<NN>::set_frames(const Frames& f) {
  for (int g = 0; g < kGauss; ++g) {
    gauss_[g].lambda = f.lambda[g];
    gauss_[g].k = f.k[g];
  }
  for (int g = 0; g < kMassPoints; ++g) mass_[g].lambda = f.mass_lambda[g];
}

template <int NN>
double RodElement<NN>::triad_misalignment() const {
  double e = 0.0;
  for (const GaussPoint& gp : gauss_) e = std::max(e, (gp.gamma0 - Vector3d::UnitZ()).norm());
  return e;
}

template class RodElement<2>;
template class RodElement<3>;

}  // namespace giraffe
