// Newton solve of one solve space: assemble -> convergence check -> (factorise) -> solve ->
// update, with modified Newton and the re-solve for changed rod-rod node rules (FORMULATION.md §10).
#include "newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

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
/// The same for a space on the linear shortcut (LinearShortcut), whose iterations cost a sparse
/// product, the contributions and a solve (28k-equation sieve screen: ~1.5 ms) against a
/// tangent pass and an LDL' of ~40 ms.
constexpr int kRefreshIterationsShortcut = 30;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point a0) { return std::chrono::duration<double>(Clock::now() - a0).count(); }

}  // namespace

ConvergenceCheck::ConvergenceCheck(const NewtonDef& nd, const Topology& topo, const RunningReferences& run)
    : nd_(nd), model_size_(topo.model_size), run_(run) {
  const auto [f, m] = topo.roundoff_floors();
  floor_f_ = f;
  floor_m_ = m;
}

bool ConvergenceCheck::measure_residual(const Assembly& a, double rf2, double rm2, NewtonStatus& st) {
  // references (FORMULATION.md §10): force and moment parts, each floored by the other times the model size
  // and by 1e-3 of the largest reference met so far in the run (a decaying motion keeps its scale)
  const double ref_f = std::max({a.ref_force, nd_.reference_force_min, a.ref_moment / model_size_, 1e-3 * run_.force});
  const double ref_m = std::max({a.ref_moment, nd_.reference_moment_min, a.ref_force * model_size_, 1e-3 * run_.moment});
  st.force_residual = std::sqrt(rf2) / ref_f;
  st.moment_residual = std::sqrt(rm2) / ref_m;
  force_roundoff_ = std::sqrt(rf2) <= floor_f_;
  moment_roundoff_ = std::sqrt(rm2) <= floor_m_;
  return std::isfinite(st.force_residual) && std::isfinite(st.moment_residual);
}

bool ConvergenceCheck::passes(const NewtonStatus& st) const {
  // A norm that sits at its round-off floor (EA / load ~ 1e7, FORMULATION.md §10) is accepted through the
  // energy norm |dq . R|, which converges quadratically: |dq_k . R_k| <= tol^2 |dq_1 . R_0|.
  const double energy_rel = have_increment_ ? st.energy_norm / std::max({energy0_, 1e-3 * run_.energy, 1e-300}) : 1.0;
  const double eps = std::numeric_limits<double>::epsilon();
  const double ft = nd_.force_tolerance, mt = nd_.moment_tolerance, it = nd_.increment_tolerance;
  const bool residual_ok = (st.force_residual <= ft || energy_rel <= ft * ft || force_roundoff_) &&
                           (st.moment_residual <= mt || energy_rel <= mt * mt || moment_roundoff_);
  // The increment test compares the last correction with the step increment; when the step
  // increment itself is round-off of the model size (a body at rest, or one whose step is exactly
  // predicted), the ratio is noise / noise: that part passes (the residual test still applies).
  // Only where both residual parts pass on their own (not through the energy norm, which a
  // contact switching within the iteration can fool).
  const bool residual_direct = (st.force_residual <= ft || force_roundoff_) && (st.moment_residual <= mt || moment_roundoff_);
  const double roundoff_length = kRoundoffFactor * eps * model_size_;
  // Where the residual passes directly and the corrections contract (rate rho = d_k / d_{k-1}
  // < 1/2), the error left in the current state is at most rho / (1 - rho) d_k (contraction
  // bound): that estimate, not d_k itself, is compared with the tolerance. It spares the
  // iteration that would only confirm a quadratically converged state.
  const auto settled = [&](double d, double d_prev) {
    if (!residual_direct || !(d_prev > 0.0)) return false;
    const double rho = d / d_prev;
    return rho < 0.5 && rho / (1.0 - rho) * d <= it;
  };
  const bool increment_ok =
      !have_increment_ || (linear_ && residual_direct) ||
      ((st.displacement_increment <= it || settled(st.displacement_increment, previous_u_) ||
        (residual_direct && step_increment_u_ <= roundoff_length)) &&
       (st.rotation_increment <= it || settled(st.rotation_increment, previous_a_) ||
        (residual_direct && step_increment_a_ <= kRoundoffFactor * eps)));
  return residual_ok && increment_ok;
}

void ConvergenceCheck::record_energy(double energy_norm) {
  if (have_increment_) return;
  energy0_ = energy_norm;
  run_.energy = std::max(run_.energy, energy0_);
}

void ConvergenceCheck::record_correction(double ddu2, double dda2, double du2, double da2, NewtonStatus& st) {
  step_increment_u_ = std::sqrt(du2);
  step_increment_a_ = std::sqrt(da2);
  previous_u_ = have_increment_ ? st.displacement_increment : 0.0;
  previous_a_ = have_increment_ ? st.rotation_increment : 0.0;
  st.displacement_increment = std::sqrt(ddu2) / std::max({std::sqrt(du2), 1e-3 * run_.du, 1e-300});
  st.rotation_increment = std::sqrt(dda2) / std::max({std::sqrt(da2), 1e-3 * run_.da, 1e-300});
  have_increment_ = true;
}

