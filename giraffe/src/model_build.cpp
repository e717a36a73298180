// Model construction from a ModelDef: validation, rods and elements, weld numbering, supports
// and loads (the Topology and the initial RodState).
#include "model_impl.hpp"

#include "disjoint_sets.hpp"
#include "giraffe/reference_geometry.hpp"
#include "history.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace giraffe {

namespace {

std::invalid_argument error(const std::string& where, const std::string& what) {
  return std::invalid_argument(where + ": " + what);
}

// The section of rod r into the topology (validated), returning its constants.
SectionDef add_section(Topology& topo, std::size_t r) {
  const RodDef& rod = topo.def.rods[r];
  const std::string where = "rods[" + std::to_string(r) + "] '" + rod.name + "'";
  const SectionDef s = section_constants(rod, topo.def.materials);
  Vector6d diag;
  diag << s.GA1, s.GA2, s.EA, s.EI1, s.EI2, s.GJ;
  if ((diag.array() <= 0.0).any()) throw error(where, "section stiffness constants must be > 0");
  if (!(s.rhoA >= 0.0) || !(s.rhoI1 >= 0.0) || !(s.rhoI2 >= 0.0) || !(s.radius >= 0.0))
    throw error(where, "section mass constants and radius must be >= 0");
  topo.section.push_back(std::make_unique<LinearElasticSection>(diag));
  topo.max_axial_stiffness = std::max({topo.max_axial_stiffness, diag[0], diag[1], diag[2]});
  topo.max_bending_stiffness = std::max({topo.max_bending_stiffness, diag[3], diag[4], diag[5]});
  topo.inertia.push_back({s.rhoA, Vector3d(s.rhoI1, s.rhoI2, s.rhoI1 + s.rhoI2)});
  topo.rod_radius.push_back(s.radius);
  return s;
}

// Rod r: its section, nodes (reference triads) and elements.
void add_rod(Topology& topo, RodState& state, std::size_t r) {
  const RodDef& rod = topo.def.rods[r];
  const int per = rod.element == ElementType::linear ? 1 : 2;
  const int count = static_cast<int>(rod.nodes.size());
  if (count < per + 1 || (count - 1) % per != 0)
    throw error("rods[" + std::to_string(r) + "] '" + rod.name + "'",
                "node count " + std::to_string(count) + " does not fit " +
                    (per == 1 ? "linear" : "quadratic (odd count)") + " elements");
  if (!(rod.linear_limit > 0.0))
    throw error("rods[" + std::to_string(r) + "] '" + rod.name + "'", "linear_limit must be > 0");
  const SectionDef s = add_section(topo, r);
  const int first = static_cast<int>(state.x.size());
  topo.rod_range.push_back({first, count});
  const std::vector<Matrix3d> tri = nodal_triads(rod.nodes, rod.element, rod.triad_hint);
  for (int a = 0; a < count; ++a) {
    state.x.push_back(rod.nodes[static_cast<std::size_t>(a)]);
    state.triad.push_back(tri[static_cast<std::size_t>(a)]);
    topo.reference_triad.push_back(tri[static_cast<std::size_t>(a)]);
    topo.reference_x.push_back(rod.nodes[static_cast<std::size_t>(a)]);
    state.v.push_back(rod.initial_velocity);
    topo.radius.push_back(s.radius);
  }
  const auto& x = state.x;
  const auto& triad = state.triad;
  for (int e = 0; e < (count - 1) / per; ++e) {
    ElementRef ref;
    ref.rod = static_cast<int>(r);
    ref.order = per + 1;
    for (int k = 0; k <= per; ++k) ref.nodes.push_back(first + e * per + k);
    ref.arc_start = e == 0 ? 0.0 : topo.elements.back().arc_end;
    ref.arc_end = ref.arc_start;
    for (int k = 0; k < per; ++k) ref.arc_end += (x[ref.nodes[k + 1]] - x[ref.nodes[k]]).norm();
    if (per == 1) {
      ref.index = static_cast<int>(state.el2.size());
      state.el2.emplace_back(std::array<Vector3d, 2>{x[ref.nodes[0]], x[ref.nodes[1]]},
                             std::array<Matrix3d, 2>{triad[ref.nodes[0]], triad[ref.nodes[1]]});
    } else {
      ref.index = static_cast<int>(state.el3.size());
      state.el3.emplace_back(std::array<Vector3d, 3>{x[ref.nodes[0]], x[ref.nodes[1]], x[ref.nodes[2]]},
                             std::array<Matrix3d, 3>{triad[ref.nodes[0]], triad[ref.nodes[1]], triad[ref.nodes[2]]});
    }
    if (rod.model == RodModel::linear || rod.model == RodModel::automatic) {
      const RodSection& sec = *topo.section.back();
      const SectionInertia& in = topo.inertia.back();
      if (per == 1)
        add_linear_form(topo.linear, linearise<2>(state.el2.back(), sec, in, {x[ref.nodes[0]], x[ref.nodes[1]]}));
      else
        add_linear_form(topo.linear,
                        linearise<3>(state.el3.back(), sec, in, {x[ref.nodes[0]], x[ref.nodes[1]], x[ref.nodes[2]]}));
    } else {
      add_no_linear_form(topo.linear);
    }
    const double length = ref.arc_end - ref.arc_start;
    topo.min_element_length = std::min(topo.min_element_length, std::max(length, 1e-300));
    if (s.rhoA > 0.0 && rod.model != RodModel::rigid) topo.axial_transit_time = std::min(topo.axial_transit_time, length / per * std::sqrt(s.rhoA / s.EA));
    topo.elements.push_back(std::move(ref));
  }
}

// Welds: disjoint sets of global nodes, numbered in node order into equation nodes.
void number_welds(Topology& topo, const RodState& state) {
  const ModelDef& def = topo.def;
  DisjointSets welded(static_cast<int>(state.x.size()));
  for (std::size_t j = 0; j < def.joints.size(); ++j) {
    const WeldDef& weld = def.joints[j];
    const std::string where = "joints[" + std::to_string(j) + "]";
    if (weld.members.size() < 2) throw error(where, "a weld needs at least two members");
    int first = -1;
    for (const WeldDef::Member& m : weld.members) {
      if (m.rod < 0 || m.rod >= static_cast<int>(def.rods.size()) || m.node < 0 ||
          m.node >= topo.rod_range[static_cast<std::size_t>(m.rod)].count)
        throw error(where, "member rod/node out of range");
      const int g = topo.rod_range[static_cast<std::size_t>(m.rod)].first + m.node;
      if (first < 0) {
        first = g;
        continue;
      }
      if (!weld_nodes_meet(state.x[static_cast<std::size_t>(first)], state.x[static_cast<std::size_t>(g)]))
        throw error(where, "welded nodes must coincide in the reference configuration");
      welded.join(first, g);
    }
  }
  topo.dof_node = welded.labels();
  topo.equation_nodes = topo.dof_node.empty() ? 0 : *std::max_element(topo.dof_node.begin(), topo.dof_node.end()) + 1;
}

// Supports of rod r: support entries, fixed equations and prescribed motions.
void add_supports(Topology& topo, std::size_t r, std::vector<bool>& fixed) {
  for (std::size_t s = 0; s < topo.def.rods[r].supports.size(); ++s) {
    const SupportDef& sup = topo.def.rods[r].supports[s];
    const std::string where = "rods[" + std::to_string(r) + "].supports[" + std::to_string(s) + "]";
    const NodeRange range = topo.rod_range[r];
    if (sup.node != kAllNodes && (sup.node < 0 || sup.node >= range.count)) throw error(where, "node out of range");
    if (sup.motion) validate(sup.motion->history, where.c_str());
    const int lo = sup.node == kAllNodes ? 0 : sup.node;
    const int hi = sup.node == kAllNodes ? range.count : sup.node + 1;
    for (int a = lo; a < hi; ++a) {
      const int g = range.first + a;
      topo.supports.push_back({static_cast<int>(r), g, sup.fix, sup.motion ? &*sup.motion : nullptr});
      const int entry = static_cast<int>(topo.supports.size()) - 1;
      for (int k = 0; k < 6; ++k) {
        if (!sup.fix[static_cast<std::size_t>(k)]) continue;
        fixed[static_cast<std::size_t>(topo.eq(g, k))] = true;
        if (!sup.motion || k >= 3) continue;
        int& pm = topo.prescribed_motion[static_cast<std::size_t>(topo.dof_node[static_cast<std::size_t>(g)])][static_cast<std::size_t>(k)];
        if (pm >= 0 && topo.supports[static_cast<std::size_t>(pm)].motion != topo.supports[static_cast<std::size_t>(entry)].motion)
          throw error(where, "two different motions drive the same DOF");
        pm = entry;
      }
    }
  }
}

// The rigid parts (checked by rigid_parts) with their nodes, before the equations are numbered.
void find_rigid_parts(Topology& topo) {
  std::vector<RigidPart> parts;
  try {
    parts = rigid_parts(topo.def);
  } catch (const RigidInputError& e) {
    throw error(e.pointer(), e.what());
  }
  topo.rigid_of_rod.assign(topo.def.rods.size(), -1);
  topo.rigid_node.assign(topo.node_count(), 0);
  for (RigidPart& part : parts) {
    RigidRuntime rt;
    const int index = static_cast<int>(topo.rigid.size());
    std::vector<char> seen(static_cast<std::size_t>(topo.equation_nodes), 0);
    for (int r : part.rods) {
      topo.rigid_of_rod[static_cast<std::size_t>(r)] = index;
      const NodeRange range = topo.rod_range[static_cast<std::size_t>(r)];
      for (int i = range.first; i < range.first + range.count; ++i) {
        rt.nodes.push_back(i);
        topo.rigid_node[static_cast<std::size_t>(i)] = 1;
        const int en = topo.dof_node[static_cast<std::size_t>(i)];
        if (seen[static_cast<std::size_t>(en)]) continue;
        seen[static_cast<std::size_t>(en)] = 1;
        rt.equation_nodes.push_back(en);
        rt.representative.push_back(i);
      }
    }
    rt.split = part_split(topo.def, part.rods, rt.center);
    rt.part = std::move(part);
    topo.rigid.push_back(std::move(rt));
  }
}

// Support entries of each rigid part, in the order of its RigidSplit (rod, support, node).
void assign_rigid_supports(Topology& topo) {
  for (std::size_t k = 0; k < topo.supports.size(); ++k) {
    const int p = topo.rigid_of_rod[static_cast<std::size_t>(topo.supports[k].rod)];
    if (p >= 0) topo.rigid[static_cast<std::size_t>(p)].supports.push_back(static_cast<int>(k));
  }
}

// Free equations in (equation node, component) order.
void number_equations(Topology& topo) {
  std::vector<bool> fixed(static_cast<std::size_t>(6 * topo.equation_nodes), false);
  topo.prescribed_motion.assign(static_cast<std::size_t>(topo.equation_nodes), {-1, -1, -1, -1, -1, -1});
  for (std::size_t r = 0; r < topo.def.rods.size(); ++r) add_supports(topo, r, fixed);
  // a rigid rod has no free equation: its motion is prescribed (rigid_step.cpp)
  for (std::size_t i = 0; i < topo.node_count(); ++i)
    if (topo.rigid_node[i])
      for (int k = 0; k < 6; ++k) fixed[static_cast<std::size_t>(topo.eq(static_cast<int>(i), k))] = true;
  topo.equation.assign(fixed.size(), -1);
  for (std::size_t k = 0; k < fixed.size(); ++k)
    if (!fixed[k]) topo.equation[k] = topo.free_equations++;
}

void add_loads(Topology& topo) {
  const ModelDef& def = topo.def;
  for (std::size_t l = 0; l < def.loads.size(); ++l) {
    const LoadDef& load = def.loads[l];
    const std::string where = "loads[" + std::to_string(l) + "]";
    if (load.rod < 0 || load.rod >= static_cast<int>(def.rods.size()) || load.node < 0 ||
        load.node >= topo.rod_range[static_cast<std::size_t>(load.rod)].count)
      throw error(where, "rod/node out of range");
    validate(load.history, where.c_str());
    topo.load_node.push_back(topo.rod_range[static_cast<std::size_t>(load.rod)].first + load.node);
  }
  if (def.rod_rod.enabled && !(def.rod_rod.penalty > 0.0)) throw error("contact.rod_rod", "penalty must be > 0");
  if (def.rod_rod.damping < 0.0) throw error("contact.rod_rod", "damping must be >= 0");
  if (def.solver.min_dt < 0.0) throw error("solver.min_dt", "must be >= 0");
}

}  // namespace

