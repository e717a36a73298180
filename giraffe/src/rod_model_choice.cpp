// RodModel "auto" before the run (rod_model_choice.hpp).
#include "giraffe/rod_model_choice.hpp"

#include "giraffe/model.hpp"
#include "giraffe/partition.hpp"
#include "giraffe/section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace giraffe {

namespace {

using Eigen::Vector3d;

/// Lengths of the rods of `def` that each node stands for (half of each adjacent chord), per rod.
std::vector<std::vector<double>> tributary_lengths(const ModelDef& def, double& total) {
  std::vector<std::vector<double>> l;
  total = 0.0;
  for (const RodDef& rod : def.rods) {
    std::vector<double> w(rod.nodes.size(), 0.0);
    for (std::size_t k = 1; k < rod.nodes.size(); ++k) {
      const double c = (rod.nodes[k] - rod.nodes[k - 1]).norm();
      w[k - 1] += 0.5 * c;
      w[k] += 0.5 * c;
      total += c;
    }
    l.push_back(std::move(w));
  }
  return l;
}

/// A linear static copy of `part` with its own loads replaced by `nodal` (per rod and node).
ModelDef static_case(const ModelDef& part, bool with_gravity_and_loads, const std::vector<std::vector<Vector3d>>& nodal) {
  ModelDef d = part;
  for (RodDef& rod : d.rods) rod.model = RodModel::linear;
  d.solver.analysis = Analysis::static_analysis;
  d.solver.increments = 1;
  d.solver.newton.reuse_factorization = ReuseFactorization::never;
  d.rod_rod.enabled = false;
  d.solver.max_rotation_increment = 1e300;  // a linear solve is one step whatever its size
  d.solver.newton.max_iterations = 2;  // one solve and its check; a singular part fails fast
  if (!with_gravity_and_loads) {
    d.gravity.setZero();
    d.loads.clear();
    for (RodDef& rod : d.rods)
      for (SupportDef& s : rod.supports) s.motion.reset();
  }
  for (std::size_t r = 0; r < nodal.size(); ++r)
    for (std::size_t n = 0; n < nodal[r].size(); ++n)
      if (nodal[r][n].squaredNorm() > 0.0)
        d.loads.push_back({static_cast<int>(r), static_cast<int>(n), nodal[r][n], Vector3d::Zero(), {}});
  return d;
}

/// The translations of `part` that no support holds (a screen held in x and z only is free
/// along y): "xyz"'s letters of those axes.
std::string free_translations(const ModelDef& part) {
  std::string free;
  for (int k = 0; k < 3; ++k) {
    bool held = false;
    for (const RodDef& rod : part.rods)
      for (const SupportDef& sup : rod.supports) held = held || sup.fix[static_cast<std::size_t>(k)];
    if (!held) free += "xyz"[k];
  }
  return free;
}

/// Inertia relief along the free translations of a static case `d` (MSC Nastran Linear Static
/// Analysis User's Guide, "Inertia relief"): along a translation K0 leaves free a load has no
/// static equilibrium; it accelerates the part rigidly, a_k = F_k / M, and the part deforms under
/// the load balanced by the d'Alembert forces -m_n a_k of its nodes (m_n: rhoA times the length
/// the node stands for). Gravity along the axis is cancelled by its own relief. One node of a
/// support is then held along the axis: the balanced load leaves it no reaction, and it pins the
/// rigid translation, which has no rotation or chord strain.
void relieve_free_translations(ModelDef& d, const std::string& free,
                               const std::vector<std::vector<double>>& trib) {
  if (free.empty()) return;
  std::vector<std::vector<double>> mass;
  double total = 0.0;
  for (std::size_t r = 0; r < d.rods.size(); ++r) {
    const double rho_a = section_constants(d.rods[r], d.materials).rhoA;
    mass.emplace_back();
    for (double l : trib[r]) {
      mass.back().push_back(rho_a * l);
      total += rho_a * l;
    }
  }
  std::size_t anchor_rod = 0;
  int anchor_node = 0;
  for (std::size_t r = d.rods.size(); r-- > 0;)
    if (!d.rods[r].supports.empty()) {
      anchor_rod = r;
      const int node = d.rods[r].supports.front().node;
      anchor_node = node == kAllNodes ? 0 : node;
    }
  for (char axis : free) {
    const int k = axis - 'x';
    double force = 0.0;
    for (const LoadDef& l : d.loads) force += l.force[k];
    d.gravity[k] = 0.0;
    if (total > 0.0 && force != 0.0)
      for (std::size_t r = 0; r < mass.size(); ++r)
        for (std::size_t n = 0; n < mass[r].size(); ++n)
          d.loads.push_back({static_cast<int>(r), static_cast<int>(n),
                             -force * mass[r][n] / total * Vector3d::Unit(k), Vector3d::Zero(), {}});
    SupportDef pin;
    pin.node = anchor_node;
    pin.fix = {false, false, false, false, false, false};
    pin.fix[static_cast<std::size_t>(k)] = true;
    d.rods[anchor_rod].supports.push_back(pin);
  }
}

struct Solved {
  bool ok = false;
  LinearEstimate measure;
};

Solved solve(const ModelDef& d) {
  Solved s;
  Model m(d);
  const StepStatus st = m.solve_static(1);
  if (!st.converged) return s;
  for (int r = 0; r < m.rod_count(); ++r) {
    const auto [rotation, strain] = m.linear_measure(r);
    s.measure.rotation = std::max(s.measure.rotation, rotation);
    s.measure.strain = std::max(s.measure.strain, strain);
  }
  s.ok = std::isfinite(s.measure.rotation) && std::isfinite(s.measure.strain);
  return s;
}

std::vector<std::vector<Vector3d>> zero_loads(const ModelDef& part) {
  std::vector<std::vector<Vector3d>> f;
  for (const RodDef& rod : part.rods) f.emplace_back(rod.nodes.size(), Vector3d::Zero());
  return f;
}

}  // namespace

