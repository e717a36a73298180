// Time stepping and load stepping: predict -> Newton (newton.cpp) -> commit per solve space,
// with cut-back by halving (FORMULATION.md §7, §8, §10); independent components of a step are
// solved concurrently.
#include "model_impl.hpp"

#include "history.hpp"
#include "linear_rod.hpp"
#include "newton.hpp"
#include "rotation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <omp.h>

namespace giraffe {

namespace {

std::string describe(const NewtonStatus& s) {
  std::ostringstream o;
  o << s.diverged << " (iterations " << s.iterations << ", force residual " << s.force_residual
    << ", moment residual " << s.moment_residual << ", displacement increment " << s.displacement_increment
    << ", rotation increment " << s.rotation_increment << ")";
  return o.str();
}

// Records which nodes an ExternalContribution acts on (the touch test of a space at rest).
class TouchProbe final : public ContributionSink {
 public:
  explicit TouchProbe(std::size_t nodes) : touched(nodes, 0) {}
  void add_force(int node, const Vector3d&) override { mark(node); }
  void add_moment(int node, const Vector3d&) override { mark(node); }
  void add_stiffness(int row, int col, const Matrix3d&) override {
    mark(row);
    mark(col);
  }
  void add_energy(int, double) override {}
  void add_dissipated_power(int, double) override {}
  std::vector<char> touched;

