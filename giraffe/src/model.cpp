// Model construction from a ModelDef (validation, numbering, welds, supports) and accessors.
#include "model_impl.hpp"

#include "disjoint_sets.hpp"

#include "giraffe/history.hpp"
#include "giraffe/reference_geometry.hpp"
#include "giraffe/rotation.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace giraffe {

namespace {

std::invalid_argument error(const std::string& where, const std::string& what) {
  return std::invalid_argument(where + ": " + what);
}

}  // namespace

Model::Impl::Impl(const ModelDef& d) : def(d) {
  if (def.rods.empty()) throw error("rods", "a rod model needs at least one rod");
  if (def.solver.increments < 1) throw error("solver.increments", "must be >= 1");
  if (def.solver.newton.max_iterations < 1) throw error("solver.newton.max_iterations", "must be >= 1");
  int node_total = 0;
  for (std::size_t r = 0; r < def.rods.size(); ++r) {
    const RodDef& rod = def.rods[r];
    const std::string where = "rods[" + std::to_string(r) + "] '" + rod.name + "'";
    const int per = rod.element == ElementType::linear ? 1 : 2;
    const int count = static_cast<int>(rod.nodes.size());
    if (count < per + 1 || (count - 1) % per != 0)
      throw error(where, "node count " + std::to_string(count) + " does not fit " +
                             (per == 1 ? "linear" : "quadratic (odd count)") + " elements");
    const SectionDef s = section_constants(rod, def.materials);
    Vector6d diag;
    diag << s.GA1, s.GA2, s.EA, s.EI1, s.EI2, s.GJ;
    if ((diag.array() <= 0.0).any()) throw error(where, "section stiffness constants must be > 0");
    if (!(s.rhoA >= 0.0) || !(s.rhoI1 >= 0.0) || !(s.rhoI2 >= 0.0) || !(s.radius >= 0.0))
      throw error(where, "section mass constants and radius must be >= 0");
    section.push_back(std::make_unique<LinearElasticSection>(diag));
    max_axial_stiffness = std::max({max_axial_stiffness, diag[0], diag[1], diag[2]});
    max_bending_stiffness = std::max({max_bending_stiffness, diag[3], diag[4], diag[5]});
    inertia.push_back({s.rhoA, Vector3d(s.rhoI1, s.rhoI2, s.rhoI1 + s.rhoI2)});
    rod_radius.push_back(s.radius);
    rod_range.push_back({node_total, count});
    const std::vector<Matrix3d> tri = nodal_triads(rod.nodes, rod.element, rod.triad_hint);
    for (int a = 0; a < count; ++a) {
      x.push_back(rod.nodes[static_cast<std::size_t>(a)]);
      triad.push_back(tri[static_cast<std::size_t>(a)]);
      reference_triad.push_back(tri[static_cast<std::size_t>(a)]);
      v.push_back(rod.initial_velocity);
      radius.push_back(s.radius);
    }
    for (int e = 0; e < (count - 1) / per; ++e) {
      ElementRef ref;
      ref.rod = static_cast<int>(r);
      ref.order = per + 1;
      for (int k = 0; k <= per; ++k) ref.nodes.push_back(node_total + e * per + k);
      ref.arc_start = e == 0 ? 0.0 : elements.back().arc_end;
      ref.arc_end = ref.arc_start;
      for (int k = 0; k < per; ++k) ref.arc_end += (x[ref.nodes[k + 1]] - x[ref.nodes[k]]).norm();
      if (per == 1) {
        ref.index = static_cast<int>(el2.size());
        el2.emplace_back(std::array<Vector3d, 2>{x[ref.nodes[0]], x[ref.nodes[1]]},
                         std::array<Matrix3d, 2>{triad[ref.nodes[0]], triad[ref.nodes[1]]});
      } else {
        ref.index = static_cast<int>(el3.size());
        el3.emplace_back(std::array<Vector3d, 3>{x[ref.nodes[0]], x[ref.nodes[1]], x[ref.nodes[2]]},
                         std::array<Matrix3d, 3>{triad[ref.nodes[0]], triad[ref.nodes[1]], triad[ref.nodes[2]]});
      }
      min_element_length = std::min(min_element_length, std::max(ref.arc_end - ref.arc_start, 1e-300));
      if (s.rhoA > 0.0) axial_transit_time = std::min(axial_transit_time, (ref.arc_end - ref.arc_start) / per * std::sqrt(s.rhoA / s.EA));
      elements.push_back(std::move(ref));
    }
    node_total += count;
  }
  const std::size_t n = x.size();
  Vector3d lo = x[0], hi = x[0];
  for (const Vector3d& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  model_size = std::max((hi - lo).norm(), 1e-300);
  acc.assign(n, Vector3d::Zero());
  acc_hat.assign(n, Vector3d::Zero());
  w.assign(n, Vector3d::Zero());
  wdot.assign(n, Vector3d::Zero());
  wdot_hat.assign(n, Vector3d::Zero());

  // welds: disjoint sets of global nodes, numbered in node order into equation nodes
  DisjointSets welded(static_cast<int>(n));
  for (std::size_t j = 0; j < def.joints.size(); ++j) {
    const WeldDef& weld = def.joints[j];
    const std::string where = "joints[" + std::to_string(j) + "]";
    if (weld.members.size() < 2) throw error(where, "a weld needs at least two members");
    int first = -1;
    for (const WeldDef::Member& m : weld.members) {
      if (m.rod < 0 || m.rod >= static_cast<int>(def.rods.size()) || m.node < 0 ||
          m.node >= rod_range[static_cast<std::size_t>(m.rod)].count)
        throw error(where, "member rod/node out of range");
      const int g = rod_range[static_cast<std::size_t>(m.rod)].first + m.node;
      if (first < 0) {
        first = g;
        continue;
      }
      if (!weld_nodes_meet(x[static_cast<std::size_t>(first)], x[static_cast<std::size_t>(g)]))
        throw error(where, "welded nodes must coincide in the reference configuration");
      welded.join(first, g);
    }
  }
  dof_node = welded.labels();
  equation_nodes = dof_node.empty() ? 0 : *std::max_element(dof_node.begin(), dof_node.end()) + 1;

  // supports: fixed equations and prescribed motions
  std::vector<bool> fixed(static_cast<std::size_t>(6 * equation_nodes), false);
  prescribed_motion.assign(static_cast<std::size_t>(equation_nodes), {-1, -1, -1, -1, -1, -1});
  for (std::size_t r = 0; r < def.rods.size(); ++r) {
    for (std::size_t s = 0; s < def.rods[r].supports.size(); ++s) {
      const SupportDef& sup = def.rods[r].supports[s];
      const std::string where = "rods[" + std::to_string(r) + "].supports[" + std::to_string(s) + "]";
      const NodeRange range = rod_range[r];
      if (sup.node != kAllNodes && (sup.node < 0 || sup.node >= range.count)) throw error(where, "node out of range");
      if (sup.motion) validate(sup.motion->history, where.c_str());
      const int lo = sup.node == kAllNodes ? 0 : sup.node;
      const int hi = sup.node == kAllNodes ? range.count : sup.node + 1;
      for (int a = lo; a < hi; ++a) {
        const int g = range.first + a;
        supports.push_back({static_cast<int>(r), g, sup.fix, sup.motion ? &*sup.motion : nullptr});
        const int entry = static_cast<int>(supports.size()) - 1;
        for (int k = 0; k < 6; ++k) {
          if (!sup.fix[static_cast<std::size_t>(k)]) continue;
          fixed[static_cast<std::size_t>(eq(g, k))] = true;
          if (sup.motion && k < 3) {
            int& pm = prescribed_motion[static_cast<std::size_t>(dof_node[static_cast<std::size_t>(g)])][static_cast<std::size_t>(k)];
            if (pm >= 0 && supports[static_cast<std::size_t>(pm)].motion != supports[static_cast<std::size_t>(entry)].motion)
              throw error(where, "two different motions drive the same DOF");
            pm = entry;
          }
        }
      }
    }
  }
  equation.assign(fixed.size(), -1);
  for (std::size_t k = 0; k < fixed.size(); ++k)
    if (!fixed[k]) equation[k] = free_equations++;
  reactions.resize(supports.size());
  for (std::size_t s = 0; s < supports.size(); ++s) reactions[s] = {supports[s].rod, supports[s].node, Eigen::Matrix<double, 6, 1>::Zero()};

  for (std::size_t l = 0; l < def.loads.size(); ++l) {
    const LoadDef& load = def.loads[l];
    const std::string where = "loads[" + std::to_string(l) + "]";
    if (load.rod < 0 || load.rod >= static_cast<int>(def.rods.size()) || load.node < 0 ||
        load.node >= rod_range[static_cast<std::size_t>(load.rod)].count)
      throw error(where, "rod/node out of range");
    validate(load.history, where.c_str());
    load_node.push_back(rod_range[static_cast<std::size_t>(load.rod)].first + load.node);
  }
  if (def.rod_rod.enabled && !(def.rod_rod.penalty > 0.0)) throw error("contact.rod_rod", "penalty must be > 0");
  if (def.rod_rod.damping < 0.0) throw error("contact.rod_rod", "damping must be >= 0");
  const double min_dt = def.solver.min_dt;
  if (min_dt < 0.0) throw error("solver.min_dt", "must be >= 0");

  dq = VectorXd::Zero(6 * equation_nodes);
  last_load = VectorXd::Zero(dq.size());
  last_extra_force = VectorXd::Zero(dq.size());
  last_reaction_force = VectorXd::Zero(dq.size());
  last_damping_force = VectorXd::Zero(dq.size());
  damping.resize(elements.size());
  rod_references.assign(def.rods.size(), RunningReferences{});
  element_strain.assign(elements.size(), 0.0);
  element_contact.assign(elements.size(), 0.0);
  element_contact_power.assign(elements.size(), 0.0);
  node_extra_energy.assign(n, 0.0);
  node_extra_power.assign(n, 0.0);
  element_kinetic.resize(elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) element_kinetic[e] = element_kinetic_energy(elements[e]);
  sum_energies();
}

double Model::Impl::element_kinetic_energy(const ElementRef& el) const {
  const SectionInertia& m = inertia[static_cast<std::size_t>(el.rod)];
  const auto& nd = el.nodes;
  if (el.order == 2)
    return el2[static_cast<std::size_t>(el.index)].kinetic_energy(m, {v[nd[0]], v[nd[1]]}, {w[nd[0]], w[nd[1]]});
  return el3[static_cast<std::size_t>(el.index)].kinetic_energy(m, {v[nd[0]], v[nd[1]], v[nd[2]]},
                                                                {w[nd[0]], w[nd[1]], w[nd[2]]});
}

void Model::Impl::sum_energies() {
  energy.kinetic = energy.strain = energy.contact = energy.external_contribution_potential = 0.0;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    energy.kinetic += element_kinetic[e];
    energy.strain += element_strain[e];
    energy.contact += element_contact[e];
  }
  for (double u : node_extra_energy) energy.external_contribution_potential += u;
}

