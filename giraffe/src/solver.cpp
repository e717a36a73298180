// Time stepping and load stepping: predict -> Newton(assemble, solve, update) -> accept, with
// cut-back by halving (design note §7, §8, §10).
#include "model_impl.hpp"

#include "giraffe/history.hpp"
#include "giraffe/rod_contact.hpp"
#include "giraffe/rotation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace giraffe {

namespace {

/// Modified Newton keeps a factorisation while |dq.R| falls at least this factor squared per
/// iteration, i.e. while the residual contracts linearly at this rate or faster.
constexpr double kReuseContraction = 0.2;

/// A factorisation is reused for a Newton matrix of the same Newmark step size: a1 = 1 / (beta h^2)
/// equal to this relative tolerance. Not exact equality: a host that lands its steps on
/// t_{n+1} = (n + 1) dt passes step sizes t_{n+1} - t_n that differ in the last bits from step
/// to step, and that round-off must not force a new factorisation (it did in every few steps).
/// A cut-back (h / 2: a1 x 4) still does.
constexpr double kSameStepSize = 1e-9;

/// Across steps an old tangent ages (geometric stiffness, contacts): the iterations per step grow
/// above those of the step right after the last factorisation. A fresh tangent is formed at the
/// start of a step once the extra iterations since the last factorisation add up to this many,
/// i.e. about the cost of one tangent assembly and LU in residual-and-solve iterations (measured
/// on the sieve screen, 30k equations: tangent 30-40 ms + LU 65 ms against 2 ms + 3 ms per
/// iteration, ~20; smaller and chain-like models factorise relatively cheaper, hence 10).
constexpr int kRefreshIterations = 10;

std::string describe(const NewtonStatus& s) {
  std::ostringstream o;
  o << s.diverged << " (iterations " << s.iterations << ", force residual " << s.force_residual
    << ", moment residual " << s.moment_residual << ", displacement increment " << s.displacement_increment
    << ", rotation increment " << s.rotation_increment << ")";
  return o.str();
}

}  // namespace

void Model::Impl::set_prescribed(double t_old, double t_new) {
  for (int n = 0; n < equation_nodes; ++n) {
    for (int k = 0; k < 6; ++k) {
      const int e = 6 * n + k;
      if (equation[static_cast<std::size_t>(e)] >= 0) continue;
      const int s = prescribed_motion[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
      if (s < 0) continue;
      const MotionDef& mo = *supports[static_cast<std::size_t>(s)].motion;
      // u(t) = amplitude h(t); static analysis: u = amplitude * load factor
      const double h_old = dynamic ? evaluate(mo.history, t_old) : t_old;
      const double h_new = dynamic ? evaluate(mo.history, t_new) : t_new;
      dq[e] = mo.amplitude[k] * (h_new - h_old);
    }
  }
}

void Model::Impl::form_rayleigh() {
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const ElementRef& e = elements[i];
    const RayleighDef& r = def.rods[static_cast<std::size_t>(e.rod)].rayleigh;
    if (!dynamic || (r.alpha == 0.0 && r.beta == 0.0)) {
      damping[i].resize(0, 0);
      continue;
    }
    // C = alpha M0 + beta K_t at the committed state (re-formed every step: note §8 pitfall)
    const RodSection& s = *section[static_cast<std::size_t>(e.rod)];
    const SectionInertia& m = inertia[static_cast<std::size_t>(e.rod)];
    if (e.order == 2) {
      const RodElement<2>& el = el2[static_cast<std::size_t>(e.index)];
      RodElement<2>::Vec rr = RodElement<2>::Vec::Zero();
      RodElement<2>::Mat k = RodElement<2>::Mat::Zero();
      el.internal(s, trial2(e), rr, &k);
      damping[i] = r.alpha * el.mass_matrix(m) + r.beta * k;
    } else {
      const RodElement<3>& el = el3[static_cast<std::size_t>(e.index)];
      RodElement<3>::Vec rr = RodElement<3>::Vec::Zero();
      RodElement<3>::Mat k = RodElement<3>::Mat::Zero();
      el.internal(s, trial3(e), rr, &k);
      damping[i] = r.alpha * el.mass_matrix(m) + r.beta * k;
    }
  }
}