Model::Impl::Impl(const ModelDef& d) {
  topo.def = d;
  const ModelDef& def = topo.def;
  if (def.rods.empty()) throw error("rods", "a rod model needs at least one rod");
  if (def.solver.increments < 1) throw error("solver.increments", "must be >= 1");
  if (def.solver.newton.max_iterations < 1) throw error("solver.newton.max_iterations", "must be >= 1");
  for (std::size_t r = 0; r < def.rods.size(); ++r) add_rod(topo, state, r);
  const std::size_t n = state.x.size();
  Vector3d lo = state.x[0], hi = state.x[0];
  for (const Vector3d& p : state.x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  topo.model_size = std::max((hi - lo).norm(), 1e-300);
  for (auto* field : {&state.acc, &state.acc_hat, &state.w, &state.wdot, &state.wdot_hat}) field->assign(n, Vector3d::Zero());
  number_welds(topo, state);
  find_rigid_parts(topo);
  number_equations(topo);
  assign_rigid_supports(topo);
  state.reactions.resize(topo.supports.size());
  for (std::size_t s = 0; s < topo.supports.size(); ++s)
    state.reactions[s] = {topo.supports[s].rod, topo.supports[s].node, Eigen::Matrix<double, 6, 1>::Zero()};
  add_loads(topo);
  trial.dq = VectorXd::Zero(6 * topo.equation_nodes);
  trial.damping.resize(topo.elements.size());
  state.references.assign(def.rods.size(), RunningReferences{});
  state.linear_limit_passed.assign(def.rods.size(), 0);
  state.set_rotations(topo.reference_triad);
  for (const RodDef& rod : def.rods)
    state.solved_linear.push_back(rod.model == RodModel::linear || rod.model == RodModel::automatic ? 1 : 0);
  // a rigid part starts with the velocity and acceleration of its prescribed motion
  const bool dynamic = def.solver.analysis == Analysis::dynamic;
  for (const RigidRuntime& rt : topo.rigid) {
    const RigidMotion mo = rt.motion(0.0, dynamic);
    for (int i : rt.nodes) {
      const std::size_t k = static_cast<std::size_t>(i);
      state.v[k] = mo.v;
      state.acc[k] = state.acc_hat[k] = mo.a;
    }
  }
  ledger.start(topo, state);
}

}  // namespace giraffe
