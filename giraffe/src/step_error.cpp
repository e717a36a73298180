// Error-controlled steps (cases/README.md "Error-controlled steps"): the in-memory copy of the
// committed state a rejected step returns to, and the Zienkiewicz & Xie (1991) local error
// estimate of a Newmark step.
#include "model_impl.hpp"

#include <algorithm>
#include <cmath>

namespace giraffe {

struct StateCopy::Data {
  RodState state;
  EnergyLedger ledger;
};

StateCopy::StateCopy() = default;
StateCopy::~StateCopy() = default;
StateCopy::StateCopy(StateCopy&&) noexcept = default;
StateCopy& StateCopy::operator=(StateCopy&&) noexcept = default;

void Model::keep_state(StateCopy& into) const {
  if (!into.data) into.data = std::make_unique<StateCopy::Data>();
  into.data->state = impl_->state;  // vectors keep their capacity: no allocation once warm
  into.data->ledger = impl_->ledger;
}

void Model::return_to(const StateCopy& copy) {
  impl_->state = copy.data->state;
  impl_->ledger = copy.data->ledger;
}

StepError Model::step_error(const StateCopy& before) const {
  // Zienkiewicz & Xie (1991): the Newmark displacement differs from the Taylor series
  // of the exact one by (beta - 1/6) h^3 da/dt + O(h^4); with da/dt ~ (a_{n+1} - a_n) / h the
  // local error is e = (beta - 1/6) h^2 (a_{n+1} - a_n), O(h^3). Rotations alike, from the
  // spatial angular accelerations (both transported to the same frame is a higher-order term).
  const RodState& now = impl_->state;
  const RodState& was = before.data->state;
  const double h = now.t - was.t;
  StepError e;
  if (!(h > 0.0)) return e;
  const double beta = newmark_coefficients(impl_->topo.def.solver.newmark, h).beta;
  const double c = std::abs(beta - 1.0 / 6.0) * h * h;
  for (std::size_t i = 0; i < now.x.size(); ++i) {
    if (impl_->topo.rigid_node[i]) continue;  // a rigid part follows its prescribed motion exactly
    const double u = c * (now.acc[i] - was.acc[i]).norm(), theta = c * (now.wdot[i] - was.wdot[i]).norm();
    e.displacement = std::max(e.displacement, u);
    e.rotation = std::max(e.rotation, theta);
    e.surface = std::max(e.surface, u + impl_->topo.radius[i] * theta);
  }
  return e;
}

}  // namespace giraffe
