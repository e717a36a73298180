// Energy bookkeeping (ledger.hpp): trapezoidal work integrals of a converged step, merged per
// solve space in a fixed order, and the totals of Model::energies.
#include "ledger.hpp"

#include "rotation.hpp"
#include "solve_space.hpp"

namespace giraffe {

namespace {

double kinetic_energy(const Topology& topo, const RodState& state, std::size_t index) {
  const ElementRef& el = topo.elements[index];
  if (const LinearElement* lin = state.linear_of(topo, index)) {
    // 1/2 [v; w]^T M0 [v; w] by M0's blocks (a linear element's mass points keep their
    // reference frames: the exact element's sum below gives the same)
    const std::size_t nn = el.nodes.size();
    double e = 0.0;
    for (std::size_t a = 0; a < nn; ++a)
      for (std::size_t b = 0; b < nn; ++b) {
        const std::size_t ia = static_cast<std::size_t>(el.nodes[a]), ib = static_cast<std::size_t>(el.nodes[b]);
        e += lin->mass_translation[a * nn + b] * state.v[ia].dot(state.v[ib]) +
             state.w[ia].dot(lin->mass_rotation[a * nn + b] * state.w[ib]);
      }
    return 0.5 * e;
  }
  const SectionInertia& m = topo.inertia[static_cast<std::size_t>(el.rod)];
  return state.with_element(el, [&](const auto& e) {
    constexpr int kNodes = std::decay_t<decltype(e)>::kNodes;
    std::array<Vector3d, kNodes> v, w;
    for (int a = 0; a < kNodes; ++a) {
      v[static_cast<std::size_t>(a)] = state.v[static_cast<std::size_t>(el.nodes[static_cast<std::size_t>(a)])];
      w[static_cast<std::size_t>(a)] = state.w[static_cast<std::size_t>(el.nodes[static_cast<std::size_t>(a)])];
    }
    return e.kinetic_energy(m, v, w);
  });
}

}  // namespace

void EnergyLedger::start(const Topology& topo, const RodState& state) {
  const Eigen::Index equations = 6 * topo.equation_nodes;
  last_load = VectorXd::Zero(equations);
  last_extra_force = VectorXd::Zero(equations);
  last_reaction_force = VectorXd::Zero(equations);
  last_damping_force = VectorXd::Zero(equations);
  element_strain.assign(topo.elements.size(), 0.0);
  element_contact.assign(topo.elements.size(), 0.0);
  element_contact_power.assign(topo.elements.size(), 0.0);
  node_extra_energy.assign(topo.node_count(), 0.0);
  node_extra_power.assign(topo.node_count(), 0.0);
  element_kinetic.resize(topo.elements.size());
  update_kinetic(topo, state);
  sum();
}

void EnergyLedger::update_kinetic(const Topology& topo, const RodState& state, const std::vector<int>& elements) {
  for (int e : elements)
    element_kinetic[static_cast<std::size_t>(e)] = kinetic_energy(topo, state, static_cast<std::size_t>(e));
}

void EnergyLedger::update_kinetic(const Topology& topo, const RodState& state) {
  for (std::size_t e = 0; e < topo.elements.size(); ++e) element_kinetic[e] = kinetic_energy(topo, state, e);
}

void EnergyLedger::book(const Topology& topo, SolveSpace& sp, const Assembly& a, const VectorXd& dq, double h) {
  Energies& delta = sp.energy_delta;  // merged into the model by merge
  // energies (trapezoidal in time; rotations through the rotation vector of each increment)
  for (int n : sp.equation_nodes) {
    const Eigen::Index e = 6 * n;
    const Vector3d d_u = dq.segment<3>(e);
    const Vector3d d_th = rotation_vector_of_rodrigues(dq.segment<3>(e + 3));
    delta.external_work += 0.5 * (last_load.segment<3>(e) + a.load.segment<3>(e)).dot(d_u) +
                           0.5 * (last_load.segment<3>(e + 3) + a.load.segment<3>(e + 3)).dot(d_th);
    // Rayleigh: trapezoidal work of C v, exact discrete balance of linear trapezoidal Newmark
    delta.dissipated += 0.5 * (last_damping_force.segment<3>(e) + a.damping_force.segment<3>(e)).dot(d_u) +
                        0.5 * (last_damping_force.segment<3>(e + 3) + a.damping_force.segment<3>(e + 3)).dot(d_th);
    delta.external_contribution_work -=
        0.5 * (last_extra_force.segment<3>(e) + a.extra_force.segment<3>(e)).dot(d_u) +
        0.5 * (last_extra_force.segment<3>(e + 3) + a.extra_force.segment<3>(e + 3)).dot(d_th);
    for (int k = 0; k < 3; ++k) {
      if (topo.equation[static_cast<std::size_t>(e + k)] >= 0) continue;  // support work of prescribed motions
      const double rn = a.residual[e + k];
      delta.external_work += 0.5 * (last_reaction_force[e + k] + rn) * d_u[k];
    }
    for (int k = 0; k < 6; ++k)
      last_reaction_force[e + k] = topo.equation[static_cast<std::size_t>(e + k)] < 0 ? a.residual[e + k] : 0.0;
    last_damping_force.segment<6>(e) = a.damping_force.segment<6>(e);
    last_load.segment<6>(e) = a.load.segment<6>(e);
    last_extra_force.segment<6>(e) = a.extra_force.segment<6>(e);
  }
  for (int ei : sp.elements) {
    const std::size_t i = static_cast<std::size_t>(ei);
    delta.dissipated += 0.5 * (element_contact_power[i] + a.element_contact_power[i]) * h;
    element_contact_power[i] = a.element_contact_power[i];
    element_contact[i] = a.element_contact_energy[i];
    element_strain[i] = a.element_energy[i];
  }
  for (int n : sp.nodes) {
    const std::size_t i = static_cast<std::size_t>(n);
    delta.external_contribution_dissipated += 0.5 * (node_extra_power[i] + a.node_extra_power[i]) * h;
    node_extra_power[i] = a.node_extra_power[i];
    node_extra_energy[i] = a.node_extra_energy[i];
  }
}

void EnergyLedger::book_rigid(SolveSpace& sp, const Assembly& a, const VectorXd& dq, double h, double kinetic_change) {
  Energies& delta = sp.energy_delta;
  double loads = 0.0, damping = 0.0, contribution = 0.0;  // trapezoidal works over the translation [J]
  for (int n : sp.equation_nodes) {
    const Eigen::Index e = 6 * n;
    const Vector3d d_u = dq.segment<3>(e);  // (no rotation)
    loads += 0.5 * (last_load.segment<3>(e) + a.load.segment<3>(e)).dot(d_u);
    damping += 0.5 * (last_damping_force.segment<3>(e) + a.damping_force.segment<3>(e)).dot(d_u);
    contribution -= 0.5 * (last_extra_force.segment<3>(e) + a.extra_force.segment<3>(e)).dot(d_u);
    last_reaction_force.segment<6>(e) = a.residual.segment<6>(e);
    last_damping_force.segment<6>(e) = a.damping_force.segment<6>(e);
    last_load.segment<6>(e) = a.load.segment<6>(e);
    last_extra_force.segment<6>(e) = a.extra_force.segment<6>(e);
  }
  // Delta T = loads + supports + contribution - damping (a rigid body: no strain)
  delta.external_work += kinetic_change - contribution + damping;  // loads and supports
  delta.external_contribution_work += contribution;
  delta.dissipated += damping;
  for (int ei : sp.elements) {
    const std::size_t i = static_cast<std::size_t>(ei);
    element_strain[i] = element_contact[i] = element_contact_power[i] = 0.0;
  }
  for (int n : sp.nodes) {
    const std::size_t i = static_cast<std::size_t>(n);
    delta.external_contribution_dissipated += 0.5 * (node_extra_power[i] + a.node_extra_power[i]) * h;
    node_extra_power[i] = a.node_extra_power[i];
    node_extra_energy[i] = a.node_extra_energy[i];
  }
}

void EnergyLedger::merge(SolveSpace& sp) {
  energy.external_work += sp.energy_delta.external_work;
  energy.dissipated += sp.energy_delta.dissipated;
  energy.external_contribution_work += sp.energy_delta.external_contribution_work;
  energy.external_contribution_dissipated += sp.energy_delta.external_contribution_dissipated;
  sp.energy_delta = Energies{};
}

void EnergyLedger::sum() {
  energy.kinetic = energy.strain = energy.contact = energy.external_contribution_potential = 0.0;
  for (std::size_t e = 0; e < element_kinetic.size(); ++e) {
    energy.kinetic += element_kinetic[e];
    energy.strain += element_strain[e];
    energy.contact += element_contact[e];
  }
  for (double u : node_extra_energy) energy.external_contribution_potential += u;
}

}  // namespace giraffe
