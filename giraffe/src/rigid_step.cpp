// RodModel::rigid (giraffe/rigid_part.hpp): a rigid part's step is its prescribed state, not a
// solve. Its nodes go to x = X + u(t) with v = u'(t), a = u''(t), triads held; the loads,
// gravity and the ExternalContribution are evaluated once there (the grains get their forces
// as from any rod); the support reactions are the resultant its motion needs,
//   [F; M] = sum over its nodes of R_a = M a + alpha M v - (gravity, loads) + contribution
// (M about the supports' centre; no internal force: a rigid body has no strain), split over the
// supports by RigidSplit (least norm); and the energy ledger books the supports' work as what the
// motion needs (the work-energy theorem of a rigid body): Delta T minus the trapezoidal work of
// loads and contribution plus the Rayleigh dissipation, so the part's own balance closes exactly
// (a breakpoint of a piecewise-linear history, where the velocity jumps, included).
#include "model_impl.hpp"

#include "assembler.hpp"
#include "history.hpp"

#include <Eigen/Geometry>

#include <algorithm>

namespace giraffe {

RigidMotion RigidRuntime::motion(double t, bool dynamic) const {
  RigidMotion m;
  for (int k = 0; k < 3; ++k) {
    const MotionDef* d = part.drive[static_cast<std::size_t>(k)];
    if (d == nullptr) continue;
    const double amplitude = d->amplitude[k];
    if (!dynamic) {  // static analysis: u = amplitude * load factor, as Model::Impl::set_prescribed
      m.u[k] = amplitude * t;
      continue;
    }
    const HistoryRates r = evaluate_rates(d->history, t);
    m.u[k] = amplitude * (r.value - evaluate(d->history, 0.0));
    m.v[k] = amplitude * r.rate;
    m.a[k] = amplitude * r.second;
  }
  return m;
}

namespace {

// The rigid parts of a space of rigid rods (ascending).
std::vector<int> parts_of(const Topology& topo, const SolveSpace& sp) {
  std::vector<int> parts;
  for (int r : sp.rods) parts.push_back(topo.rigid_of_rod[static_cast<std::size_t>(r)]);
  std::sort(parts.begin(), parts.end());
  parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
  return parts;
}

}  // namespace

TrialState Model::Impl::rigid_trial(SolveSpace& sp, const std::vector<int>& parts, double t, double h,
                                    std::vector<RigidMotion>& motion) {
  const bool dynamic = trial.dynamic;
  sp.dt = h;
  sp.t_trial = t;
  sp.load_scale = dynamic ? 1.0 : t;
  if (dynamic) sp.nm = newmark_coefficients(topo.def.solver.newmark, h);
  const std::size_t n = state.x.size();
  sp.trial_position.resize(n, Vector3d::Zero());
  sp.trial_velocity.resize(n, Vector3d::Zero());
  sp.trial_omega.resize(n, Vector3d::Zero());
  motion.assign(topo.rigid.size(), RigidMotion{});
  for (int p : parts) {
    const RigidRuntime& rt = topo.rigid[static_cast<std::size_t>(p)];
    const RigidMotion& mo = motion[static_cast<std::size_t>(p)] = rt.motion(t, dynamic);
    for (int i : rt.nodes) {
      const std::size_t k = static_cast<std::size_t>(i);
      sp.trial_position[k] = topo.reference_x[k] + mo.u;
      sp.trial_velocity[k] = mo.v;
      sp.trial_omega[k].setZero();
    }
    for (std::size_t q = 0; q < rt.equation_nodes.size(); ++q) {
      const std::size_t g = static_cast<std::size_t>(rt.representative[q]);
      trial.dq.segment<3>(6 * rt.equation_nodes[q]) = sp.trial_position[g] - state.x[g];
      trial.dq.segment<3>(6 * rt.equation_nodes[q] + 3).setZero();
    }
  }
  TrialState s;
  s.time = t;
  s.dt = dynamic ? h : 0.0;
  s.velocity_factor = dynamic ? sp.nm.a4 : 0.0;
  s.tangent = false;  // a rigid part has no tangent
  s.position = &sp.trial_position;
  s.velocity = &sp.trial_velocity;
  s.angular_velocity = &sp.trial_omega;
  s.contact_radius = &topo.radius;
  s.solving = sp.whole ? nullptr : &sp.solves;
  return s;
}

void Model::Impl::rigid_forces(SolveSpace& sp, const TrialState& s, const std::vector<RigidMotion>& motion,
                               ExternalContribution* extra) {
  Assembly& a = sp.work;
  const Assembler assembler(topo, state, trial);
  assembler.assemble_rigid(sp, a, extra, s);
  // inertia M a and Rayleigh alpha M v of the translation: the consistent loads of rhoA a, alpha rhoA v
  for (int ei : sp.elements) {
    const ElementRef& e = topo.elements[static_cast<std::size_t>(ei)];
    const std::size_t r = static_cast<std::size_t>(e.rod);
    const RigidMotion& mo = motion[static_cast<std::size_t>(topo.rigid_of_rod[r])];
    const double rho_a = topo.inertia[r].rhoA, alpha = trial.dynamic ? topo.def.rods[r].rayleigh.alpha : 0.0;
    state.with_element(e, [&](const auto& el) {
      const auto fi = el.distributed_load(rho_a * mo.a);
      const auto fd = el.distributed_load(alpha * rho_a * mo.v);
      for (Eigen::Index k = 0; k < fi.size(); ++k) {
        const int eq = topo.eq(e.nodes[static_cast<std::size_t>(k / 6)], static_cast<int>(k % 6));
        a.inertial[eq] += fi[k];
        a.damping_force[eq] += fd[k];
        a.residual[eq] += fi[k] + fd[k];
      }
    });
  }
}

void Model::Impl::rigid_initial_forces(double h, ExternalContribution* extra) {
  // the forces of the initial state, for the trapezoidal works of the first step
  std::vector<RigidMotion> motion;
  for (const RigidRuntime& rt : topo.rigid) {
    SolveSpace& sp = spaces.space_of(topo, rt.part.rods);
    const TrialState s = rigid_trial(sp, parts_of(topo, sp), state.t, h, motion);
    rigid_forces(sp, s, motion, extra);
    for (int en : sp.equation_nodes) {
      const Eigen::Index e = 6 * en;
      ledger.last_load.segment<6>(e) = sp.work.load.segment<6>(e);
      ledger.last_extra_force.segment<6>(e) = sp.work.extra_force.segment<6>(e);
      ledger.last_damping_force.segment<6>(e) = sp.work.damping_force.segment<6>(e);
      trial.dq.segment<6>(e).setZero();
    }
  }
}

void Model::Impl::rigid_step(SolveSpace& sp, double t_old, double t_new, ExternalContribution* extra,
                             StepStatus& st) {
  const std::vector<int> parts = parts_of(topo, sp);
  std::vector<RigidMotion> motion;
  const TrialState s = rigid_trial(sp, parts, t_new, t_new - t_old, motion);
  rigid_forces(sp, s, motion, extra);
  const Assembly& a = sp.work;
  // the reactions: the resultant about the supports' centre, split by least norm
  std::vector<Vector6d> split;
  for (int p : parts) {
    const RigidRuntime& rt = topo.rigid[static_cast<std::size_t>(p)];
    const Vector3d c = rt.center + motion[static_cast<std::size_t>(p)].u;
    Vector6d resultant = Vector6d::Zero();
    for (std::size_t q = 0; q < rt.equation_nodes.size(); ++q) {
      const Eigen::Index e = 6 * rt.equation_nodes[q];
      const Vector3d f = a.residual.segment<3>(e);
      resultant.head<3>() += f;
      resultant.tail<3>() += (sp.trial_position[static_cast<std::size_t>(rt.representative[q])] - c).cross(f) +
                             a.residual.segment<3>(e + 3);
    }
    rt.split.split(resultant, split);
    for (std::size_t j = 0; j < rt.supports.size(); ++j) state.reactions[static_cast<std::size_t>(rt.supports[j])].values = split[j];
  }
  if (extra != nullptr) extra->converged(s);
  // commit: the prescribed state, then the ledger with the kinetic energy it changed
  double kinetic_before = 0.0, kinetic_after = 0.0;
  for (int e : sp.elements) kinetic_before += ledger.element_kinetic[static_cast<std::size_t>(e)];
  for (int p : parts) {
    const RigidMotion& mo = motion[static_cast<std::size_t>(p)];
    for (int i : topo.rigid[static_cast<std::size_t>(p)].nodes) {
      const std::size_t k = static_cast<std::size_t>(i);
      state.x[k] = sp.trial_position[k];
      state.v[k] = mo.v;
      state.acc[k] = state.acc_hat[k] = mo.a;
      state.w[k].setZero();
      state.wdot[k].setZero();
      state.wdot_hat[k].setZero();
    }
  }
  ledger.update_kinetic(topo, state, sp.elements);
  for (int e : sp.elements) kinetic_after += ledger.element_kinetic[static_cast<std::size_t>(e)];
  ledger.book_rigid(sp, a, trial.dq, trial.dynamic ? t_new - t_old : 0.0, kinetic_after - kinetic_before);
  for (int en : sp.equation_nodes) trial.dq.segment<6>(6 * en).setZero();
  sp.active_pairs.clear();
  st.rigid_steps += static_cast<int>(parts.size());
}

}  // namespace giraffe
