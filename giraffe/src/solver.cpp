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

#include <omp.h>

namespace giraffe {

namespace {

/// Modified Newton keeps a factorisation while |dq.R| falls at least this factor squared per
/// iteration, i.e. while the residual contracts linearly at this rate or faster.
constexpr double kReuseContraction = 0.2;

/// A converged solve whose rod-rod node-rule decisions (rod_pair_contact) no longer hold at the
/// solution is continued with the new decisions at most this many times; then it is accepted (the
/// decisions flip back and forth at a node where neighbouring pairs hand a contact over).
constexpr int kOwnershipRedos = 2;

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

/// Predictor::automatic extrapolates while the step is below this many axial transit times over
/// a node spacing (measured: a steel rod at 2 transits saves 0.45 iterations per step, a nylon
/// rod at 3.5 transits costs 2).
constexpr double kExtrapolationTransits = 3.0;

/// Factor c of the round-off floors (see roundoff_floors).
constexpr double kRoundoffFactor = 1e3;

// Absolute round-off floors of the residual norms (they only add acceptance). An element force
// is a difference of
// terms of size EA |x| / L_e, each with a relative error of eps_machine, so a rod at rest or in
// rigid motion leaves |R_u| ~ eps EA (model size / L_min) however exact the state; the moment
// part likewise ~ eps EI (model size / L_min) / L_min, or the round-off forces times L_min.
// c = 1e3 allows for the accumulation of that error over the summands of a node and over the
// nodes in the norm (random round-off grows like sqrt(n): 1e3 covers ~1e6 contributions) and for
// the triad updates, while still lying orders of magnitude below a physical out-of-balance.
// Returns the floors (force [N], moment [N m]).
std::pair<double, double> roundoff_floors(const Model::Impl& m) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double scale_ratio = m.model_size / m.min_element_length;
  const double floor_f = kRoundoffFactor * eps * m.max_axial_stiffness * scale_ratio;
  const double floor_m = std::max(kRoundoffFactor * eps * m.max_bending_stiffness * scale_ratio / m.min_element_length,
                                  floor_f * m.min_element_length);
  return {floor_f, floor_m};
}

}  // namespace

void Model::Impl::set_prescribed(const SolveSpace& sp, double t_old, double t_new) {
  for (int n : sp.equation_nodes) {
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

void Model::Impl::form_rayleigh(const SolveSpace& sp) {
  for (int ei : sp.elements) {
    const std::size_t i = static_cast<std::size_t>(ei);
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
      damping[i] = r.beta * k;
      if (r.alpha != 0.0) damping[i] += r.alpha * el.mass_matrix(m);
    } else {
      const RodElement<3>& el = el3[static_cast<std::size_t>(e.index)];
      RodElement<3>::Vec rr = RodElement<3>::Vec::Zero();
      RodElement<3>::Mat k = RodElement<3>::Mat::Zero();
      el.internal(s, trial3(e), rr, &k);
      damping[i] = r.beta * k;
      if (r.alpha != 0.0) damping[i] += r.alpha * el.mass_matrix(m);
    }
  }
}

void Model::Impl::find_contact_pairs() {
  step_pairs.clear();
  step_pairs_state = step_count;
  step_pairs_time = t;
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
    if (!shared) step_pairs.push_back(p);
  }
}

