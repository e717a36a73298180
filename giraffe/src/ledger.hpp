#pragma once
// Energy bookkeeping of a model (Model::energies): the values at the last converged state per
// element and node, the forces of that state for the trapezoidal work integrals, and the totals.
// A solve space's commit books its increments into the space (SolveSpace::energy_delta); the
// model merges them in a fixed order (merge), so the totals do not depend on the thread count.

#include "giraffe/model_types.hpp"
#include "rod_state.hpp"
#include "topology.hpp"

#include <Eigen/Core>

#include <vector>

namespace giraffe {

struct Assembly;
struct SolveSpace;

struct EnergyLedger {
  Energies energy;
  VectorXd last_load, last_extra_force, last_reaction_force, last_damping_force;  ///< per equation
  std::vector<double> element_strain, element_kinetic, element_contact, element_contact_power;  ///< per element
  std::vector<double> node_extra_energy, node_extra_power;  ///< per node

  /// Sized for the topology, the kinetic energy of the initial state, totals.
  void start(const Topology& topo, const RodState& state);
  /// Books the converged step of space `sp` (assembly `a`, increments `dq`, step size h, 0 in
  /// statics) into sp.energy_delta and keeps the forces of the new state.
  void book(const Topology& topo, SolveSpace& sp, const Assembly& a, const VectorXd& dq, double h);
  /// Books the step of a space of rigid parts (rigid_step.cpp): loads, Rayleigh and contribution
  /// trapezoidal as in book(), the supports' work what the motion needs (`kinetic_change` of
  /// the space's elements minus the other works plus the dissipation).
  void book_rigid(SolveSpace& sp, const Assembly& a, const VectorXd& dq, double h, double kinetic_change);
  /// Kinetic energies of the given elements at the committed state.
  void update_kinetic(const Topology& topo, const RodState& state, const std::vector<int>& elements);
  void update_kinetic(const Topology& topo, const RodState& state);
  /// Adds what the space's commits recorded to the model and clears it there.
  void merge(SolveSpace& sp);
  /// Totals of the per-element and per-node energies into `energy`.
  void sum();
};

}  // namespace giraffe