RunningReferences ConvergenceCheck::converged(const Assembly& a, double du, double da) {
  run_.force = std::max(run_.force, a.ref_force);
  run_.moment = std::max(run_.moment, a.ref_moment);
  run_.du = std::max(run_.du, du);
  run_.da = std::max(run_.da, da);
  return run_;
}

RunningReferences NewtonSolver::space_references(const SolveSpace& sp) const {
  // the running maxima of the references over the space's rods (they grow as the run goes)
  RunningReferences run;
  for (int r : sp.rods) {
    const RunningReferences& q = state_.references[static_cast<std::size_t>(r)];
    run.force = std::max(run.force, q.force);
    run.moment = std::max(run.moment, q.moment);
    run.du = std::max(run.du, q.du);
    run.da = std::max(run.da, q.da);
    run.energy = std::max(run.energy, q.energy);
  }
  return run;
}

bool NewtonSolver::shortcut_applies(const SolveSpace& sp, const ConvergenceCheck& check, bool modified) const {
  if (!modified || !trial_.dynamic || !check.linear() || !sp.contact_pairs.empty()) return false;
  return std::none_of(sp.loads.begin(), sp.loads.end(), [&](int l) {
    return topo_.def.loads[static_cast<std::size_t>(l)].moment.squaredNorm() > 0.0;  // Xi^T m: not linear
  });
}

bool NewtonSolver::assemble(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration, bool reuse,
                            const VectorXd* shortcut_delta, Assembler::Extra how) const {
  if (shortcut_delta != nullptr && reuse) {
    assembler_.linear_shortcut(sp, a, extra, iteration, *shortcut_delta);
    if (extra_block_key(a.extra_blocks) == sp.factor_key) return true;
  }
  assembler_.assemble(sp, a, extra, iteration, !reuse, reuse ? how : Assembler::Extra::evaluate);
  // a reused factorisation must have the same pattern (same extra blocks)
  if (reuse && extra_block_key(a.extra_blocks) != sp.factor_key) {
    assembler_.assemble(sp, a, extra, iteration, true);
    return false;
  }
  return reuse;
}

void NewtonSolver::right_hand_side(const SolveSpace& sp, const Assembly& a, VectorXd& rhs, double& rf2, double& rm2) const {
  rf2 = rm2 = 0.0;
  for (int en : sp.equation_nodes)
    for (int k = 0; k < 6; ++k) {
      const int f = sp.equation[static_cast<std::size_t>(6 * en + k)];
      if (f < 0) continue;
      rhs[f] = -a.residual[6 * en + k];
      (k < 3 ? rf2 : rm2) += rhs[f] * rhs[f];
    }
}

bool NewtonSolver::factorize(SolveSpace& sp, Assembly& a, double a1, bool linear, bool shortcut, NewtonStatus& st) {
  auto t0 = Clock::now();
  const SparseMatrix& k = assembler_.newton_matrix(sp, a, sp.factor_key);
  st.assembly_seconds += seconds_since(t0);
  t0 = Clock::now();
  // an all-linear space: the LDL' of the symmetric part (linear_solver.hpp)
  sp.factor_valid = sp.lu.factorize(k, linear ? SparseLu::Part::symmetric : SparseLu::Part::whole);
  sp.factor_a1 = a1;
  st.factor_seconds += seconds_since(t0);
  if (sp.factor_valid && shortcut)
    assembler_.linear_shortcut_factorised(sp, sp.lu.factorised(k));
  if (!sp.factor_valid) {
    st.diverged = "singular tangent matrix";
    return false;
  }
  ++st.factorizations;
  return true;
}

bool NewtonSolver::apply_correction(const SolveSpace& sp, const VectorXd& delta, ConvergenceCheck& check, NewtonStatus& st) {
  double du2 = 0.0, da2 = 0.0, ddu2 = 0.0, dda2 = 0.0, rotmax = 0.0;
  VectorXd& dq = trial_.dq;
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
  check.record_correction(ddu2, dda2, du2, da2, st);
  if (!delta.allFinite()) {
    st.diverged = "correction is not finite";
    return false;
  }
  if (rotmax > topo_.def.solver.max_rotation_increment) {
    st.diverged = "rotation increment |Delta alpha| = " + std::to_string(rotmax) + " above the limit";
    return false;
  }
  return true;
}

void NewtonSolver::accept(SolveSpace& sp, const Assembly& a, ConvergenceCheck& check, int since_factor, NewtonStatus& st) {
  st.converged = true;
  if (st.factorizations > 0) {
    sp.reuse_baseline = since_factor;
    sp.reuse_excess = 0;
  } else {
    sp.reuse_excess += std::max(0, st.iterations - sp.reuse_baseline);
  }
  double du2 = 0.0, da2 = 0.0;
  for (int en : sp.equation_nodes) {
    du2 += trial_.dq.segment<3>(6 * en).squaredNorm();
    da2 += trial_.dq.segment<3>(6 * en + 3).squaredNorm();
  }
  const RunningReferences run = check.converged(a, std::sqrt(du2), std::sqrt(da2));
  for (int r : sp.rods) state_.references[static_cast<std::size_t>(r)] = run;
}