 private:
  void mark(int node) { touched[static_cast<std::size_t>(node)] = 1; }
};

}  // namespace

void StepStatus::add(const StepStatus& part) {
  substeps += part.substeps;
  cuts += part.cuts;
  full_newton_retries += part.full_newton_retries;
  iterations += part.iterations;
  solved_components += part.solved_components;
  skipped_components += part.skipped_components;
  factorizations += part.factorizations;
  rigid_steps += part.rigid_steps;
  assembly_seconds += part.assembly_seconds;
  factor_seconds += part.factor_seconds;
  newton = part.newton;
  notice += part.notice;
}

void Model::Impl::size_predictors() {
  const std::size_t n = state.x.size();
  trial.v_pred.resize(n);
  trial.a_pred.resize(n);
  trial.w_pred.resize(n);
  trial.wdot_pred.resize(n);
}

bool Model::Impl::space_at_rest(const SolveSpace& s, double horizon) const {
  // contact candidates inside the space do not matter: every rod they join is at rest, so no gap
  // changes and no contact starts
  std::vector<char> in_rod(topo.rod_range.size(), 0);
  for (int r : s.rods) in_rod[static_cast<std::size_t>(r)] = 1;
  return topo.rods_undriven(in_rod, state.t, horizon) && state.motionless(topo, in_rod, 1e-12);
}

void Model::Impl::set_prescribed(const SolveSpace& sp, double t_old, double t_new) {
  for (int n : sp.equation_nodes) {
    for (int k = 0; k < 6; ++k) {
      const int e = 6 * n + k;
      if (topo.equation[static_cast<std::size_t>(e)] >= 0) continue;
      const int s = topo.prescribed_motion[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
      if (s < 0) continue;
      const MotionDef& mo = *topo.supports[static_cast<std::size_t>(s)].motion;
      // u(t) = amplitude h(t); static analysis: u = amplitude * load factor
      const double h_old = trial.dynamic ? evaluate(mo.history, t_old) : t_old;
      const double h_new = trial.dynamic ? evaluate(mo.history, t_new) : t_new;
      trial.dq[e] = mo.amplitude[k] * (h_new - h_old);
    }
  }
}

void Model::Impl::initial_acceleration(double h, ExternalContribution* extra) {
  // Newmark needs the accelerations of the starting state (FORMULATION.md §8): M a0 = F_ext(t0) - R(t0),
  // R = internal + Rayleigh C v0 + gyroscopic (w x J w) forces at q = 0, M = M0 on the free
  // DOFs. Assembled as a dynamic residual whose predictors give v = v0, w~ = w0, a = a~ = 0.
  // Rigid rods have no free DOF: their forces come from their prescribed state (no assembly).
  SolveSpace& sp = spaces.space_of(topo, topo.all_rods());
  trial.dynamic = true;
  if (sp.rigid) {
    rigid_initial_forces(h, extra);
    return;
  }
  sp.dt = h;
  sp.t_trial = state.t;
  sp.load_scale = 1.0;
  sp.nm = newmark_coefficients(topo.def.solver.newmark, h);
  trial.dq.setZero();
  trial.v_pred = state.v;
  trial.w_pred = state.w;
  trial.a_pred.assign(state.x.size(), Vector3d::Zero());
  trial.wdot_pred.assign(state.x.size(), Vector3d::Zero());
  const Assembler assembler(topo, state, trial);
  assembler.form_rayleigh(sp, trial.damping);
  linear_rotations(topo, state, sp.elements, trial);
  spaces.find_contact_pairs(topo, state);
  spaces.assign_pairs(topo, sp);
  Assembly a;
  assembler.assemble(sp, a, extra, 0, false);
  const SparseMatrix& mass = assembler.mass(sp);
  sp.factor_valid = false;  // lu now holds M
  // the energy bookkeeping starts from the forces of the initial state (trapezoidal rule)
  ledger.last_load = a.load;
  ledger.last_extra_force = a.extra_force;
  ledger.last_damping_force = a.damping_force;
  rigid_initial_forces(h, extra);
  if (!sp.lu.factorize(mass)) return;  // singular mass (massless DOFs): keep a0 = 0
  VectorXd rhs(topo.free_equations), a0(topo.free_equations);
  // a node whose out-of-balance is round-off (a rod at rest) starts without acceleration: its
  // a0 would be that round-off over a small nodal mass, and the rod would never count as at rest
  const auto [floor_f, floor_m] = topo.roundoff_floors();
  for (int n = 0; n < topo.equation_nodes; ++n) {
    const bool noise = a.residual.segment<3>(6 * n).norm() <= floor_f && a.residual.segment<3>(6 * n + 3).norm() <= floor_m;
    for (int k = 0; k < 6; ++k) {
      const int f = topo.equation[static_cast<std::size_t>(6 * n + k)];
      if (f >= 0) rhs[f] = noise ? 0.0 : -a.residual[6 * n + k];
    }
  }
  sp.lu.solve(rhs, a0);
  // fixed DOFs keep their (zero) acceleration; welded members share their equation node's value
  for (std::size_t i = 0; i < state.x.size(); ++i) {
    for (int k = 0; k < 6; ++k) {
      const int f = topo.equation[static_cast<std::size_t>(topo.eq(static_cast<int>(i), k))];
      if (f < 0) continue;
      (k < 3 ? state.acc[i][k] : state.wdot[i][k - 3]) = a0[f];
    }
    state.acc_hat[i] = state.acc[i];  // generalized-alpha: pseudo-acceleration starts at acc_0 (Arnold & Bruls 2007)
    state.wdot_hat[i] = state.wdot[i];
  }
}

void Model::Impl::predict(SolveSpace& sp, double h) {
  const NewmarkCoefficients& nm = sp.nm = newmark_coefficients(topo.def.solver.newmark, h);
  for (int g : sp.nodes) {  // (the predictor arrays are sized by size_predictors)
    const std::size_t i = static_cast<std::size_t>(g);
    trial.v_pred[i] = nm.v_pred(state.v[i], state.acc_hat[i]);
    trial.a_pred[i] = nm.acc_pred(state.v[i], state.acc_hat[i], state.acc[i]);
    trial.w_pred[i] = nm.v_pred(state.w[i], state.wdot_hat[i]);
    trial.wdot_pred[i] = nm.acc_pred(state.w[i], state.wdot_hat[i], state.wdot[i]);
  }
}

bool Model::Impl::extrapolate(const SolveSpace& sp, double h) {
  const Predictor predictor = topo.def.solver.predictor;
  if (!(predictor == Predictor::extrapolated ||
        (predictor == Predictor::automatic && automatic_predictor_extrapolates(h, topo.axial_transit_time))))
    return false;
  // start Newton from the Taylor prediction u + h v + h^2/2 a (rotations likewise; see Predictor
  // for when it pays)
  for (int g : sp.nodes) {
    const std::size_t i = static_cast<std::size_t>(g);
    const int en = topo.dof_node[i];
    for (int k = 0; k < 3; ++k) {
      if (topo.equation[static_cast<std::size_t>(6 * en + k)] >= 0)
        trial.dq[6 * en + k] = h * state.v[i][k] + 0.5 * h * h * state.acc[i][k];
      if (topo.equation[static_cast<std::size_t>(6 * en + 3 + k)] >= 0)
        trial.dq[6 * en + 3 + k] = h * state.w[i][k] + 0.5 * h * h * state.wdot[i][k];
    }
  }
  return true;
}

void Model::Impl::translate_with_supports(const SolveSpace& sp) {
  // A shaken screen moves with its frame: started there, the step's rigid part (in K0's null
  // space, exact for an exact rod too) costs no Newton iteration, and the grain-rod forces of
  // the first iteration are those near the solution (shaken sieve sample 2 at t = 10 s: 2.98 ->
  // 2.30 solves per step).
  std::array<double, 3> common{};
  std::array<int, 3> seen{};  // per axis: 0 no prescribed translation, 1 all alike, 2 they differ
  for (int n : sp.equation_nodes)
    for (int k = 0; k < 3; ++k) {
      const int e = 6 * n + k;
      if (topo.equation[static_cast<std::size_t>(e)] >= 0) continue;
      const std::size_t a = static_cast<std::size_t>(k);
      if (seen[a] == 0) {
        common[a] = trial.dq[e];
        seen[a] = 1;
      } else if (trial.dq[e] != common[a]) {
        seen[a] = 2;
      }
    }
  for (std::size_t a = 0; a < 3; ++a)
    if (seen[a] != 1) common[a] = 0.0;
  if (common[0] == 0.0 && common[1] == 0.0 && common[2] == 0.0) return;
  for (int n : sp.equation_nodes)
    for (int k = 0; k < 3; ++k) {
      const int e = 6 * n + k;
      if (topo.equation[static_cast<std::size_t>(e)] >= 0) trial.dq[e] = common[static_cast<std::size_t>(k)];
    }
}

bool Model::Impl::attempt(SolveSpace& sp, double t_old, double t_new, double h, ExternalContribution* extra,
                          StepStatus& st, bool full_newton) {
  sp.dt = h;
  sp.t_trial = t_new;
  sp.load_scale = trial.dynamic ? 1.0 : t_new;
  for (int en : sp.equation_nodes) trial.dq.segment<6>(6 * en).setZero();
  if (trial.dynamic) predict(sp, h);
  NewtonSolver newton(topo, state, trial);
  newton.assembler().form_rayleigh(sp, trial.damping);
  // the whole model searches at each substep's start (Model::step has searched at its own start);
  // a component keeps the pairs that defined it
  if (sp.whole && !(spaces.step_pairs_state == state.step_count && spaces.step_pairs_time == t_old))
    spaces.find_contact_pairs(topo, state);
  spaces.assign_pairs(topo, sp);
  const bool extrapolated = trial.dynamic && extrapolate(sp, h);
  set_prescribed(sp, t_old, t_new);
  if (trial.dynamic && !extrapolated && topo.def.solver.predictor == Predictor::automatic) translate_with_supports(sp);
  linear_rotations(topo, state, sp.elements, trial);
  Assembly& a = sp.work;
  const ReuseFactorization reuse = topo.def.solver.newton.reuse_factorization;
  const bool modified = !full_newton && (reuse == ReuseFactorization::always ||
                                         (reuse == ReuseFactorization::automatic && trial.dynamic));
  st.newton = newton.solve(sp, extra, a, modified);
  st.iterations += st.newton.iterations;
  st.factorizations += st.newton.factorizations;
  st.assembly_seconds += st.newton.assembly_seconds;
  st.factor_seconds += st.newton.factor_seconds;
  if (!st.newton.converged) {
    for (int en : sp.equation_nodes) trial.dq.segment<6>(6 * en).setZero();
    // "auto": a modified solve that fails (an aged tangent far from the solution) is redone at
    // once with full Newton, from the same start, before the step is cut
    if (modified && reuse == ReuseFactorization::automatic && st.newton.factorizations < st.newton.iterations) {
      ++st.full_newton_retries;
      return attempt(sp, t_old, t_new, h, extra, st, true);
    }
    return false;
  }
  compute_reactions(sp, a);
  if (extra != nullptr)
    extra->converged(newton.assembler().trial_state(sp, st.newton.iterations, extra->uses_angular_velocity(), false));
  commit(sp, a, trial.dynamic ? h : 0.0);
  return true;
}

void Model::Impl::compute_reactions(const SolveSpace& sp, const Assembly& a) {
  for (int si : sp.supports) {
    const std::size_t s = static_cast<std::size_t>(si);
    const SupportEntry& sup = topo.supports[s];
    const Vector3d ru = a.residual.segment<3>(topo.eq(sup.node, 0));
    // physical moment Xi^{-T} r_alpha (FORMULATION.md §9)
    const Vector3d rm = xi_inverse(trial.dalpha(topo, sup.node)).transpose() * a.residual.segment<3>(topo.eq(sup.node, 3));
    for (int k = 0; k < 6; ++k)
      state.reactions[s].values[k] = sup.fix[static_cast<std::size_t>(k)] ? (k < 3 ? ru[k] : rm[k - 3]) : 0.0;
  }
}

void Model::Impl::commit(SolveSpace& sp, const Assembly& a, double h) {
  ledger.book(topo, sp, a, trial.dq, h);
  for (int ei : sp.elements) {
    const ElementRef& e = topo.elements[static_cast<std::size_t>(ei)];
    if (state.linear_of(topo, static_cast<std::size_t>(ei)) != nullptr) continue;  // a linear element keeps its reference frames
    state.with_element(e, [&](auto& el) {
      el.commit(element_trial<std::decay_t<decltype(el)>::kNodes>(topo, state, trial, e));
    });
  }
  for (int g : sp.nodes)
    state.commit_node(static_cast<std::size_t>(g), trial.du(topo, g), trial.dalpha(topo, g),
                      topo.reference_triad[static_cast<std::size_t>(g)], trial, sp.nm);
  sp.active_pairs.clear();
  if (a.contacts > 0) sp.active_pairs = sp.contact_pairs;
  for (int en : sp.equation_nodes) trial.dq.segment<6>(6 * en).setZero();
  ledger.update_kinetic(topo, state, sp.elements);
}

void Model::Impl::merge(SolveSpace& sp) {
  ledger.merge(sp);
  state.active_pairs.insert(state.active_pairs.end(), sp.active_pairs.begin(), sp.active_pairs.end());
  sp.active_pairs.clear();
}

namespace {

// Takes space `sp` from time (load factor) t0 to `target` in steps of h0, halving on failure
// down to min_h; the whole model carries the model clock along.
bool advance(Model::Impl& m, SolveSpace& sp, double t0, double target, double h0, double min_h,
             ExternalContribution* extra, StepStatus& st) {
  if (sp.rigid) {  // RodModel::rigid: its prescribed state at the target, one evaluation whatever h0
    m.rigid_step(sp, t0, target, extra, st);
    ++st.substeps;
    if (sp.whole) {
      m.state.t = target;
      ++m.state.step_count;
    }
    return true;
  }
  double h = h0, tc = t0;
  while (target - tc > 1e-12 * std::max(1.0, std::abs(target))) {
    h = std::min(h, target - tc);
    if (m.attempt(sp, tc, tc + h, h, extra, st)) {
      tc += h;
      ++st.substeps;
      if (sp.whole) {
        m.state.t = tc;
        ++m.state.step_count;
      }
      h = std::min(2.0 * h, h0);  // grow back after a cut
      continue;
    }
    ++st.cuts;
    const double failed = h;
    h *= 0.5;
    if (h < min_h) {
      std::ostringstream o;
      o << (m.trial.dynamic ? "dynamic step " : "load increment ") << m.state.step_count + 1 << " from "
        << (m.trial.dynamic ? "t = " : "load factor ") << tc << " with size " << failed << " failed after " << st.cuts
        << " cut(s), minimum " << min_h;
      if (!sp.whole) {
        o << " in the component of rod(s)";
        for (std::size_t k = 0; k < sp.rods.size() && k < 6; ++k)
          o << " \"" << m.topo.def.rods[static_cast<std::size_t>(sp.rods[k])].name << "\"";
        if (sp.rods.size() > 6) o << " and " << sp.rods.size() - 6 << " more";
      }
      o << ": " << describe(st.newton);
      st.message = o.str();
      return false;
    }
  }
  return true;
}

// The nodes an ExternalContribution acts on at the committed state (empty without one).
std::vector<char> touched_nodes(const Model::Impl& m, double dt, double target, ExternalContribution* extra) {
  if (extra == nullptr) return {};
  const NewmarkCoefficients c = newmark_coefficients(m.topo.def.solver.newmark, dt);
  TrialState probe_state;
  probe_state.time = target;
  probe_state.dt = dt;
  probe_state.velocity_factor = c.a4;
  probe_state.position = &m.state.x;
  probe_state.velocity = &m.state.v;
  probe_state.angular_velocity = &m.state.w;
  probe_state.contact_radius = &m.topo.radius;
  TouchProbe probe(m.state.x.size());
  extra->assemble(probe_state, probe);
  return std::move(probe.touched);
}

// Solves the independent components of a step (those at rest that nothing touches skipped).
// They share no node, element or pair: they are solved concurrently, each on one thread, and
// merged in component order, so the result does not depend on the thread count.
StepStatus solve_components(Model::Impl& m, const std::vector<std::vector<int>>& parts, double dt, double min_h,
                            ExternalContribution* extra) {
  StepStatus st;
  const double t0 = m.state.t, target = m.state.t + dt;
  // One at rest that nothing touches keeps its state exactly: its residual vanishes at a zero increment.
  const std::vector<char> touched = touched_nodes(m, dt, target, extra);
  std::vector<SolveSpace*> work;
  for (const std::vector<int>& rods : parts) {
    SolveSpace& sp = m.spaces.space_of(m.topo, rods);
    if (m.space_at_rest(sp, dt)) {
      bool hit = false;
      if (!touched.empty())
        for (int i : sp.nodes) hit = hit || touched[static_cast<std::size_t>(i)] != 0;
      if (!hit) {
        ++st.skipped_components;
        continue;
      }
    }
    work.push_back(&sp);
  }
  const int count = static_cast<int>(work.size());
  std::vector<StepStatus> part(work.size());
  std::vector<char> ok(work.size(), 0);
  const auto solve = [&](int k) {
    const std::size_t i = static_cast<std::size_t>(k);
    ok[i] = advance(m, *work[i], t0, target, dt, min_h, extra, part[i]) ? 1 : 0;
  };
  if (count > 1 && omp_get_max_threads() > 1 && !omp_in_parallel()) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < count; ++k) solve(k);
  } else {
    for (int k = 0; k < count; ++k) solve(k);
  }
  st.solved_components = count;
  for (std::size_t i = 0; i < work.size(); ++i) {
    st.add(part[i]);
    m.merge(*work[i]);
    if (!ok[i] && st.message.empty()) st.message = part[i].message;
  }
  return st;
}

}  // namespace

