// Linear rod element (linear_element.hpp).
#include "linear_element.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

namespace giraffe {

namespace {

// kd = K0 d and kv = K0 v over the padded columns of K0 (LinearElement::k0_padded), each row's
// sum in column order as a plain matrix-vector product; the sums stay in vector registers.
template <int kRows, int kCols>
__attribute__((always_inline)) inline void apply_padded(const double* __restrict k, const double* __restrict d,
                                                        const double* __restrict v, double* __restrict kd,
                                                        double* __restrict kv) {
  double sd[kRows] = {}, sv[kRows] = {};
  for (int j = 0; j < kCols; ++j) {
    const double dj = d[j], vj = v[j];
    const double* col = k + kRows * j;
    for (int i = 0; i < kRows; ++i) {
      sd[i] += col[i] * dj;
      sv[i] += col[i] * vj;
    }
  }
  for (int i = 0; i < kCols; ++i) {
    kd[i] = sd[i];
    kv[i] = sv[i];
  }
}

// One entry point per element size, each cloned for the instruction sets below (as psy's
// contact kernels, psy/src/contact_batch.cpp): one portable binary uses the machine's width.
#define GIRAFFE_APPLY_K0(name, nodes)                                                                         \
  __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"))) void name(                   \
      const double* k, const double* d, const double* v, double* kd, double* kv) {                            \
    apply_padded<LinearElement::padded_rows(nodes), 6 * (nodes)>(k, d, v, kd, kv);                           \
  }
GIRAFFE_APPLY_K0(apply_k0_2, 2)
GIRAFFE_APPLY_K0(apply_k0_3, 3)
#undef GIRAFFE_APPLY_K0

template <int NN>
void apply_k0(const double* k, const double* d, const double* v, double* kd, double* kv) {
  if constexpr (NN == 2)
    apply_k0_2(k, d, v, kd, kv);
  else
    apply_k0_3(k, d, v, kd, kv);
}

}  // namespace

template <int NN>
void LinearElement::forces(const typename RodElement<NN>::Vec& d, const typename RodElement<NN>::Vec& acc,
                           const typename RodElement<NN>::Vec& vel, double alpha, double beta, Forces<NN>& out) const {
  using Vec = typename RodElement<NN>::Vec;
  Vec kv;
  apply_k0<NN>(k0_padded.data(), d.data(), vel.data(), out.internal.data(), kv.data());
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
  return make_linear_element(0.5 * (k + k.transpose()), el.mass_matrix(inertia));
}

LinearElement make_linear_element(Eigen::MatrixXd k0, Eigen::MatrixXd m0) {
  const int dofs = static_cast<int>(k0.rows()), nodes = dofs / 6;
  if (!(nodes == 2 || nodes == 3) || k0.cols() != dofs || m0.rows() != dofs || m0.cols() != dofs)
    throw std::invalid_argument("make_linear_element: K0 and M0 must be 12 x 12 or 18 x 18");
  LinearElement lin{std::move(k0), std::move(m0), {}, {}, {}};
  const int rows = LinearElement::padded_rows(nodes);
  lin.k0_padded.assign(static_cast<std::size_t>(rows * dofs), 0.0);
  for (int j = 0; j < dofs; ++j)
    for (int i = 0; i < dofs; ++i) lin.k0_padded[static_cast<std::size_t>(rows * j + i)] = lin.k0(i, j);
  for (int a = 0; a < nodes; ++a)
    for (int b = 0; b < nodes; ++b) {
      lin.mass_translation[static_cast<std::size_t>(a * nodes + b)] = lin.m0(6 * a, 6 * b);
      lin.mass_rotation[static_cast<std::size_t>(a * nodes + b)] = lin.m0.block<3, 3>(6 * a + 3, 6 * b + 3);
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