void Model::Impl::find_contact_pairs() {
  contact_pairs.clear();
  if (!def.rod_rod.enabled) return;
  std::vector<Vector3d> centers(elements.size());
  std::vector<double> radii(elements.size());
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const ElementRef& e = elements[i];
    const Vector3d c = 0.5 * (x[static_cast<std::size_t>(e.nodes.front())] + x[static_cast<std::size_t>(e.nodes.back())]);
    double r = 0.0;
    for (int n : e.nodes) r = std::max(r, (x[static_cast<std::size_t>(n)] - c).norm());
    // pinball sphere: element extent + contact radius, plus one radius of motion margin per step
    centers[i] = c;
    radii[i] = r + 2.0 * rod_radius[static_cast<std::size_t>(e.rod)];
  }
  for (const auto& p : pinball_pairs(centers, radii)) {
    const ElementRef& a = elements[static_cast<std::size_t>(p[0])];
    const ElementRef& b = elements[static_cast<std::size_t>(p[1])];
    // Remark 2, with neighbours excluded by arc length: elements closer along the rod than twice
    // the contact diameter touch in the straight rod already whenever the elements are shorter
    // than the diameter (a node of one and the next-but-one element are one element length apart)
    if (a.rod == b.rod &&
        (!def.rod_rod.self_contact || std::abs(p[0] - p[1]) <= 1 ||
         std::max(a.arc_start, b.arc_start) - std::min(a.arc_end, b.arc_end) <
             4.0 * rod_radius[static_cast<std::size_t>(a.rod)]))
      continue;
    bool shared = false;  // welded neighbours
    for (int na : a.nodes)
      for (int nb : b.nodes) shared = shared || dof_node[static_cast<std::size_t>(na)] == dof_node[static_cast<std::size_t>(nb)];
    if (!shared) contact_pairs.push_back(p);
  }
}