StepStatus Model::step(double dt, ExternalContribution* extra) {
  if (!(dt > 0.0)) throw std::invalid_argument("Model::step: dt must be > 0");
  Impl& m = *impl_;
  if (!m.state.initial_acceleration_done) {
    m.initial_acceleration(dt, extra);
    m.state.initial_acceleration_done = true;
  }
  m.trial.dynamic = true;
  m.size_predictors();
  const double min_h = m.topo.def.solver.min_dt > 0.0 ? m.topo.def.solver.min_dt : dt / 1024.0;
  const double t0 = m.state.t, target = m.state.t + dt;
  m.spaces.find_contact_pairs(m.topo, m.state);
  const std::vector<std::vector<int>> parts = m.spaces.components_of_step(m.topo);
  m.state.active_pairs.clear();
  if (parts.size() == 1) {
    StepStatus st;
    SolveSpace& sp = m.spaces.space_of(m.topo, parts.front());
    st.converged = advance(m, sp, t0, target, dt, min_h, extra, st);
    m.merge(sp);
    m.ledger.sum();
    st.notice = m.watch_linear_limits();
    return st;
  }
  StepStatus st = solve_components(m, parts, dt, min_h, extra);
  m.ledger.sum();
  if (!st.message.empty()) return st;
  m.state.t = target;
  ++m.state.step_count;
  st.converged = true;
  st.notice = m.watch_linear_limits();
  return st;
}

