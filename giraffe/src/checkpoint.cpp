// Restart checkpoints of giraffe (Model::save_state / restore_state, RodElement state): the
// committed state a dynamic step reads, written into and read back from a common::StateArchive.
#include "model_impl.hpp"

#include <stdexcept>

namespace giraffe {

template <int NN>
void RodElement<NN>::save_state(std::vector<double>& state) const {
  for (const GaussPoint& gp : gauss_) {
    state.insert(state.end(), gp.lambda.data(), gp.lambda.data() + 9);
    state.insert(state.end(), gp.k.data(), gp.k.data() + 3);
  }
  for (const MassPoint& mp : mass_) state.insert(state.end(), mp.lambda.data(), mp.lambda.data() + 9);
}

template <int NN>
const double* RodElement<NN>::restore_state(const double* state) {
  for (GaussPoint& gp : gauss_) {
    std::copy(state, state + 9, gp.lambda.data());
    std::copy(state + 9, state + 12, gp.k.data());
    state += 12;
  }
  for (MassPoint& mp : mass_) {
    std::copy(state, state + 9, mp.lambda.data());
    state += 9;
  }
  return state;
}

template void RodElement<2>::save_state(std::vector<double>&) const;
template void RodElement<3>::save_state(std::vector<double>&) const;
template const double* RodElement<2>::restore_state(const double*);
template const double* RodElement<3>::restore_state(const double*);

namespace {

// Energies in declaration order.
std::vector<double> energy_values(const Energies& e) {
  return {e.kinetic, e.strain, e.contact, e.dissipated, e.external_work,
          e.external_contribution_work, e.external_contribution_potential,
          e.external_contribution_dissipated};
}

std::vector<double> to_std(const VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void from_std(const std::vector<double>& in, VectorXd& v) {
  v = Eigen::Map<const VectorXd>(in.data(), static_cast<Eigen::Index>(in.size()));
}

}  // namespace

void Model::save_state(common::StateArchive& out) {
  Impl& m = *impl_;
  out.put_all("x", m.x);
  out.put_all("triad", m.triad);
  out.put_all("v", m.v);
  out.put_all("a", m.acc);
  out.put_all("a_hat", m.acc_hat);
  out.put_all("w", m.w);
  out.put_all("wdot", m.wdot);
  out.put_all("wdot_hat", m.wdot_hat);
  std::vector<double> elements;
  for (const RodElement<2>& e : m.el2) e.save_state(elements);
  for (const RodElement<3>& e : m.el3) e.save_state(elements);
  out.put_all("element_state", elements);
  out.put("t", m.t);
  out.put_integer("step_count", m.step_count);
  out.put_integer("dynamic", m.dynamic ? 1 : 0);
  out.put_integer("initial_acceleration_done", m.initial_acceleration_done ? 1 : 0);
  std::vector<double> refs;
  for (const Impl::RunningReferences& r : m.rod_references) refs.insert(refs.end(), {r.force, r.moment, r.du, r.da, r.energy});
  out.put_all("newton_references", refs);
  std::vector<std::int64_t> pairs;
  for (const auto& p : m.active_pairs) pairs.insert(pairs.end(), {p[0], p[1]});
  out.put_integers("active_pairs", pairs);
  out.put_all("energy", energy_values(m.energy));
  out.put_all("last_load", to_std(m.last_load));
  out.put_all("last_extra_force", to_std(m.last_extra_force));
  out.put_all("last_reaction_force", to_std(m.last_reaction_force));
  out.put_all("last_damping_force", to_std(m.last_damping_force));
  out.put_all("element_strain", m.element_strain);
  out.put_all("element_kinetic", m.element_kinetic);
  out.put_all("element_contact", m.element_contact);
  out.put_all("element_contact_power", m.element_contact_power);
  out.put_all("node_extra_energy", m.node_extra_energy);
  out.put_all("node_extra_power", m.node_extra_power);
  std::vector<Eigen::Matrix<double, 6, 1>> reactions;
  for (const SupportReaction& r : m.reactions) reactions.push_back(r.values);
  out.put_all("reactions", reactions);
  // The caches that cannot be saved go in the saving run too (see model.hpp).
  m.whole.reset();
  m.component_spaces.clear();
}

void Model::restore_state(const common::StateArchive& in) {
  Impl& m = *impl_;
  const long n = static_cast<long>(m.x.size());
  in.get_all("x", m.x, n);
  in.get_all("triad", m.triad, n);
  in.get_all("v", m.v, n);
  in.get_all("a", m.acc, n);
  in.get_all("a_hat", m.acc_hat, n);
  in.get_all("w", m.w, n);
  in.get_all("wdot", m.wdot, n);
  in.get_all("wdot_hat", m.wdot_hat, n);
  std::vector<double> elements;
  in.get_all("element_state", elements,
             static_cast<long>(m.el2.size()) * RodElement<2>::kStateSize +
                 static_cast<long>(m.el3.size()) * RodElement<3>::kStateSize);
  const double* p = elements.data();
  for (RodElement<2>& e : m.el2) p = e.restore_state(p);
  for (RodElement<3>& e : m.el3) p = e.restore_state(p);
  m.t = in.real("t");
  m.step_count = static_cast<int>(in.integer("step_count"));
  m.dynamic = in.integer("dynamic") != 0;
  m.initial_acceleration_done = in.integer("initial_acceleration_done") != 0;
  std::vector<double> refs;
  in.get_all("newton_references", refs, 5 * static_cast<long>(m.rod_references.size()));
  for (std::size_t r = 0; r < m.rod_references.size(); ++r)
    m.rod_references[r] = {refs[5 * r], refs[5 * r + 1], refs[5 * r + 2], refs[5 * r + 3], refs[5 * r + 4]};
  std::vector<std::int64_t> pairs;
  in.get_integers("active_pairs", pairs);
  m.active_pairs.clear();
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) {
    if (pairs[k] < 0 || pairs[k + 1] < 0 || pairs[k] >= static_cast<std::int64_t>(m.elements.size()) ||
        pairs[k + 1] >= static_cast<std::int64_t>(m.elements.size()))
      throw std::invalid_argument("the checkpoint's rod-rod pairs name elements this case does not have");
    m.active_pairs.push_back({static_cast<int>(pairs[k]), static_cast<int>(pairs[k + 1])});
  }
  std::vector<double> e;
  in.get_all("energy", e, static_cast<long>(energy_values(m.energy).size()));
  m.energy = {e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]};
  const long equations = static_cast<long>(m.dq.size());
  std::vector<double> v;
  in.get_all("last_load", v, equations);
  from_std(v, m.last_load);
  in.get_all("last_extra_force", v, equations);
  from_std(v, m.last_extra_force);
  in.get_all("last_reaction_force", v, equations);
  from_std(v, m.last_reaction_force);
  in.get_all("last_damping_force", v, equations);
  from_std(v, m.last_damping_force);
  const long ne = static_cast<long>(m.elements.size());
  in.get_all("element_strain", m.element_strain, ne);
  in.get_all("element_kinetic", m.element_kinetic, ne);
  in.get_all("element_contact", m.element_contact, ne);
  in.get_all("element_contact_power", m.element_contact_power, ne);
  in.get_all("node_extra_energy", m.node_extra_energy, n);
  in.get_all("node_extra_power", m.node_extra_power, n);
  std::vector<Eigen::Matrix<double, 6, 1>> reactions;
  in.get_all("reactions", reactions, static_cast<long>(m.reactions.size()));
  for (std::size_t s = 0; s < reactions.size(); ++s) m.reactions[s].values = reactions[s];
  m.whole.reset();
  m.component_spaces.clear();
}

}  // namespace giraffe