Model::Model(const ModelDef& def) : impl_(std::make_unique<Impl>(def)) {}
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

double Model::time() const { return impl_->t; }
double Model::axial_transit_time() const { return impl_->axial_transit_time; }
int Model::node_count() const { return static_cast<int>(impl_->x.size()); }
int Model::rod_count() const { return static_cast<int>(impl_->rod_range.size()); }
int Model::element_count() const { return static_cast<int>(impl_->elements.size()); }
NodeRange Model::rod_nodes(int rod) const { return impl_->rod_range.at(static_cast<std::size_t>(rod)); }
const std::vector<int>& Model::element_nodes(int e) const { return impl_->elements.at(static_cast<std::size_t>(e)).nodes; }
int Model::element_rod(int e) const { return impl_->elements.at(static_cast<std::size_t>(e)).rod; }
const Vector3d& Model::position(int node) const { return impl_->x.at(static_cast<std::size_t>(node)); }
Vector3d Model::rotation(int node) const {
  const Impl& m = *impl_;
  const std::size_t i = static_cast<std::size_t>(node);
  return rotation_vector(m.triad.at(i) * m.reference_triad.at(i).transpose());
}
const Matrix3d& Model::triad(int node) const { return impl_->triad.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::velocity(int node) const { return impl_->v.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::angular_velocity(int node) const { return impl_->w.at(static_cast<std::size_t>(node)); }
const Vector3d& Model::acceleration(int node) const { return impl_->acc.at(static_cast<std::size_t>(node)); }
double Model::contact_radius(int node) const { return impl_->radius.at(static_cast<std::size_t>(node)); }
void Model::set_velocity(int node, const Vector3d& vel, const Vector3d& omega) {
  Impl& m = *impl_;
  // welded nodes share their motion: set every member
  const int dn = m.dof_node.at(static_cast<std::size_t>(node));
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    if (m.dof_node[i] != dn) continue;
    m.v[i] = vel;
    m.w[i] = omega;
  }
  for (std::size_t e = 0; e < m.elements.size(); ++e) m.element_kinetic[e] = m.element_kinetic_energy(m.elements[e]);
  m.sum_energies();
}
const std::vector<SupportReaction>& Model::reactions() const { return impl_->reactions; }
Energies Model::energies() const { return impl_->energy; }
const ModelDef& Model::definition() const { return impl_->def; }

bool Model::Impl::rods_at_rest(const std::vector<char>& in_rod, double horizon, double tol) const {
  if (def.gravity.squaredNorm() > 0.0) return false;
  for (std::size_t r = 0; r < rod_range.size(); ++r) {
    if (!in_rod[r]) continue;
    const NodeRange range = rod_range[r];
    for (int i = range.first; i < range.first + range.count; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (v[k].norm() > tol || w[k].norm() > tol || acc[k].norm() > tol || wdot[k].norm() > tol) return false;
    }
  }
  for (const LoadDef& load : def.loads) {
    if (!in_rod[static_cast<std::size_t>(load.rod)] || (load.force.squaredNorm() == 0.0 && load.moment.squaredNorm() == 0.0)) continue;
    // sampled over [t, t + horizon]: any non-zero value counts as active
    for (int k = 0; k <= 8; ++k)
      if (evaluate(load.history, t + horizon * k / 8.0) != 0.0) return false;
  }
  for (const SupportEntry& s : supports)
    if (in_rod[static_cast<std::size_t>(s.rod)] && s.motion != nullptr && s.motion->amplitude.squaredNorm() > 0.0) return false;
  return true;
}

bool Model::rod_at_rest(int rod, double horizon, double tol) const {
  const Impl& m = *impl_;
  // the rod and every rod welded to it
  std::vector<char> group(m.rod_range.size(), 0);
  group.at(static_cast<std::size_t>(rod)) = 1;
  for (bool grown = true; grown;) {
    grown = false;
    for (const WeldDef& weld : m.def.joints) {
      bool any = false;
      for (const auto& mem : weld.members) any = any || group[static_cast<std::size_t>(mem.rod)];
      for (const auto& mem : weld.members)
        if (any && !group[static_cast<std::size_t>(mem.rod)]) {
          group[static_cast<std::size_t>(mem.rod)] = 1;
          grown = true;
        }
    }
  }
  if (!m.rods_at_rest(group, horizon, tol)) return false;
  for (const auto& pair : m.active_pairs)
    if (group[static_cast<std::size_t>(m.elements[static_cast<std::size_t>(pair[0])].rod)] ||
        group[static_cast<std::size_t>(m.elements[static_cast<std::size_t>(pair[1])].rod)])
      return false;
  return true;
}

}  // namespace giraffe
