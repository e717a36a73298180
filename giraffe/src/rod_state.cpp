// The committed state of a model (rod_state.hpp): the one nodal update of a converged step.
#include "rod_state.hpp"

#include "rotation.hpp"

namespace giraffe {

bool RodState::motionless(const Topology& topo, const std::vector<char>& in_rod, double tol) const {
  for (std::size_t r = 0; r < topo.rod_range.size(); ++r) {
    if (!in_rod[r]) continue;
    const NodeRange range = topo.rod_range[r];
    for (int i = range.first; i < range.first + range.count; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (v[k].norm() > tol || w[k].norm() > tol || acc[k].norm() > tol || wdot[k].norm() > tol) return false;
    }
  }
  return true;
}

void RodState::set_rotations(const std::vector<Matrix3d>& reference_triad) {
  theta.resize(triad.size());
  for (std::size_t i = 0; i < triad.size(); ++i) theta[i] = rotation_vector(triad[i] * reference_triad[i].transpose());
}

void RodState::commit_node(std::size_t i, const Vector3d& d_u, const Vector3d& d_a, const Matrix3d& reference_triad,
                           const StepTrial& trial, const NewmarkCoefficients& nm) {
  x[i] += d_u;
  const Matrix3d q = rotation_matrix(d_a);
  triad[i] = retract_by(triad[i], q);
  theta[i] = rotation_vector(triad[i] * reference_triad.transpose());
  if (!trial.dynamic) return;
  // FORMULATION.md §8: translations, then rotations transported by Q(Delta alpha)
  const Vector3d v_new = nm.a4 * d_u + trial.v_pred[i];
  const Vector3d ah_new = nm.a1 * d_u - nm.a2 * v[i] - nm.a3 * acc_hat[i];
  acc[i] = nm.c1 * nm.a1 * d_u + trial.a_pred[i];
  v[i] = v_new;
  acc_hat[i] = ah_new;
  const Vector3d wt = nm.a4 * d_a + trial.w_pred[i];
  const Vector3d wh = nm.a1 * d_a - nm.a2 * w[i] - nm.a3 * wdot_hat[i];
  const Vector3d wa = nm.c1 * nm.a1 * d_a + trial.wdot_pred[i];
  w[i] = q * wt;
  wdot_hat[i] = q * wh;
  wdot[i] = q * wa;
}

}  // namespace giraffe
