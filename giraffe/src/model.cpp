// giraffe::Model: the public accessors over the owned parts of Model::Impl (model_impl.hpp).
#include "model_impl.hpp"

#include "linear_rod.hpp"
#include "rotation.hpp"

#include <stdexcept>

namespace giraffe {

Model::Model(const ModelDef& def) : impl_(std::make_unique<Impl>(def)) {}
Model::~Model() = default;

double Model::time() const { return impl_->state.t; }
double Model::axial_transit_time() const { return impl_->topo.axial_transit_time; }
int Model::node_count() const { return static_cast<int>(impl_->state.x.size()); }
int Model::rod_count() const { return static_cast<int>(impl_->topo.rod_range.size()); }
int Model::element_count() const { return static_cast<int>(impl_->topo.elements.size()); }
NodeRange Model::rod_nodes(int rod) const { return impl_->topo.rod_range.at(static_cast<std::size_t>(rod)); }
const std::vector<int>& Model::element_nodes(int e) const { return impl_->topo.elements.at(static_cast<std::size_t>(e)).nodes; }
int Model::element_rod(int e) const { return impl_->topo.elements.at(static_cast<std::size_t>(e)).rod; }
const Vector3d& Model::position(int node) const { return impl_->state.x.at(static_cast<std::size_t>(node)); }
std::pair<double, double> Model::linear_measure(int rod) const {
  const LinearMeasure m = linear_measures(impl_->topo, impl_->state).at(static_cast<std::size_t>(rod));
  return {m.rotation, m.strain};
}

bool Model::solved_linear(int rod) const { return impl_->state.solved_linear.at(static_cast<std::size_t>(rod)) != 0; }

Vector3d Model::rotation(int node) const {
  if (node < 0 || node >= node_count()) throw std::out_of_range("giraffe::Model::rotation: node out of range");
  return impl_->state.theta[static_cast<std::size_t>(node)];
}
const Matrix3d& Model::triad(int node) const { return impl_->state.triad.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::velocity(int node) const { return impl_->state.v.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::angular_velocity(int node) const { return impl_->state.w.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::acceleration(int node) const { return impl_->state.acc.at(static_cast<std::size_t>(node)); }
double Model::contact_radius(int node) const { return impl_->topo.radius.at(static_cast<std::size_t>(node)); }
void Model::set_velocity(int node, const Vector3d& vel, const Vector3d& omega) {
  Impl& m = *impl_;
  // welded nodes share their motion: set every member
  const int dn = m.topo.dof_node.at(static_cast<std::size_t>(node));
  for (std::size_t i = 0; i < m.state.x.size(); ++i) {
    if (m.topo.dof_node[i] != dn) continue;
    m.state.v[i] = vel;
    m.state.w[i] = omega;
  }
  m.ledger.update_kinetic(m.topo, m.state);
  m.ledger.sum();
}
const std::vector<SupportReaction>& Model::reactions() const { return impl_->state.reactions; }
Energies Model::energies() const { return impl_->ledger.energy; }
const ModelDef& Model::definition() const { return impl_->topo.def; }

bool Model::rod_at_rest(int rod, double horizon, double tol) const {
  const Impl& m = *impl_;
  // the rod and every rod welded to it
  std::vector<char> group(m.topo.rod_range.size(), 0);
  group.at(static_cast<std::size_t>(rod)) = 1;
  for (bool grown = true; grown;) {
    grown = false;
    for (const WeldDef& weld : m.topo.def.joints) {
      bool any = false;
      for (const auto& mem : weld.members) any = any || group[static_cast<std::size_t>(mem.rod)];
      for (const auto& mem : weld.members)
        if (any && !group[static_cast<std::size_t>(mem.rod)]) {
          group[static_cast<std::size_t>(mem.rod)] = 1;
          grown = true;
        }
    }
  }
  if (!m.topo.rods_undriven(group, m.state.t, horizon) || !m.state.motionless(m.topo, group, tol)) return false;
  for (const auto& pair : m.state.active_pairs)
    if (group[static_cast<std::size_t>(m.topo.elements[static_cast<std::size_t>(pair[0])].rod)] ||
        group[static_cast<std::size_t>(m.topo.elements[static_cast<std::size_t>(pair[1])].rod)])
      return false;
  return true;
}

}  // namespace giraffe