NewtonStatus Model::Impl::newton(const ExternalContribution* extra, Assembly& a) {
  const NewtonDef& nd = def.solver.newton;
  NewtonStatus st;
  VectorXd rhs(free_equations), delta(free_equations);
  bool have_increment = false;
  double step_increment_u = 0.0, step_increment_a = 0.0;  // norms of the step increment dq [m], [rad]
  double energy0 = 0.0, energy_prev = 0.0;
  const double a1 = dynamic ? nm.a1 : 0.0;  // identifies the Newmark / static form of K
  // modified Newton (NewtonDef::reuse_factorization): solve with the last factorisation while it
  // contracts fast; `fresh_needed` asks for a new tangent at the next iteration
  bool fresh_needed = !nd.reuse_factorization || reuse_excess >= kRefreshIterations;
  int since_factor = 0;  // solves with the newest factorisation of this Newton solve
  std::vector<std::pair<int, int>> key;
  using clock = std::chrono::steady_clock;
  const auto seconds = [](clock::time_point a0) { return std::chrono::duration<double>(clock::now() - a0).count(); };
  for (int it = 0;; ++it) {
    auto t0 = clock::now();
    bool reuse = !fresh_needed && factor_valid && std::abs(factor_a1 - a1) <= kSameStepSize * std::abs(a1);
    assemble(a, extra, it, !reuse);
    if (reuse) {
      // the factorised matrix must have the same pattern (same extra blocks)
      key.clear();
      for (const ExtraBlock& b : a.extra_blocks) key.emplace_back(b.row, b.col);
      std::sort(key.begin(), key.end());
      key.erase(std::unique(key.begin(), key.end()), key.end());
      if (key != factor_key) {
        reuse = false;
        assemble(a, extra, it, true);
      }
    }
    st.assembly_seconds += seconds(t0);
    double rf = 0.0, rm = 0.0;
    for (std::size_t e = 0; e < equation.size(); ++e) {
      const int f = equation[e];
      if (f < 0) continue;
      rhs[f] = -a.residual[static_cast<Eigen::Index>(e)];
      (e % 6 < 3 ? rf : rm) += rhs[f] * rhs[f];
    }
    // references (§10): force and moment parts, each floored by the other times the model size
    // and by 1e-3 of the largest reference met so far in the run (a decaying motion keeps its scale)
    const double ref_f = std::max({a.ref_force, nd.reference_force_min, a.ref_moment / model_size, 1e-3 * run_ref_force});
    const double ref_m = std::max({a.ref_moment, nd.reference_moment_min, a.ref_force * model_size, 1e-3 * run_ref_moment});
    st.force_residual = std::sqrt(rf) / ref_f;
    st.moment_residual = std::sqrt(rm) / ref_m;
    if (!std::isfinite(st.force_residual) || !std::isfinite(st.moment_residual)) {
      st.diverged = "residual is not finite";
      return st;
    }
    // A norm that sits at its round-off floor (EA / load ~ 1e7, note §10) is accepted through the
    // energy norm |dq . R|, which converges quadratically: |dq_k . R_k| <= tol^2 |dq_1 . R_0|.
    const double energy_rel = have_increment ? st.energy_norm / std::max({energy0, 1e-3 * run_energy, 1e-300}) : 1.0;
    // Absolute round-off acceptance (it only adds acceptance). An element force is a difference of
    // terms of size EA |x| / L_e, each with a relative error of eps_machine, so a rod at rest or in
    // rigid motion leaves |R_u| ~ eps EA (model size / L_min) however exact the state; the moment
    // part likewise ~ eps EI (model size / L_min) / L_min, or the round-off forces times L_min.
    // c = 1e3 allows for the accumulation of that error over the summands of a node and over the
    // nodes in the norm (random round-off grows like sqrt(n): 1e3 covers ~1e6 contributions) and for
    // the triad updates, while still lying orders of magnitude below a physical out-of-balance.
    constexpr double kRoundoffFactor = 1e3;
    const double eps = std::numeric_limits<double>::epsilon();
    const double scale_ratio = model_size / min_element_length;
    const double floor_f = kRoundoffFactor * eps * max_axial_stiffness * scale_ratio;
    const double floor_m = std::max(kRoundoffFactor * eps * max_bending_stiffness * scale_ratio / min_element_length,
                                    floor_f * min_element_length);
    const bool force_roundoff = std::sqrt(rf) <= floor_f;
    const bool moment_roundoff = std::sqrt(rm) <= floor_m;
    const bool residual_ok =
        (st.force_residual <= nd.force_tolerance || energy_rel <= nd.force_tolerance * nd.force_tolerance ||
         force_roundoff) &&
        (st.moment_residual <= nd.moment_tolerance || energy_rel <= nd.moment_tolerance * nd.moment_tolerance ||
         moment_roundoff);
    // The increment test compares the last correction with the step increment; when the step
    // increment itself is round-off of the model size (a body at rest, or one whose step is exactly
    // predicted), the ratio is noise / noise: that part passes (the residual test still applies).
    // Only where both residual parts pass on their own (not through the energy norm, which a
    // contact switching within the iteration can fool).
    const bool residual_direct = (st.force_residual <= nd.force_tolerance || force_roundoff) &&
                                 (st.moment_residual <= nd.moment_tolerance || moment_roundoff);
    const double roundoff_length = kRoundoffFactor * eps * model_size;
    const bool increment_ok =
        !have_increment ||
        ((st.displacement_increment <= nd.increment_tolerance || (residual_direct && step_increment_u <= roundoff_length)) &&
         (st.rotation_increment <= nd.increment_tolerance || (residual_direct && step_increment_a <= kRoundoffFactor * eps)));
    if (residual_ok && increment_ok) {
      st.converged = true;
      if (st.factorizations > 0) {
        reuse_baseline = since_factor;
        reuse_excess = 0;
      } else {
        reuse_excess += std::max(0, st.iterations - reuse_baseline);
      }
      run_ref_force = std::max(run_ref_force, a.ref_force);
      run_ref_moment = std::max(run_ref_moment, a.ref_moment);
      double du2 = 0.0, da2 = 0.0;
      for (Eigen::Index e = 0; e < dq.size(); ++e) (e % 6 < 3 ? du2 : da2) += dq[e] * dq[e];
      run_du = std::max(run_du, std::sqrt(du2));
      run_da = std::max(run_da, std::sqrt(da2));
      return st;
    }
    if (it >= nd.max_iterations) {
      st.diverged = "no convergence in " + std::to_string(nd.max_iterations) + " iterations";
      return st;
    }
    if (!reuse) {
      t0 = clock::now();
      const SparseMatrix& k = newton_matrix(a, factor_key);
      st.assembly_seconds += seconds(t0);
      t0 = clock::now();
      factor_valid = lu.factorize(k);
      factor_a1 = a1;
      st.factor_seconds += seconds(t0);
      if (!factor_valid) {
        st.diverged = "singular tangent matrix";
        return st;
      }
      ++st.factorizations;
      since_factor = 0;
    }
    ++since_factor;
    t0 = clock::now();
    lu.solve(rhs, delta);
    st.factor_seconds += seconds(t0);
    ++st.iterations;
    double du2 = 0.0, da2 = 0.0, ddu2 = 0.0, dda2 = 0.0, rotmax = 0.0;
    st.energy_norm = std::abs(delta.dot(rhs));
    if (!have_increment) {
      energy0 = st.energy_norm;
      run_energy = std::max(run_energy, energy0);
    }
    // an old factorisation is kept while the energy norm contracts by kReuseContraction^2 per
    // iteration (linear rate kReuseContraction); otherwise the next iteration forms the tangent
    fresh_needed = !nd.reuse_factorization ||
                   (reuse && have_increment && st.energy_norm > kReuseContraction * kReuseContraction * energy_prev);
    energy_prev = st.energy_norm;
    for (std::size_t e = 0; e < equation.size(); ++e) {
      const int f = equation[e];
      if (f >= 0) dq[static_cast<Eigen::Index>(e)] += delta[f];
      const double d = f >= 0 ? delta[f] : 0.0, q = dq[static_cast<Eigen::Index>(e)];
      if (e % 6 < 3) {
        ddu2 += d * d;
        du2 += q * q;
      } else {
        dda2 += d * d;
        da2 += q * q;
      }
    }
    for (int n = 0; n < equation_nodes; ++n) rotmax = std::max(rotmax, dq.segment<3>(6 * n + 3).norm());
    step_increment_u = std::sqrt(du2);
    step_increment_a = std::sqrt(da2);
    st.displacement_increment = std::sqrt(ddu2) / std::max({std::sqrt(du2), 1e-3 * run_du, 1e-300});
    st.rotation_increment = std::sqrt(dda2) / std::max({std::sqrt(da2), 1e-3 * run_da, 1e-300});
    have_increment = true;
    if (!delta.allFinite()) {
      st.diverged = "correction is not finite";
      return st;
    }
    if (rotmax > def.solver.max_rotation_increment) {
      st.diverged = "rotation increment |Delta alpha| = " + std::to_string(rotmax) + " above the limit";
      return st;
    }
  }
}

