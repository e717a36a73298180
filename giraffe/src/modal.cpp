// Small-amplitude natural frequencies about the current state (used by the Rayleigh calibration).
#include "model_impl.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace giraffe {

std::vector<double> Model::natural_frequencies(int count) const {
  Model::Impl& m = *impl_;
  const int n = m.free_equations;
  if (count < 1 || count > n) throw std::invalid_argument("natural_frequencies: count out of range");
  // tangent stiffness at the committed state (static assembly, no increments)
  const bool was_dynamic = m.dynamic;
  m.dynamic = false;
  m.dq.setZero();
  std::vector<int> rods(m.rod_range.size());
  for (std::size_t r = 0; r < rods.size(); ++r) rods[r] = static_cast<int>(r);
  SolveSpace& space = m.space_of(rods);
  space.load_scale = m.t;
  Assembly a;
  m.assemble(space, a, nullptr, 0);
  m.dynamic = was_dynamic;
  std::vector<std::pair<int, int>> key;
  Eigen::MatrixXd k = Eigen::MatrixXd(m.newton_matrix(space, a, key));
  k = 0.5 * (k + k.transpose());  // symmetric at zero load stiffness (note §6)
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  for (const ElementRef& e : m.elements) {
    const SectionInertia& in = m.inertia[static_cast<std::size_t>(e.rod)];
    const Eigen::MatrixXd me = e.order == 2 ? Eigen::MatrixXd(m.el2[static_cast<std::size_t>(e.index)].mass_matrix(in))
                                            : Eigen::MatrixXd(m.el3[static_cast<std::size_t>(e.index)].mass_matrix(in));
    for (int i = 0; i < me.rows(); ++i) {
      const int ri = m.equation[static_cast<std::size_t>(m.eq(e.nodes[static_cast<std::size_t>(i / 6)], i % 6))];
      for (int j = 0; j < me.cols() && ri >= 0; ++j) {
        const int cj = m.equation[static_cast<std::size_t>(m.eq(e.nodes[static_cast<std::size_t>(j / 6)], j % 6))];
        if (cj >= 0) mass(ri, cj) += me(i, j);
      }
    }
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(k, mass);
  if (eig.info() != Eigen::Success) throw std::runtime_error("natural_frequencies: eigen solve failed");
  std::vector<double> w;
  for (int i = 0; i < count; ++i) w.push_back(std::sqrt(std::max(eig.eigenvalues()[i], 0.0)));
  return w;
}

}  // namespace giraffe