LinearEstimate estimate_linear_response(const ModelDef& part, const ExpectedContact& contact) {
  LinearEstimate e;
  // without supports K0 is singular (a free part's rigid motions); a round-off pivot may hide it
  if (std::none_of(part.rods.begin(), part.rods.end(), [](const RodDef& r) { return !r.supports.empty(); })) {
    e.solved = false;
    return e;
  }
  double total = 0.0;
  const std::vector<std::vector<double>> trib = tributary_lengths(part, total);
  const Vector3d down = part.gravity.squaredNorm() > 0.0 ? Vector3d(part.gravity.normalized()) : Vector3d(0, 0, -1);
  // A: gravity, loads, support translations and the grains' weight per length
  std::vector<std::vector<Vector3d>> f = zero_loads(part);
  for (std::size_t r = 0; r < f.size(); ++r)
    for (std::size_t n = 0; n < f[r].size(); ++n) f[r][n] = contact.weight * trib[r][n] / total * down;
  e.free_translations = free_translations(part);
  const auto relieved = [&](ModelDef d) {
    relieve_free_translations(d, e.free_translations, trib);
    return d;
  };
  const Solved a = solve(relieved(static_case(part, true, f)));
  if (!a.ok) {
    e.solved = false;
    return e;
  }
  e.rotation = a.measure.rotation;
  e.strain = a.measure.strain;
  if (!(contact.impact_force > 0.0)) return e;
  // B_k: the impact force along axis k at the node farthest from every supported node (a
  // cantilever's tip, a span's middle, a screen's centre)
  std::size_t hit_rod = 0, hit_node = 0;
  double farthest = -1.0;
  for (std::size_t r = 0; r < part.rods.size(); ++r)
    for (std::size_t n = 0; n < part.rods[r].nodes.size(); ++n) {
      double nearest = 1e300;
      for (const RodDef& other : part.rods)
        for (const SupportDef& sup : other.supports) {
          const int lo = sup.node == kAllNodes ? 0 : sup.node;
          const int hi = sup.node == kAllNodes ? static_cast<int>(other.nodes.size()) - 1 : sup.node;
          for (int k = lo; k <= hi; ++k)
            nearest = std::min(nearest, (part.rods[r].nodes[n] - other.nodes[static_cast<std::size_t>(k)]).norm());
        }
      if (nearest > farthest) {
        farthest = nearest;
        hit_rod = r;
        hit_node = n;
      }
    }
  LinearEstimate worst;
  for (int k = 0; k < 3; ++k) {
    std::vector<std::vector<Vector3d>> p = zero_loads(part);
    p[hit_rod][hit_node] = contact.impact_force * Vector3d::Unit(k);
    const Solved b = solve(relieved(static_case(part, false, p)));
    if (!b.ok) {  // no linear equilibrium under the impact: far beyond any limit
      worst.rotation = worst.strain = std::numeric_limits<double>::infinity();
      break;
    }
    worst.rotation = std::max(worst.rotation, b.measure.rotation);
    worst.strain = std::max(worst.strain, b.measure.strain);
  }
  e.rotation += worst.rotation;
  e.strain += worst.strain;
  return e;
}