void Model::Impl::compute_reactions(const Assembly& a) {
  for (std::size_t s = 0; s < supports.size(); ++s) {
    const SupportEntry& sup = supports[s];
    const Vector3d ru = a.residual.segment<3>(eq(sup.node, 0));
    // physical moment Xi^{-T} r_alpha (note §9)
    const Vector3d rm = xi_inverse(dalpha(sup.node)).transpose() * a.residual.segment<3>(eq(sup.node, 3));
    for (int k = 0; k < 6; ++k)
      reactions[s].values[k] = sup.fix[static_cast<std::size_t>(k)] ? (k < 3 ? ru[k] : rm[k - 3]) : 0.0;
  }
}

void Model::Impl::commit(const Assembly& a, double h) {
  // energies (trapezoidal in time; rotations through the rotation vector of each increment)
  for (int n = 0; n < equation_nodes; ++n) {
    const Eigen::Index e = 6 * n;
    const Vector3d d_u = dq.segment<3>(e);
    const Vector3d d_th = rotation_vector(rotation_matrix(dq.segment<3>(e + 3)));
    energy.external_work += 0.5 * (last_load.segment<3>(e) + a.load.segment<3>(e)).dot(d_u) +
                            0.5 * (last_load.segment<3>(e + 3) + a.load.segment<3>(e + 3)).dot(d_th);
    // Rayleigh: trapezoidal work of C v, exact discrete balance of linear trapezoidal Newmark
    energy.dissipated += 0.5 * (last_damping_force.segment<3>(e) + a.damping_force.segment<3>(e)).dot(d_u) +
                         0.5 * (last_damping_force.segment<3>(e + 3) + a.damping_force.segment<3>(e + 3)).dot(d_th);
    energy.external_contribution_work -= 0.5 * (last_extra_force.segment<3>(e) + a.extra_force.segment<3>(e)).dot(d_u) +
                                         0.5 * (last_extra_force.segment<3>(e + 3) + a.extra_force.segment<3>(e + 3)).dot(d_th);
    for (int k = 0; k < 3; ++k) {
      if (equation[static_cast<std::size_t>(e + k)] >= 0) continue;  // support work of prescribed motions
      const double rn = a.residual[e + k];
      energy.external_work += 0.5 * (last_reaction_force[e + k] + rn) * d_u[k];
    }
  }
  for (std::size_t e = 0; e < equation.size(); ++e)
    last_reaction_force[static_cast<Eigen::Index>(e)] = equation[e] < 0 ? a.residual[static_cast<Eigen::Index>(e)] : 0.0;
  energy.dissipated += 0.5 * (last_contact_power + a.contact_power) * h;
  energy.external_contribution_dissipated += 0.5 * (last_extra_power + a.extra_power) * h;
  last_damping_force = a.damping_force;
  last_contact_power = a.contact_power;
  last_extra_power = a.extra_power;
  last_load = a.load;
  last_extra_force = a.extra_force;
  energy.strain = a.strain_energy;
  energy.contact = a.contact_energy;
  energy.external_contribution_potential = a.extra_energy;

  for (const ElementRef& e : elements) {
    if (e.order == 2)
      el2[static_cast<std::size_t>(e.index)].commit(trial2(e));
    else
      el3[static_cast<std::size_t>(e.index)].commit(trial3(e));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int g = static_cast<int>(i);
    const Vector3d d_u = du(g), d_a = dalpha(g);
    const Matrix3d q = rotation_matrix(d_a);
    x[i] += d_u;
    triad[i] = orthonormalize(q * triad[i]);
    if (!dynamic) continue;
    // note §8: translations, then rotations transported by Q(Delta alpha)
    const Vector3d v_new = nm.a4 * d_u + v_pred[i];
    const Vector3d ah_new = nm.a1 * d_u - nm.a2 * v[i] - nm.a3 * acc_hat[i];
    acc[i] = nm.c1 * nm.a1 * d_u + a_pred[i];
    v[i] = v_new;
    acc_hat[i] = ah_new;
    const Vector3d wt = nm.a4 * d_a + w_pred[i];
    const Vector3d wh = nm.a1 * d_a - nm.a2 * w[i] - nm.a3 * wdot_hat[i];
    const Vector3d wa = nm.c1 * nm.a1 * d_a + wdot_pred[i];
    w[i] = q * wt;
    wdot_hat[i] = q * wh;
    wdot[i] = q * wa;
  }
  active_pairs.clear();
  if (a.contacts > 0) {
    for (const auto& p : contact_pairs) active_pairs.push_back(p);
  }
  t = t_trial;
  dq.setZero();
  energy.kinetic = kinetic_energy();
  ++step_count;
}

