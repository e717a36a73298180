// Linear rod element (linear_element.hpp).
#include "linear_element.hpp"

#include <cmath>
#include <functional>

namespace giraffe {

template <int NN>
void LinearElement::forces(const typename RodElement<NN>::Vec& d, const typename RodElement<NN>::Vec& acc,
                           const typename RodElement<NN>::Vec& vel, double alpha, double beta, Forces<NN>& out) const {
  constexpr int kDofs = 6 * NN;
  using Vec = typename RodElement<NN>::Vec;
  const Eigen::Map<const typename RodElement<NN>::Mat> kk(k0.data(), kDofs, kDofs);
  Vec kv = Vec::Zero();
  out.internal.setZero();
  for (int j = 0; j < kDofs; ++j) {
    out.internal.noalias() += kk.col(j) * d[j];
    kv.noalias() += kk.col(j) * vel[j];
  }
  Vec mv = Vec::Zero();
  out.inertial.setZero();
  for (int a = 0; a < NN; ++a)
    for (int b = 0; b < NN; ++b) {
      const double m = mass_translation[static_cast<std::size_t>(a * NN + b)];
      const Eigen::Matrix3d& j = mass_rotation[static_cast<std::size_t>(a * NN + b)];
      out.inertial.template segment<3>(6 * a) += m * acc.template segment<3>(6 * b);
      out.inertial.template segment<3>(6 * a + 3) += j * acc.template segment<3>(6 * b + 3);
      mv.template segment<3>(6 * a) += m * vel.template segment<3>(6 * b);
      mv.template segment<3>(6 * a + 3) += j * vel.template segment<3>(6 * b + 3);
    }
  out.damping = alpha * mv + beta * kv;
}

namespace {

// Entries rounded to 1e-9 of the largest: forms of the same geometry hash alike (their round-off
// differences sit far below a rounding step), so a form is compared only with its likely twins.
std::size_t form_hash(const Eigen::MatrixXd& m, std::size_t seed) {
  const double step = 1e-9 * m.cwiseAbs().maxCoeff();
  if (!(step > 0.0)) return seed;
  for (Eigen::Index i = 0; i < m.size(); ++i)
    seed ^= std::hash<long long>{}(std::llround(m.data()[i] / step)) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
  return seed;
}

bool same_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a - b).cwiseAbs().maxCoeff() <= 1e-12 * a.cwiseAbs().maxCoeff();
}

}  // namespace

void add_linear_form(LinearForms& forms, LinearElement&& lin) {
  const std::size_t h = form_hash(lin.m0, form_hash(lin.k0, static_cast<std::size_t>(lin.k0.rows())));
  const auto [first, last] = forms.by_hash.equal_range(h);
  for (auto it = first; it != last; ++it) {
    const LinearElement& f = forms.forms[static_cast<std::size_t>(it->second)];
    if (same_matrix(f.k0, lin.k0) && same_matrix(f.m0, lin.m0)) {
      forms.of_element.push_back(it->second);
      return;
    }
  }
  const int index = static_cast<int>(forms.forms.size());
  forms.forms.push_back(std::move(lin));
  forms.by_hash.emplace(h, index);
  forms.of_element.push_back(index);
}

template <int NN>
LinearElement linearise(const RodElement<NN>& el, const RodSection& section, const SectionInertia& inertia,
                        const std::array<Eigen::Vector3d, NN>& xr) {
  ElementTrial<NN> t;
  for (int a = 0; a < NN; ++a) {
    t.x[a] = xr[a];
    t.du[a].setZero();
    t.dalpha[a].setZero();
  }
  typename RodElement<NN>::Vec r = RodElement<NN>::Vec::Zero();
  typename RodElement<NN>::Mat k = RodElement<NN>::Mat::Zero();
  el.internal(section, t, r, &k);
  // K0 is symmetric at zero stress; symmetrised against round-off of the Psi products
  LinearElement lin{0.5 * (k + k.transpose()), el.mass_matrix(inertia), {}, {}};
  for (int a = 0; a < NN; ++a)
    for (int b = 0; b < NN; ++b) {
      lin.mass_translation[static_cast<std::size_t>(a * NN + b)] = lin.m0(6 * a, 6 * b);
      lin.mass_rotation[static_cast<std::size_t>(a * NN + b)] = lin.m0.block<3, 3>(6 * a + 3, 6 * b + 3);
    }
  return lin;
}

template void LinearElement::forces<2>(const RodElement<2>::Vec&, const RodElement<2>::Vec&, const RodElement<2>::Vec&,
                                       double, double, Forces<2>&) const;
template void LinearElement::forces<3>(const RodElement<3>::Vec&, const RodElement<3>::Vec&, const RodElement<3>::Vec&,
                                       double, double, Forces<3>&) const;
template LinearElement linearise<2>(const RodElement<2>&, const RodSection&, const SectionInertia&,
                                    const std::array<Eigen::Vector3d, 2>&);
template LinearElement linearise<3>(const RodElement<3>&, const RodSection&, const SectionInertia&,
                                    const std::array<Eigen::Vector3d, 3>&);

}  // namespace giraffe
