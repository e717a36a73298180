// Linear rod element (linear_element.hpp).
#include "linear_element.hpp"

namespace giraffe {

template <int NN>
double LinearElement::internal(const typename RodElement<NN>::Vec& d, typename RodElement<NN>::Vec& r,
                               typename RodElement<NN>::Mat* k) const {
  constexpr int kDofs = 6 * NN;
  const Eigen::Map<const typename RodElement<NN>::Mat> kk(k0.data(), kDofs, kDofs);
  const typename RodElement<NN>::Vec f = kk.lazyProduct(d);  // unrolled: fixed 6 NN (GEMV costs 2x here)
  r += f;
  if (k != nullptr) *k += kk;
  return 0.5 * d.dot(f);
}

template <int NN>
void LinearElement::inertia(const typename RodElement<NN>::Vec& acc, double c_a, typename RodElement<NN>::Vec& r,
                            typename RodElement<NN>::Mat* k) const {
  constexpr int kDofs = 6 * NN;
  const Eigen::Map<const typename RodElement<NN>::Mat> mm(m0.data(), kDofs, kDofs);
  r += mm.lazyProduct(acc);
  if (k != nullptr) *k += c_a * mm;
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
  return {0.5 * (k + k.transpose()), el.mass_matrix(inertia)};
}

template double LinearElement::internal<2>(const RodElement<2>::Vec&, RodElement<2>::Vec&, RodElement<2>::Mat*) const;
template double LinearElement::internal<3>(const RodElement<3>::Vec&, RodElement<3>::Vec&, RodElement<3>::Mat*) const;
template void LinearElement::inertia<2>(const RodElement<2>::Vec&, double, RodElement<2>::Vec&, RodElement<2>::Mat*) const;
template void LinearElement::inertia<3>(const RodElement<3>::Vec&, double, RodElement<3>::Vec&, RodElement<3>::Mat*) const;
template LinearElement linearise<2>(const RodElement<2>&, const RodSection&, const SectionInertia&,
                                    const std::array<Eigen::Vector3d, 2>&);
template LinearElement linearise<3>(const RodElement<3>&, const RodSection&, const SectionInertia&,
                                    const std::array<Eigen::Vector3d, 3>&);

}  // namespace giraffe