void Model::Impl::initial_acceleration(double h, const ExternalContribution* extra) {
  // Newmark needs the accelerations of the starting state (note §8): M a0 = F_ext(t0) - R(t0),
  // R = internal + Rayleigh C v0 + gyroscopic (w x J w) forces at q = 0, M = M0 on the free
  // DOFs. Assembled as a dynamic residual whose predictors give v = v0, w~ = w0, a = a~ = 0.
  dynamic = true;
  dt = h;
  t_trial = t;
  load_scale = 1.0;
  nm = newmark_coefficients(def.solver.newmark, h);
  dq.setZero();
  v_pred = v;
  w_pred = w;
  a_pred.assign(x.size(), Vector3d::Zero());
  wdot_pred.assign(x.size(), Vector3d::Zero());
  form_rayleigh();
  find_contact_pairs();
  Assembly a;
  assemble(a, extra, 0, false);
  SparseMatrix mass = element_pattern.matrix();
  double* values = mass.valuePtr();
  std::fill(values, values + mass.nonZeros(), 0.0);
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const ElementRef& e = elements[i];
    const SectionInertia& in = inertia[static_cast<std::size_t>(e.rod)];
    const Eigen::MatrixXd me = e.order == 2 ? Eigen::MatrixXd(el2[static_cast<std::size_t>(e.index)].mass_matrix(in))
                                            : Eigen::MatrixXd(el3[static_cast<std::size_t>(e.index)].mass_matrix(in));
    const int* slots = element_slots.data() + element_slot_offset[i];
    for (Eigen::Index j = 0; j < me.cols(); ++j)
      for (Eigen::Index r = 0; r < me.rows(); ++r) {
        const int s = slots[j * me.rows() + r];
        if (s >= 0) values[s] += me(r, j);
      }
  }
  factor_valid = false;  // lu now holds M
  // the energy bookkeeping starts from the forces of the initial state (trapezoidal rule)
  last_load = a.load;
  last_extra_force = a.extra_force;
  last_damping_force = a.damping_force;
  if (!lu.factorize(mass)) return;  // singular mass (massless DOFs): keep a0 = 0
  VectorXd rhs(free_equations), a0(free_equations);
  for (std::size_t e = 0; e < equation.size(); ++e)
    if (equation[e] >= 0) rhs[equation[e]] = -a.residual[static_cast<Eigen::Index>(e)];
  lu.solve(rhs, a0);
  // fixed DOFs keep their (zero) acceleration; welded members share their equation node's value
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int k = 0; k < 6; ++k) {
      const int f = equation[static_cast<std::size_t>(eq(static_cast<int>(i), k))];
      if (f < 0) continue;
      (k < 3 ? acc[i][k] : wdot[i][k - 3]) = a0[f];
    }
    acc_hat[i] = acc[i];  // generalized-alpha: pseudo-acceleration starts at acc_0 (Arnold & Bruls 2007)
    wdot_hat[i] = wdot[i];
  }
}

