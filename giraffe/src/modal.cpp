// Small-amplitude natural frequencies about the current state (used by the Rayleigh calibration).
#include "model_impl.hpp"

#include "assembler.hpp"
#include "linear_rod.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace giraffe {

std::vector<double> Model::natural_frequencies(int count) const {
  const Impl& m = *impl_;
  const int n = m.topo.free_equations;
  if (count < 1 || count > n) throw std::invalid_argument("natural_frequencies: count out of range");
  // tangent stiffness at the committed state: a static trial with no increments, on a space of
  // its own (the model's spaces and step scratch stay as they are), with the rod-rod pairs in
  // contact at the committed state and the loads at the current time or load factor
  StepTrial trial;
  trial.dq = VectorXd::Zero(6 * m.topo.equation_nodes);
  SolveSpace space(m.topo, m.topo.all_rods());
  space.load_scale = m.state.t;
  space.contact_pairs = m.state.active_pairs;
  space.pair_ownership.assign(space.contact_pairs.size(), -1);
  linear_rotations(m.topo, m.state, space.elements, trial);
  const Assembler assembler(m.topo, m.state, trial);
  Assembly a;
  assembler.assemble(space, a, nullptr, 0, true);
  std::vector<std::pair<int, int>> key;
  Eigen::MatrixXd k = Eigen::MatrixXd(assembler.newton_matrix(space, a, key));
  k = 0.5 * (k + k.transpose());  // symmetric at zero load stiffness (FORMULATION.md §6)
  const Eigen::MatrixXd mass = Eigen::MatrixXd(assembler.mass(space));
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(k, mass);
  if (eig.info() != Eigen::Success) throw std::runtime_error("natural_frequencies: eigen solve failed");
  std::vector<double> w;
  for (int i = 0; i < count; ++i) w.push_back(std::sqrt(std::max(eig.eigenvalues()[i], 0.0)));
  return w;
}

}  // namespace giraffe