StepStatus Model::solve_static(int increments, ExternalContribution* extra) {
  if (increments < 1) throw std::invalid_argument("Model::solve_static: increments must be >= 1");
  const double start = impl_->state.t, h = (1.0 - start) / increments;
  StepStatus st;
  st.converged = true;
  for (int k = 1; k <= increments && st.converged && h > 0.0; ++k) {
    const StepStatus inc = solve_static_to(k == increments ? 1.0 : start + k * h, extra);
    st.add(inc);
    st.converged = inc.converged;
    st.message = inc.message;
  }
  return st;
}

StepStatus Model::solve_static_to(double factor, ExternalContribution* extra) {
  Impl& m = *impl_;
  m.trial.dynamic = false;
  StepStatus st;
  const double h = factor - m.state.t;
  if (h <= 0.0) {
    st.converged = true;
    return st;
  }
  m.size_predictors();
  m.state.active_pairs.clear();
  SolveSpace& sp = m.spaces.space_of(m.topo, m.topo.all_rods());
  if (m.topo.rigid.empty() || sp.rigid) {
    st.converged = advance(m, sp, m.state.t, factor, h, h / 1024.0, extra, st);
    m.merge(sp);
  } else {  // rigid and deformable rods: the rigid parts move, then the others are solved
    std::vector<int> deformable;
    for (std::size_t r = 0; r < m.topo.def.rods.size(); ++r)
      if (m.topo.rigid_of_rod[r] < 0) deformable.push_back(static_cast<int>(r));
    for (const RigidRuntime& rt : m.topo.rigid) {
      SolveSpace& rs = m.spaces.space_of(m.topo, rt.part.rods);
      advance(m, rs, m.state.t, factor, h, h, extra, st);
      m.merge(rs);
    }
    SolveSpace& ds = m.spaces.space_of(m.topo, deformable);
    m.spaces.find_contact_pairs(m.topo, m.state);
    st.converged = advance(m, ds, m.state.t, factor, h, h / 1024.0, extra, st);
    m.merge(ds);
    if (st.converged) {
      m.state.t = factor;
      ++m.state.step_count;
    }
  }
  m.ledger.sum();
  st.notice = m.watch_linear_limits();
  return st;
}

std::string Model::Impl::watch_linear_limits() {
  bool switched = false;
  std::string notice = giraffe::watch_linear_limits(topo, state, switched);
  if (switched) spaces = SpaceCache{};
  return notice;
}

}  // namespace giraffe