bool Model::Impl::attempt(double t_new, double h, const ExternalContribution* extra, StepStatus& st) {
  dt = h;
  t_trial = t_new;
  load_scale = dynamic ? 1.0 : t_new;
  dq.setZero();
  if (dynamic) {
    nm = newmark_coefficients(def.solver.newmark, h);
    const std::size_t n = x.size();
    v_pred.resize(n);
    a_pred.resize(n);
    w_pred.resize(n);
    wdot_pred.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      v_pred[i] = nm.v_pred(v[i], acc_hat[i]);
      a_pred[i] = nm.acc_pred(v[i], acc_hat[i], acc[i]);
      w_pred[i] = nm.v_pred(w[i], wdot_hat[i]);
      wdot_pred[i] = nm.acc_pred(w[i], wdot_hat[i], wdot[i]);
    }
  }
  form_rayleigh();
  find_contact_pairs();
  set_prescribed(t, t_new);
  Assembly& a = work;
  st.newton = newton(extra, a);
  st.iterations += st.newton.iterations;
  st.factorizations += st.newton.factorizations;
  st.assembly_seconds += st.newton.assembly_seconds;
  st.factor_seconds += st.newton.factor_seconds;
  if (!st.newton.converged) {
    dq.setZero();
    return false;
  }
  compute_reactions(a);
  if (extra != nullptr) {
    TrialBuffers buffers;
    const TrialState s = trial_state(buffers, st.newton.iterations);
    extra->converged(s);
  }
  commit(a, dynamic ? h : 0.0);
  return true;
}

namespace {

StepStatus advance(Model::Impl& m, double target, double h0, double min_h, const ExternalContribution* extra) {
  StepStatus st;
  double h = h0;
  while (target - m.t > 1e-12 * std::max(1.0, std::abs(target))) {
    h = std::min(h, target - m.t);
    if (m.attempt(m.t + h, h, extra, st)) {
      ++st.substeps;
      h = std::min(2.0 * h, h0);  // grow back after a cut
      continue;
    }
    ++st.cuts;
    const double failed = h;
    h *= 0.5;
    if (h < min_h) {
      std::ostringstream o;
      o << (m.dynamic ? "dynamic step " : "load increment ") << m.step_count + 1 << " from "
        << (m.dynamic ? "t = " : "load factor ") << m.t << " with size " << failed
        << " failed after " << st.cuts << " cut(s), minimum " << min_h << ": " << describe(st.newton);
      st.message = o.str();
      return st;
    }
  }
  st.converged = true;
  return st;
}

}  // namespace

StepStatus Model::step(double dt, const ExternalContribution* extra) {
  if (!(dt > 0.0)) throw std::invalid_argument("Model::step: dt must be > 0");
  Impl& m = *impl_;
  if (!m.initial_acceleration_done) {
    m.initial_acceleration(dt, extra);
    m.initial_acceleration_done = true;
  }
  m.dynamic = true;
  const double min_h = m.def.solver.min_dt > 0.0 ? m.def.solver.min_dt : dt / 1024.0;
  return advance(m, m.t + dt, dt, min_h, extra);
}

StepStatus Model::solve_static(int increments, const ExternalContribution* extra) {
  if (increments < 1) throw std::invalid_argument("Model::solve_static: increments must be >= 1");
  Impl& m = *impl_;
  m.dynamic = false;
  const double h = (1.0 - m.t) / increments;
  if (h <= 0.0) {
    StepStatus st;
    st.converged = true;
    return st;
  }
  return advance(m, 1.0, h, h / 1024.0, extra);
}

}  // namespace giraffe