std::vector<std::string> choose_rod_models(ModelDef& def, const ExpectedContact& contact) {
  std::vector<std::string> lines;
  const RodPartition partition = partition_rods(def);
  int parts = 0, linear = 0;
  for (const RodPartition::Part& part : partition.parts) {
    double limit = 1e300;
    for (int r : part.rods) {
      const RodDef& rod = def.rods[static_cast<std::size_t>(r)];
      if (rod.model == RodModel::automatic) limit = std::min(limit, rod.linear_limit);
    }
    if (limit == 1e300) continue;  // no automatic rod
    const LinearEstimate e = estimate_linear_response(part.definition, contact);
    const bool small = e.solved && e.rotation < limit && e.strain < limit;
    for (int r : part.rods) {
      RodDef& rod = def.rods[static_cast<std::size_t>(r)];
      if (rod.model == RodModel::automatic && !small) rod.model = RodModel::exact;
    }
    ++parts;
    linear += small ? 1 : 0;
    if (parts > 10) continue;
    char buf[600];
    const std::string who = "\"" + def.rods[static_cast<std::size_t>(part.rods.front())].name + "\"" +
                            (part.rods.size() > 1 ? " (+" + std::to_string(part.rods.size() - 1) + " welded or touching)" : "");
    if (!e.solved)
      std::snprintf(buf, sizeof buf, "rods.model \"auto\": rod %s exact (no static equilibrium to estimate from: a free rod's rotations are not small)",
                    who.c_str());
    else
      std::snprintf(buf, sizeof buf,
                    "rods.model \"auto\": rod %s %s (linear static estimate: largest rotation %.3g rad, chord strain %.3g %s "
                    "linear_limit %.3g, under gravity, loads%s%s)",
                    who.c_str(), small ? "linear" : "exact", e.rotation, e.strain, small ? "<" : ">=", limit,
                    contact.source.empty() ? "" : (", " + contact.source).c_str(),
                    e.free_translations.empty()
                        ? ""
                        : ("; inertia relief along " + e.free_translations + ", which no support holds").c_str());
    lines.push_back(buf);
  }
  if (parts > 10)
    lines.push_back("rods.model \"auto\": " + std::to_string(parts) + " parts in all, " + std::to_string(linear) +
                    " linear and " + std::to_string(parts - linear) + " exact");
  // how the linear rods are solved (newton.cpp, linear_solver.cpp, solve_space.hpp LinearShortcut)
  int linear_rods = 0;
  for (const RodDef& rod : def.rods) linear_rods += rod.model == RodModel::linear || rod.model == RodModel::automatic;
  if (linear_rods > 0)
    lines.push_back(std::to_string(linear_rods) +
                    " linear rod(s): the Newmark matrix of a component of linear rods only is constant while dt is; "
                    "with reuse_factorization its factorisation (CHOLMOD LDL' of the symmetric part, KLU where "
                    "that fails) is kept across steps, and in dynamics without rod-rod contact or moment loads "
                    "the contact iterations take the linear shortcut (a product with the contact part, no element "
                    "pass); elements of one section, length and orientation share one K0 and M0");
  return lines;
}

}  // namespace giraffe