NewtonStatus NewtonSolver::solve(SolveSpace& sp, ExternalContribution* extra, Assembly& a, bool modified) {
  const NewtonDef& nd = topo_.def.solver.newton;
  NewtonStatus st;
  VectorXd rhs(sp.free_equations), delta(sp.free_equations);
  ConvergenceCheck check(nd, topo_, space_references(sp));
  check.set_linear(std::all_of(sp.elements.begin(), sp.elements.end(),
                               [&](int e) { return state_.linear_of(topo_, static_cast<std::size_t>(e)) != nullptr; }));
  double energy_prev = 0.0;
  const double a1 = trial_.dynamic ? sp.nm.a1 : 0.0;  // identifies the Newmark / static form of K
  // modified Newton: solve with the last factorisation while it contracts fast; `fresh_needed`
  // asks for a new tangent at the next iteration
  bool fresh_needed = !modified;
  int since_factor = 0;  // solves with the newest factorisation of this Newton solve
  int redos = 0, it_base = 0;  // re-solves for changed node-rule decisions, iteration where the last began
  const bool shortcut = shortcut_applies(sp, check, modified);
  fresh_needed = fresh_needed || sp.reuse_excess >= (shortcut ? kRefreshIterationsShortcut : kRefreshIterations);
  if (shortcut && std::abs(sp.shortcut.a1 - a1) > kSameStepSize * std::abs(a1)) {
    const auto t0 = Clock::now();
    assembler_.form_linear_shortcut(sp, a1);
    st.assembly_seconds += seconds_since(t0);
  }
  double rf2 = 0.0, rm2 = 0.0;
  for (int it = 0;; ++it) {
    const auto t0 = Clock::now();
    const bool may_reuse = !fresh_needed && sp.factor_valid && std::abs(sp.factor_a1 - a1) <= kSameStepSize * std::abs(a1);
    // the shortcut continues from the last iteration's solve (D is that of its factorisation)
    const bool cheap = shortcut && it > 0;
    // a shortcut space keeps E alone (LinearShortcut::extra) from the same evaluation where it
    // reuses the factorisation, else from one of its own
    const Assembler::Extra how = shortcut && !cheap ? Assembler::Extra::evaluate_alone : Assembler::Extra::evaluate;
    const bool reuse = assemble(sp, a, extra, it, may_reuse, cheap ? &delta : nullptr, how);
    if (shortcut && !reuse) assembler_.start_linear_shortcut(sp, extra, it);
    st.assembly_seconds += seconds_since(t0);
    right_hand_side(sp, a, rhs, rf2, rm2);
    if (!check.measure_residual(a, rf2, rm2, st)) {
      st.diverged = "residual is not finite";
      return st;
    }
    bool ok = check.passes(st);
    if (ok && cheap && reuse) {
      // the shortcut's state is accepted on a full assembly (reactions, ledger, references), with
      // E as the shortcut just evaluated it there
      const auto t1 = Clock::now();
      assemble(sp, a, extra, it, true, nullptr, Assembler::Extra::reuse_alone);
      st.assembly_seconds += seconds_since(t1);
      right_hand_side(sp, a, rhs, rf2, rm2);
      ok = check.measure_residual(a, rf2, rm2, st) && check.passes(st);
    }
    if (ok && topo_.def.rod_rod.enabled && redos < kOwnershipRedos && assembler_.recheck_contact_ownership(sp) > 0) {
      ++redos;  // continue from this state with the decisions that hold here
      it_base = it;
      fresh_needed = true;
      continue;
    }
    if (ok) {
      accept(sp, a, check, since_factor, st);
      return st;
    }
    if (it - it_base >= nd.max_iterations) {
      st.diverged = "no convergence in " + std::to_string(nd.max_iterations) + " iterations";
      return st;
    }
    if (!reuse) {
      if (!factorize(sp, a, a1, check.linear(), shortcut, st)) return st;
      since_factor = 0;
    }
    ++since_factor;
    const auto t1 = Clock::now();
    sp.lu.solve(rhs, delta);
    st.factor_seconds += seconds_since(t1);
    ++st.iterations;
    st.energy_norm = std::abs(delta.dot(rhs));
    check.record_energy(st.energy_norm);
    // an old factorisation is kept while the energy norm contracts by kReuseContraction^2 per
    // iteration (linear rate kReuseContraction); otherwise the next iteration forms the tangent
    fresh_needed = !modified || (reuse && check.has_correction() &&
                                 st.energy_norm > kReuseContraction * kReuseContraction * energy_prev);
    energy_prev = st.energy_norm;
    if (!apply_correction(sp, delta, check, st)) return st;
  }
}

}  // namespace giraffe