NewtonStatus Model::Impl::newton(SolveSpace& sp, const ExternalContribution* extra, Assembly& a, bool modified) {
  const NewtonDef& nd = def.solver.newton;
  NewtonStatus st;
  VectorXd rhs(sp.free_equations), delta(sp.free_equations);
  bool have_increment = false;
  double previous_u = 0.0, previous_a = 0.0;  // relative size of the correction before the last one
  double step_increment_u = 0.0, step_increment_a = 0.0;  // norms of the step increment dq [m], [rad]
  double energy0 = 0.0, energy_prev = 0.0;
  const double a1 = dynamic ? sp.nm.a1 : 0.0;  // identifies the Newmark / static form of K
  // the running maxima of the references over the space's rods (they grow as the run goes)
  RunningReferences run;
  for (int r : sp.rods) {
    const RunningReferences& q = rod_references[static_cast<std::size_t>(r)];
    run.force = std::max(run.force, q.force);
    run.moment = std::max(run.moment, q.moment);
    run.du = std::max(run.du, q.du);
    run.da = std::max(run.da, q.da);
    run.energy = std::max(run.energy, q.energy);
  }
  // modified Newton (NewtonDef::reuse_factorization): solve with the last factorisation while it
  // contracts fast; `fresh_needed` asks for a new tangent at the next iteration
  bool fresh_needed = !modified || sp.reuse_excess >= kRefreshIterations;
  int since_factor = 0;  // solves with the newest factorisation of this Newton solve
  std::vector<std::pair<int, int>> key;
  using clock = std::chrono::steady_clock;
  const auto seconds = [](clock::time_point a0) { return std::chrono::duration<double>(clock::now() - a0).count(); };
  int redos = 0, it_base = 0;  // re-solves for changed node-rule decisions, iteration where the last began
  for (int it = 0;; ++it) {
    auto t0 = clock::now();
    bool reuse = !fresh_needed && sp.factor_valid && std::abs(sp.factor_a1 - a1) <= kSameStepSize * std::abs(a1);
    assemble(sp, a, extra, it, !reuse);
    if (reuse) {
      // the factorised matrix must have the same pattern (same extra blocks)
      key.clear();
      for (const ExtraBlock& b : a.extra_blocks) key.emplace_back(b.row, b.col);
      std::sort(key.begin(), key.end());
      key.erase(std::unique(key.begin(), key.end()), key.end());
      if (key != sp.factor_key) {
        reuse = false;
        assemble(sp, a, extra, it, true);
      }
    }
    st.assembly_seconds += seconds(t0);
    double rf = 0.0, rm = 0.0;
    for (int en : sp.equation_nodes)
      for (int k = 0; k < 6; ++k) {
        const int f = sp.equation[static_cast<std::size_t>(6 * en + k)];
        if (f < 0) continue;
        rhs[f] = -a.residual[6 * en + k];
        (k < 3 ? rf : rm) += rhs[f] * rhs[f];
      }
    // references (§10): force and moment parts, each floored by the other times the model size
    // and by 1e-3 of the largest reference met so far in the run (a decaying motion keeps its scale)
    const double ref_f = std::max({a.ref_force, nd.reference_force_min, a.ref_moment / model_size, 1e-3 * run.force});
    const double ref_m = std::max({a.ref_moment, nd.reference_moment_min, a.ref_force * model_size, 1e-3 * run.moment});
    st.force_residual = std::sqrt(rf) / ref_f;
    st.moment_residual = std::sqrt(rm) / ref_m;
    if (!std::isfinite(st.force_residual) || !std::isfinite(st.moment_residual)) {
      st.diverged = "residual is not finite";
      return st;
    }
    // A norm that sits at its round-off floor (EA / load ~ 1e7, note §10) is accepted through the
    // energy norm |dq . R|, which converges quadratically: |dq_k . R_k| <= tol^2 |dq_1 . R_0|.
    const double energy_rel = have_increment ? st.energy_norm / std::max({energy0, 1e-3 * run.energy, 1e-300}) : 1.0;
    const double eps = std::numeric_limits<double>::epsilon();
    const auto [floor_f, floor_m] = roundoff_floors(*this);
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
    // Where the residual passes directly and the corrections contract (rate rho = d_k / d_{k-1}
    // < 1/2), the error left in the current state is at most rho / (1 - rho) d_k (contraction
    // bound): that estimate, not d_k itself, is compared with the tolerance. It spares the
    // iteration that would only confirm a quadratically converged state.
    const auto settled = [&](double d, double d_prev) {
      if (!residual_direct || !(d_prev > 0.0)) return false;
      const double rho = d / d_prev;
      return rho < 0.5 && rho / (1.0 - rho) * d <= nd.increment_tolerance;
    };
    const bool increment_ok =
        !have_increment ||
        ((st.displacement_increment <= nd.increment_tolerance || settled(st.displacement_increment, previous_u) ||
          (residual_direct && step_increment_u <= roundoff_length)) &&
         (st.rotation_increment <= nd.increment_tolerance || settled(st.rotation_increment, previous_a) ||
          (residual_direct && step_increment_a <= kRoundoffFactor * eps)));
    if (residual_ok && increment_ok && def.rod_rod.enabled && redos < kOwnershipRedos &&
        recheck_contact_ownership(sp) > 0) {
      ++redos;  // continue from this state with the decisions that hold here
      it_base = it;
      fresh_needed = true;
      continue;
    }
    if (residual_ok && increment_ok) {
      st.converged = true;
      if (st.factorizations > 0) {
        sp.reuse_baseline = since_factor;
        sp.reuse_excess = 0;
      } else {
        sp.reuse_excess += std::max(0, st.iterations - sp.reuse_baseline);
      }
      run.force = std::max(run.force, a.ref_force);
      run.moment = std::max(run.moment, a.ref_moment);
      double du2 = 0.0, da2 = 0.0;
      for (int en : sp.equation_nodes) {
        du2 += dq.segment<3>(6 * en).squaredNorm();
        da2 += dq.segment<3>(6 * en + 3).squaredNorm();
      }
      run.du = std::max(run.du, std::sqrt(du2));
      run.da = std::max(run.da, std::sqrt(da2));
      for (int r : sp.rods) rod_references[static_cast<std::size_t>(r)] = run;
      return st;
    }
    if (it - it_base >= nd.max_iterations) {
      st.diverged = "no convergence in " + std::to_string(nd.max_iterations) + " iterations";
      return st;
    }
    if (!reuse) {
      t0 = clock::now();
      const SparseMatrix& k = newton_matrix(sp, a, sp.factor_key);
      st.assembly_seconds += seconds(t0);
      t0 = clock::now();
      sp.factor_valid = sp.lu.factorize(k);
      sp.factor_a1 = a1;
      st.factor_seconds += seconds(t0);
      if (!sp.factor_valid) {
        st.diverged = "singular tangent matrix";
        return st;
      }
      ++st.factorizations;
      since_factor = 0;
    }
    ++since_factor;
    t0 = clock::now();
    sp.lu.solve(rhs, delta);
    st.factor_seconds += seconds(t0);
    ++st.iterations;
    double du2 = 0.0, da2 = 0.0, ddu2 = 0.0, dda2 = 0.0, rotmax = 0.0;
    st.energy_norm = std::abs(delta.dot(rhs));
    if (!have_increment) {
      energy0 = st.energy_norm;
      run.energy = std::max(run.energy, energy0);
    }
    // an old factorisation is kept while the energy norm contracts by kReuseContraction^2 per
    // iteration (linear rate kReuseContraction); otherwise the next iteration forms the tangent
    fresh_needed = !modified ||
                   (reuse && have_increment && st.energy_norm > kReuseContraction * kReuseContraction * energy_prev);
    energy_prev = st.energy_norm;
    for (int en : sp.equation_nodes)
      for (int k = 0; k < 6; ++k) {
        const Eigen::Index e = 6 * en + k;
        const int f = sp.equation[static_cast<std::size_t>(e)];
        if (f >= 0) dq[e] += delta[f];
        const double d = f >= 0 ? delta[f] : 0.0, q = dq[e];
        if (k < 3) {
          ddu2 += d * d;
          du2 += q * q;
        } else {
          dda2 += d * d;
          da2 += q * q;
        }
      }
    for (int n : sp.equation_nodes) rotmax = std::max(rotmax, dq.segment<3>(6 * n + 3).norm());
    step_increment_u = std::sqrt(du2);
    step_increment_a = std::sqrt(da2);
    previous_u = have_increment ? st.displacement_increment : 0.0;
    previous_a = have_increment ? st.rotation_increment : 0.0;
    st.displacement_increment = std::sqrt(ddu2) / std::max({std::sqrt(du2), 1e-3 * run.du, 1e-300});
    st.rotation_increment = std::sqrt(dda2) / std::max({std::sqrt(da2), 1e-3 * run.da, 1e-300});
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

void Model::Impl::compute_reactions(const SolveSpace& sp, const Assembly& a) {
  for (int si : sp.supports) {
    const std::size_t s = static_cast<std::size_t>(si);
    const SupportEntry& sup = supports[s];
    const Vector3d ru = a.residual.segment<3>(eq(sup.node, 0));
    // physical moment Xi^{-T} r_alpha (note §9)
    const Vector3d rm = xi_inverse(dalpha(sup.node)).transpose() * a.residual.segment<3>(eq(sup.node, 3));
    for (int k = 0; k < 6; ++k)
      reactions[s].values[k] = sup.fix[static_cast<std::size_t>(k)] ? (k < 3 ? ru[k] : rm[k - 3]) : 0.0;
  }
}

void Model::Impl::commit(SolveSpace& sp, const Assembly& a, double h) {
  Energies& energy = sp.energy_delta;  // merged into the model by merge_space
  // energies (trapezoidal in time; rotations through the rotation vector of each increment)
  for (int n : sp.equation_nodes) {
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
    for (int k = 0; k < 6; ++k)
      last_reaction_force[e + k] = equation[static_cast<std::size_t>(e + k)] < 0 ? a.residual[e + k] : 0.0;
    last_damping_force.segment<6>(e) = a.damping_force.segment<6>(e);
    last_load.segment<6>(e) = a.load.segment<6>(e);
    last_extra_force.segment<6>(e) = a.extra_force.segment<6>(e);
  }
  for (int ei : sp.elements) {
    const std::size_t i = static_cast<std::size_t>(ei);
    energy.dissipated += 0.5 * (element_contact_power[i] + a.element_contact_power[i]) * h;
    element_contact_power[i] = a.element_contact_power[i];
    element_contact[i] = a.element_contact_energy[i];
    element_strain[i] = a.element_energy[i];
  }
  for (int n : sp.nodes) {
    const std::size_t i = static_cast<std::size_t>(n);
    energy.external_contribution_dissipated += 0.5 * (node_extra_power[i] + a.node_extra_power[i]) * h;
    node_extra_power[i] = a.node_extra_power[i];
    node_extra_energy[i] = a.node_extra_energy[i];
  }

  for (int ei : sp.elements) {
    const ElementRef& e = elements[static_cast<std::size_t>(ei)];
    if (e.order == 2)
      el2[static_cast<std::size_t>(e.index)].commit(trial2(e));
    else
      el3[static_cast<std::size_t>(e.index)].commit(trial3(e));
  }
  for (int g : sp.nodes) {
    const std::size_t i = static_cast<std::size_t>(g);
    const Vector3d d_u = du(g), d_a = dalpha(g);
    const Matrix3d q = rotation_matrix(d_a);
    x[i] += d_u;
    triad[i] = retract(triad[i], d_a);
    if (!dynamic) continue;
    // note §8: translations, then rotations transported by Q(Delta alpha)
    const Vector3d v_new = sp.nm.a4 * d_u + v_pred[i];
    const Vector3d ah_new = sp.nm.a1 * d_u - sp.nm.a2 * v[i] - sp.nm.a3 * acc_hat[i];
    acc[i] = sp.nm.c1 * sp.nm.a1 * d_u + a_pred[i];
    v[i] = v_new;
    acc_hat[i] = ah_new;
    const Vector3d wt = sp.nm.a4 * d_a + w_pred[i];
    const Vector3d wh = sp.nm.a1 * d_a - sp.nm.a2 * w[i] - sp.nm.a3 * wdot_hat[i];
    const Vector3d wa = sp.nm.c1 * sp.nm.a1 * d_a + wdot_pred[i];
    w[i] = q * wt;
    wdot_hat[i] = q * wh;
    wdot[i] = q * wa;
  }
  sp.active_pairs.clear();
  if (a.contacts > 0) sp.active_pairs = sp.contact_pairs;
  for (int en : sp.equation_nodes) dq.segment<6>(6 * en).setZero();
  for (int ei : sp.elements) element_kinetic[static_cast<std::size_t>(ei)] = element_kinetic_energy(elements[static_cast<std::size_t>(ei)]);
}

void Model::Impl::merge_space(SolveSpace& sp) {
  energy.external_work += sp.energy_delta.external_work;
  energy.dissipated += sp.energy_delta.dissipated;
  energy.external_contribution_work += sp.energy_delta.external_contribution_work;
  energy.external_contribution_dissipated += sp.energy_delta.external_contribution_dissipated;
  sp.energy_delta = Energies{};
  active_pairs.insert(active_pairs.end(), sp.active_pairs.begin(), sp.active_pairs.end());
  sp.active_pairs.clear();
}

namespace {

std::vector<int> all_rods(const Model::Impl& m) {
  std::vector<int> r(m.rod_range.size());
  for (std::size_t k = 0; k < r.size(); ++k) r[k] = static_cast<int>(k);
  return r;
}

// The broad-phase pairs of the step that lie inside the space (all of them for the whole model).
void space_pairs(const Model::Impl& m, SolveSpace& sp) {
  sp.contact_pairs.clear();
  for (const auto& p : m.step_pairs)
    if (sp.whole || sp.solves[static_cast<std::size_t>(m.elements[static_cast<std::size_t>(p[0])].nodes.front())])
      sp.contact_pairs.push_back(p);
  sp.pair_ownership.assign(sp.contact_pairs.size(), -1);  // node rules decided afresh each solve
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

void Model::Impl::initial_acceleration(double h, const ExternalContribution* extra) {
  // Newmark needs the accelerations of the starting state (note §8): M a0 = F_ext(t0) - R(t0),
  // R = internal + Rayleigh C v0 + gyroscopic (w x J w) forces at q = 0, M = M0 on the free
  // DOFs. Assembled as a dynamic residual whose predictors give v = v0, w~ = w0, a = a~ = 0.
  SolveSpace& sp = space_of(all_rods(*this));
  dynamic = true;
  sp.dt = h;
  sp.t_trial = t;
  sp.load_scale = 1.0;
  sp.nm = newmark_coefficients(def.solver.newmark, h);
  dq.setZero();
  v_pred = v;
  w_pred = w;
  a_pred.assign(x.size(), Vector3d::Zero());
  wdot_pred.assign(x.size(), Vector3d::Zero());
  form_rayleigh(sp);
  find_contact_pairs();
  space_pairs(*this, sp);
  Assembly a;
  assemble(sp, a, extra, 0, false);
  SparseMatrix mass = sp.element_pattern.matrix();
  double* values = mass.valuePtr();
  std::fill(values, values + mass.nonZeros(), 0.0);
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const ElementRef& e = elements[i];
    const SectionInertia& in = inertia[static_cast<std::size_t>(e.rod)];
    const Eigen::MatrixXd me = e.order == 2 ? Eigen::MatrixXd(el2[static_cast<std::size_t>(e.index)].mass_matrix(in))
                                            : Eigen::MatrixXd(el3[static_cast<std::size_t>(e.index)].mass_matrix(in));
    const int* slots = sp.element_slots.data() + sp.element_slot_offset[i];
    for (Eigen::Index j = 0; j < me.cols(); ++j)
      for (Eigen::Index r = 0; r < me.rows(); ++r) {
        const int s = slots[j * me.rows() + r];
        if (s >= 0) values[s] += me(r, j);
      }
  }
  sp.factor_valid = false;  // lu now holds M
  // the energy bookkeeping starts from the forces of the initial state (trapezoidal rule)
  last_load = a.load;
  last_extra_force = a.extra_force;
  last_damping_force = a.damping_force;
  if (!sp.lu.factorize(mass)) return;  // singular mass (massless DOFs): keep a0 = 0
  VectorXd rhs(free_equations), a0(free_equations);
  // a node whose out-of-balance is round-off (a rod at rest) starts without acceleration: its
  // a0 would be that round-off over a small nodal mass, and the rod would never count as at rest
  const auto [floor_f, floor_m] = roundoff_floors(*this);
  for (int n = 0; n < equation_nodes; ++n) {
    const bool noise = a.residual.segment<3>(6 * n).norm() <= floor_f && a.residual.segment<3>(6 * n + 3).norm() <= floor_m;
    for (int k = 0; k < 6; ++k) {
      const int f = equation[static_cast<std::size_t>(6 * n + k)];
      if (f >= 0) rhs[f] = noise ? 0.0 : -a.residual[6 * n + k];
    }
  }
  sp.lu.solve(rhs, a0);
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

bool Model::Impl::attempt(SolveSpace& sp, double t_old, double t_new, double h, const ExternalContribution* extra,
                          StepStatus& st, bool full_newton) {
  sp.dt = h;
  sp.t_trial = t_new;
  sp.load_scale = dynamic ? 1.0 : t_new;
  for (int en : sp.equation_nodes) dq.segment<6>(6 * en).setZero();
  if (dynamic) {
    const NewmarkCoefficients& nm = sp.nm = newmark_coefficients(def.solver.newmark, h);
    for (int g : sp.nodes) {  // (the predictor arrays are sized by Model::step / solve_static_to)
      const std::size_t i = static_cast<std::size_t>(g);
      v_pred[i] = nm.v_pred(v[i], acc_hat[i]);
      a_pred[i] = nm.acc_pred(v[i], acc_hat[i], acc[i]);
      w_pred[i] = nm.v_pred(w[i], wdot_hat[i]);
      wdot_pred[i] = nm.acc_pred(w[i], wdot_hat[i], wdot[i]);
    }
  }
  form_rayleigh(sp);
  // the whole model searches at each substep's start (Model::step has searched at its own start);
  // a component keeps the pairs that defined it
  if (sp.whole && !(step_pairs_state == step_count && step_pairs_time == t_old)) find_contact_pairs();
  space_pairs(*this, sp);
  const Predictor predictor = def.solver.predictor;
  if (dynamic && (predictor == Predictor::extrapolated || (predictor == Predictor::automatic && h < kExtrapolationTransits * axial_transit_time))) {
    // start Newton from the Taylor prediction u + h v + h^2/2 a (rotations likewise; see
    // Predictor for when it pays)
    for (int g : sp.nodes) {
      const std::size_t i = static_cast<std::size_t>(g);
      const int en = dof_node[i];
      for (int k = 0; k < 3; ++k) {
        if (equation[static_cast<std::size_t>(6 * en + k)] >= 0) dq[6 * en + k] = h * v[i][k] + 0.5 * h * h * acc[i][k];
        if (equation[static_cast<std::size_t>(6 * en + 3 + k)] >= 0) dq[6 * en + 3 + k] = h * w[i][k] + 0.5 * h * h * wdot[i][k];
      }
    }
  }
  set_prescribed(sp, t_old, t_new);
  Assembly& a = sp.work;
  const ReuseFactorization reuse = def.solver.newton.reuse_factorization;
  const bool modified = !full_newton && (reuse == ReuseFactorization::always ||
                                         (reuse == ReuseFactorization::automatic && dynamic));
  st.newton = newton(sp, extra, a, modified);
  st.iterations += st.newton.iterations;
  st.factorizations += st.newton.factorizations;
  st.assembly_seconds += st.newton.assembly_seconds;
  st.factor_seconds += st.newton.factor_seconds;
  if (!st.newton.converged) {
    for (int en : sp.equation_nodes) dq.segment<6>(6 * en).setZero();
    // "auto": a modified solve that fails (an aged tangent far from the solution) is redone at
    // once with full Newton, from the same start, before the step is cut
    if (modified && reuse == ReuseFactorization::automatic && st.newton.factorizations < st.newton.iterations) {
      ++st.full_newton_retries;
      return attempt(sp, t_old, t_new, h, extra, st, true);
    }
    return false;
  }
  compute_reactions(sp, a);
  if (extra != nullptr) extra->converged(trial_state(sp, st.newton.iterations));
  commit(sp, a, dynamic ? h : 0.0);
  return true;
}

namespace {

// Takes space `sp` from time (load factor) t0 to `target` in steps of h0, halving on failure
// down to min_h; the whole model carries the model clock along.
bool advance(Model::Impl& m, SolveSpace& sp, double t0, double target, double h0, double min_h,
             const ExternalContribution* extra, StepStatus& st) {
  double h = h0, tc = t0;
  while (target - tc > 1e-12 * std::max(1.0, std::abs(target))) {
    h = std::min(h, target - tc);
    if (m.attempt(sp, tc, tc + h, h, extra, st)) {
      tc += h;
      ++st.substeps;
      if (sp.whole) {
        m.t = tc;
        ++m.step_count;
      }
      h = std::min(2.0 * h, h0);  // grow back after a cut
      continue;
    }
    ++st.cuts;
    const double failed = h;
    h *= 0.5;
    if (h < min_h) {
      std::ostringstream o;
      o << (m.dynamic ? "dynamic step " : "load increment ") << m.step_count + 1 << " from "
        << (m.dynamic ? "t = " : "load factor ") << tc << " with size " << failed << " failed after " << st.cuts
        << " cut(s), minimum " << min_h;
      if (!sp.whole) {
        o << " in the component of rod(s)";
        for (std::size_t k = 0; k < sp.rods.size() && k < 6; ++k) o << " \"" << m.def.rods[static_cast<std::size_t>(sp.rods[k])].name << "\"";
        if (sp.rods.size() > 6) o << " and " << sp.rods.size() - 6 << " more";
      }
      o << ": " << describe(st.newton);
      st.message = o.str();
      return false;
    }
  }
  return true;
}

}  // namespace

namespace {

void size_predictors(Model::Impl& m) {
  const std::size_t n = m.x.size();
  m.v_pred.resize(n);
  m.a_pred.resize(n);
  m.w_pred.resize(n);
  m.wdot_pred.resize(n);
}

// Sums the counters of one component's solve into the step's status.
void add_status(StepStatus& st, const StepStatus& part) {
  st.substeps += part.substeps;
  st.cuts += part.cuts;
  st.full_newton_retries += part.full_newton_retries;
  st.iterations += part.iterations;
  st.factorizations += part.factorizations;
  st.assembly_seconds += part.assembly_seconds;
  st.factor_seconds += part.factor_seconds;
  st.newton = part.newton;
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
  size_predictors(m);
  const double min_h = m.def.solver.min_dt > 0.0 ? m.def.solver.min_dt : dt / 1024.0;
  StepStatus st;
  const double t0 = m.t, target = m.t + dt;
  m.find_contact_pairs();
  const std::vector<std::vector<int>> parts = m.components();
  m.active_pairs.clear();
  if (parts.size() == 1) {
    SolveSpace& sp = m.space_of(parts.front());
    st.converged = advance(m, sp, t0, target, dt, min_h, extra, st);
    m.merge_space(sp);
    m.sum_energies();
    return st;
  }
  // Independent components. One at rest that nothing touches keeps its state exactly: its
  // residual vanishes at a zero increment.
  std::vector<char> touched;
  if (extra != nullptr) {
    const NewmarkCoefficients c = newmark_coefficients(m.def.solver.newmark, dt);
    TrialState probe_state;
    probe_state.time = target;
    probe_state.dt = dt;
    probe_state.velocity_factor = c.a4;
    probe_state.position = &m.x;
    probe_state.velocity = &m.v;
    probe_state.angular_velocity = &m.w;
    probe_state.contact_radius = &m.radius;
    TouchProbe probe(m.x.size());
    extra->assemble(probe_state, probe);
    touched = std::move(probe.touched);
  }
  std::vector<SolveSpace*> work;
  for (const std::vector<int>& rods : parts) {
    SolveSpace& sp = m.space_of(rods);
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
  // The components share no node, element or pair: they are solved concurrently, each on one
  // thread, and merged in component order, so the result does not depend on the thread count.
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
    add_status(st, part[i]);
    m.merge_space(*work[i]);
    if (!ok[i] && st.message.empty()) st.message = part[i].message;
  }
  m.sum_energies();
  if (!st.message.empty()) return st;
  m.t = target;
  ++m.step_count;
  st.converged = true;
  return st;
}

StepStatus Model::solve_static(int increments, const ExternalContribution* extra) {
  if (increments < 1) throw std::invalid_argument("Model::solve_static: increments must be >= 1");
  const double start = impl_->t, h = (1.0 - start) / increments;
  StepStatus st;
  st.converged = true;
  for (int k = 1; k <= increments && st.converged && h > 0.0; ++k) {
    const StepStatus inc = solve_static_to(k == increments ? 1.0 : start + k * h, extra);
    st.converged = inc.converged;
    st.substeps += inc.substeps;
    st.cuts += inc.cuts;
    st.full_newton_retries += inc.full_newton_retries;
    st.iterations += inc.iterations;
    st.factorizations += inc.factorizations;
    st.assembly_seconds += inc.assembly_seconds;
    st.factor_seconds += inc.factor_seconds;
    st.newton = inc.newton;
    st.message = inc.message;
  }
  return st;
}

StepStatus Model::solve_static_to(double factor, const ExternalContribution* extra) {
  Impl& m = *impl_;
  m.dynamic = false;
  StepStatus st;
  const double h = factor - m.t;
  if (h <= 0.0) {
    st.converged = true;
    return st;
  }
  size_predictors(m);
  m.active_pairs.clear();
  SolveSpace& sp = m.space_of(all_rods(m));
  st.converged = advance(m, sp, m.t, factor, h, h / 1024.0, extra, st);
  m.merge_space(sp);
  m.sum_energies();
  return st;
}

}  // namespace giraffe
