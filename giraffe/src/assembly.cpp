// Assembly of the global residual R and tangent K of one Newton iteration (assembler.hpp).
//
// K is written straight into the CSC values of a pattern computed once per space
// (SolveSpace::build_pattern): every element entry has a precomputed value slot. Blocks outside
// that pattern (rod-rod contact pairs and coupling stiffness between arbitrary nodes) are
// collected per iteration; the pattern extended by them is cached under the set of such blocks
// (newton_matrix), so the symbolic LU is redone only when that set changes. The element loop
// runs in parallel, one colour at a time.
#include "assembler.hpp"

#include "history.hpp"
#include "line_contact.hpp"
#include "linear_rod.hpp"
#include "rod_contact.hpp"
#include "rotation.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace giraffe {

namespace {

/// Element loops with fewer elements per colour than this stay serial (thread start-up costs
/// more than the work).
constexpr int kParallelMin = 64;

template <int NN>
std::array<int, 6 * NN> element_equations(const Topology& topo, const ElementRef& e) {
  std::array<int, 6 * NN> eqs{};
  for (int a = 0; a < NN; ++a)
    for (int k = 0; k < 6; ++k) eqs[static_cast<std::size_t>(6 * a + k)] = topo.eq(e.nodes[static_cast<std::size_t>(a)], k);
  return eqs;
}

// Adds a 3x3 block d r_{row, ki0..} / d q_{col, kj0..} to K: straight into the element pattern
// when the block is there (values only with a tangent), otherwise as an extra block (always, so
// the extra-block key of the iteration is known even without a tangent).
void add_block(const Topology& topo, const SolveSpace& sp, Assembly& a, int row_node, int ki0, int col_node, int kj0,
               const Matrix3d& k) {
  if (sp.rigid) return;  // a space of rigid parts has no tangent (and no pattern)
  const int rn = topo.dof_node[static_cast<std::size_t>(row_node)], cn = topo.dof_node[static_cast<std::size_t>(col_node)];
  // a node's own block is in the element pattern (every node is a node of an element)
  if (rn != cn && !sp.element_pattern.has_block(rn, cn)) {
    a.extra_blocks.push_back({rn, cn, ki0, kj0, k});
    return;
  }
  if (!a.with_tangent) return;
  double* values = a.k.valuePtr();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int s = sp.element_pattern.slot(rn, ki0 + i, cn, kj0 + j);
      if (s >= 0) values[s] += k(i, j);
    }
}

// Filters by the solve space: what a contribution adds at nodes of other spaces is dropped.
class Sink final : public ContributionSink {
 public:
  Sink(const Topology& topo, const StepTrial& trial, const SolveSpace& s, Assembly& a)
      : topo_(topo), trial_(trial), s_(s), a_(a) {}
  void add_force(int node, const Vector3d& r) override {
    if (!here(node)) return;
    const int e = topo_.eq(node, 0);
    a_.residual.segment<3>(e) += r;
    a_.extra_force.segment<3>(e) += r;
  }
  // Xi^T m on the Rodrigues equations, stiffness d(Xi^T m)/d(Delta alpha) = V(Delta alpha, m)
  // (the moment-load rule of FORMULATION.md §5 with the internal-like sign); the spatial m is kept for
  // the work bookkeeping
  void add_moment(int node, const Vector3d& mo) override {
    if (!here(node)) return;
    const int e = topo_.eq(node, 3);
    const Vector3d da = trial_.dalpha(topo_, node);
    a_.residual.segment<3>(e) += xi_matrix(da).transpose() * mo;
    a_.extra_force.segment<3>(e) += mo;
    add_block(topo_, s_, a_, node, 3, node, 3, v_matrix(da, mo));
  }
  void add_stiffness(int row_node, int col_node, const Matrix3d& k) override {
    if (here(row_node) && here(col_node)) add_block(topo_, s_, a_, row_node, 0, col_node, 0, k);
  }
  void add_energy(int node, double potential) override {
    if (here(node)) a_.node_extra_energy[static_cast<std::size_t>(node)] += potential;
  }
  void add_dissipated_power(int node, double power) override {
    if (here(node)) a_.node_extra_power[static_cast<std::size_t>(node)] += power;
  }

 private:
  bool here(int node) const { return s_.solves[static_cast<std::size_t>(node)] != 0; }
  const Topology& topo_;
  const StepTrial& trial_;
  const SolveSpace& s_;
  Assembly& a_;
};

// Adds an element matrix into its precomputed value slots of `values`.
template <class M>
void scatter(const SolveSpace& sp, std::size_t index, const M& k, double* values) {
  const int* slots = sp.element_slots.data() + sp.element_slot_offset[index];
  const Eigen::Index dofs = k.rows();
  for (Eigen::Index j = 0; j < dofs; ++j)
    for (Eigen::Index i = 0; i < dofs; ++i) {
      const int s = slots[j * dofs + i];
      if (s >= 0) values[s] += k(i, j);
    }
}

// Inertia and Rayleigh damping of one exact element (FORMULATION.md §8) into r (and k), with the parts into
// a.inertial and a.damping_force.
template <int NN>
void element_dynamics(const Assembler& as, const SolveSpace& sp, std::size_t index, const RodElement<NN>& el,
                      const ElementTrial<NN>& t, const std::array<int, 6 * NN>& eqs, Assembly& a,
                      typename RodElement<NN>::Vec& r, typename RodElement<NN>::Mat* kp) {
  using Vec = typename RodElement<NN>::Vec;
  using Mat = typename RodElement<NN>::Mat;
  constexpr int kDofs = 6 * NN;
  const Topology& topo = as.topology();
  const StepTrial& trial = as.trial();
  const ElementRef& e = topo.elements[index];
  ElementRates<NN> rates;
  rates.c_v = sp.nm.a4;
  rates.c_a = sp.nm.c1 * sp.nm.a1;
  for (int n = 0; n < NN; ++n) {
    const std::size_t g = static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(n)]);
    rates.v_pred[n] = trial.v_pred[g];
    rates.a_pred[n] = trial.a_pred[g];
    rates.w_pred[n] = trial.w_pred[g];
    rates.wdot_pred[n] = trial.wdot_pred[g];
  }
  Vec ri = Vec::Zero();
  el.inertia(topo.inertia[static_cast<std::size_t>(e.rod)], t, rates, ri, kp);
  for (int i = 0; i < kDofs; ++i) a.inertial[eqs[static_cast<std::size_t>(i)]] += ri[i];
  r += ri;
  const Eigen::MatrixXd& cd = trial.damping[index];
  if (cd.size() == 0) return;
  const Eigen::Map<const Mat> c(cd.data());
  // Rayleigh force C v_{i+1} with the exact derivative of v_{i+1} = [v; Q(Da) w~] (FORMULATION.md §8);
  // d v / d q is block diagonal: a4 I on translations, D_n = a4 Q - skew(w) Xi on rotations
  Vec vel;
  for (int n = 0; n < NN; ++n) {
    const int g = e.nodes[static_cast<std::size_t>(n)];
    vel.template segment<3>(6 * n) = as.trial_velocity(sp, g);
    vel.template segment<3>(6 * n + 3) = as.trial_angular_velocity(sp, g);
  }
  const Vec fd = c * vel;
  for (int i = 0; i < kDofs; ++i) a.damping_force[eqs[static_cast<std::size_t>(i)]] += fd[i];
  r += fd;
  if (kp == nullptr) return;
  for (int n = 0; n < NN; ++n) {
    const Vector3d da = t.dalpha[n];
    const Matrix3d dn = sp.nm.a4 * rotation_matrix(da) - skew(vel.template segment<3>(6 * n + 3)) * xi_matrix(da);
    kp->template middleCols<3>(6 * n) += sp.nm.a4 * c.template middleCols<3>(6 * n);
    kp->template middleCols<3>(6 * n + 3).noalias() += c.template middleCols<3>(6 * n + 3) * dn;
  }
}

// A linear element (linear_element.hpp): K0 d, and in dynamics M0 [a; omega dot] and the Rayleigh
// force (alpha M0 + beta K0) v with v_{i+1} = a4 Delta q + predictor on all DOFs, a = c_a Delta q +
// predictor; its tangent K0 + c_a M0 + a4 C.
template <int NN>
double linear_element(const Assembler& as, const SolveSpace& sp, std::size_t index, const LinearElement& lin,
                      const std::array<int, 6 * NN>& eqs, Assembly& a, typename RodElement<NN>::Vec& r,
                      typename RodElement<NN>::Mat* kp) {
  using Mat = typename RodElement<NN>::Mat;
  constexpr int kDofs = 6 * NN;
  const Topology& topo = as.topology();
  const StepTrial& trial = as.trial();
  const ElementRef& e = topo.elements[index];
  const LinearKinematics<NN> q = linear_kinematics<NN>(topo, as.state(), trial, trial.dynamic ? &sp.nm : nullptr, e);
  const auto& d = q.d;
  const Eigen::Map<const Mat> k0(lin.k0.data());
  if (!trial.dynamic) {
    r.noalias() += k0 * d;
    if (kp != nullptr) *kp += k0;
    return 0.5 * d.dot(r);
  }
  const RayleighDef& ray = topo.def.rods[static_cast<std::size_t>(e.rod)].rayleigh;
  const double c_a = sp.nm.c1 * sp.nm.a1, c_v = sp.nm.a4;
  typename LinearElement::Forces<NN> f;
  lin.forces<NN>(d, q.acc, q.vel, ray.alpha, ray.beta, f);
  for (int i = 0; i < kDofs; ++i) {
    a.inertial[eqs[static_cast<std::size_t>(i)]] += f.inertial[i];
    a.damping_force[eqs[static_cast<std::size_t>(i)]] += f.damping[i];
  }
  r += f.internal;
  r += f.inertial;
  r += f.damping;
  if (kp != nullptr) {
    const Eigen::Map<const Mat> m0(lin.m0.data());
    *kp += (1.0 + c_v * ray.beta) * k0 + (c_a + c_v * ray.alpha) * m0;
  }
  return 0.5 * d.dot(f.internal);
}

// One element: residual into a.residual (inertia also into `inertial`, Rayleigh into
// a.damping_force), tangent into its precomputed slots of a.k, strain energy into
// a.element_energy. Writes only entries of its own equation nodes, so the elements of one colour
// run concurrently and every sum is formed in the same order whatever the thread count.
template <int NN>
void assemble_element(const Assembler& as, const SolveSpace& sp, std::size_t index, const RodElement<NN>& el,
                      Assembly& a) {
  using Vec = typename RodElement<NN>::Vec;
  using Mat = typename RodElement<NN>::Mat;
  constexpr int kDofs = 6 * NN;
  const Topology& topo = as.topology();
  const ElementRef& e = topo.elements[index];
  const auto eqs = element_equations<NN>(topo, e);
  Vec r = Vec::Zero();
  Mat k;  // zeroed only when a tangent is formed (2.6 kB per quadratic element and pass)
  if (a.with_tangent) k.setZero();
  Mat* kp = a.with_tangent ? &k : nullptr;
  if (const LinearElement* lin = as.state().linear_of(topo, index)) {
    a.element_energy[index] = linear_element<NN>(as, sp, index, *lin, eqs, a, r, kp);
  } else {
    const ElementTrial<NN> t = element_trial<NN>(topo, as.state(), as.trial(), e);
    a.element_energy[index] = el.internal(*topo.section[static_cast<std::size_t>(e.rod)], t, r, kp);
    if (as.trial().dynamic) element_dynamics<NN>(as, sp, index, el, t, eqs, a, r, kp);
  }
  for (int i = 0; i < kDofs; ++i) a.residual[eqs[static_cast<std::size_t>(i)]] += r[i];
  if (kp != nullptr) scatter(sp, index, k, a.k.valuePtr());
}

/// Geometry of a rod-rod contact pair at the trial state: end nodes, their positions, rod tips,
/// far ends of the following elements (where not a tip), sum of the contact radii.
struct PairGeometry {
  std::array<int, 4> nodes{};
  std::array<Vector3d, 4> x;
  SegmentTips tips;
  Vector3d n1 = Vector3d::Zero(), n2 = Vector3d::Zero();
  double radius_sum = 0.0;
  const Vector3d* next1() const { return tips.hi1 ? nullptr : &n1; }
  const Vector3d* next2() const { return tips.hi2 ? nullptr : &n2; }
};

PairGeometry pair_geometry(const Topology& topo, const RodState& state, const StepTrial& trial,
                           const std::array<int, 2>& pair) {
  PairGeometry g;
  const ElementRef& e1 = topo.elements[static_cast<std::size_t>(pair[0])];
  const ElementRef& e2 = topo.elements[static_cast<std::size_t>(pair[1])];
  g.nodes = {e1.nodes.front(), e1.nodes.back(), e2.nodes.front(), e2.nodes.back()};
  const auto at = [&](int node) { return Vector3d(state.x[static_cast<std::size_t>(node)] + trial.du(topo, node)); };
  for (std::size_t k = 0; k < 4; ++k) g.x[k] = at(g.nodes[k]);
  const NodeRange r1 = topo.rod_range[static_cast<std::size_t>(e1.rod)], r2 = topo.rod_range[static_cast<std::size_t>(e2.rod)];
  g.tips = {g.nodes[0] == r1.first, g.nodes[1] == r1.first + r1.count - 1, g.nodes[2] == r2.first,
            g.nodes[3] == r2.first + r2.count - 1};
  // far ends of the following elements of the rods (elements of a rod are consecutive)
  if (!g.tips.hi1) g.n1 = at(topo.elements[static_cast<std::size_t>(pair[0] + 1)].nodes.back());
  if (!g.tips.hi2) g.n2 = at(topo.elements[static_cast<std::size_t>(pair[1] + 1)].nodes.back());
  g.radius_sum = topo.radius[static_cast<std::size_t>(g.nodes[0])] + topo.radius[static_cast<std::size_t>(g.nodes[2])];
  return g;
}

}  // namespace

const SparseMatrix& Assembler::newton_matrix(SolveSpace& sp, Assembly& a, std::vector<std::pair<int, int>>& key) const {
  key = extra_block_key(a.extra_blocks);
  if (key.empty()) return a.k;
  if (key != sp.extended.key) {
    std::vector<std::vector<int>> rows = sp.element_pattern.rows();
    for (const auto& [r, c] : key) rows[static_cast<std::size_t>(c)].push_back(r);
    sp.extended.pattern = BlockPattern(sp.numbering, std::move(rows), sp.free_equations);
    sp.extended.element_to_extended = embed_slots(sp.element_pattern, sp.extended.pattern, sp.numbering);
    sp.extended.key = key;
    ++sp.extended.builds;
  }
  SparseMatrix& k = sp.extended.pattern.matrix();
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  const double* base = a.k.valuePtr();
  for (std::size_t s = 0; s < sp.extended.element_to_extended.size(); ++s) values[sp.extended.element_to_extended[s]] = base[s];
  for (const ExtraBlock& b : a.extra_blocks)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int s = sp.extended.pattern.slot(b.row, b.ki0 + i, b.col, b.kj0 + j);
        if (s >= 0) values[s] += b.k(i, j);
      }
  return k;
}

const SparseMatrix& Assembler::mass(SolveSpace& sp) const {
  SparseMatrix& mass = sp.element_pattern.matrix();
  double* values = mass.valuePtr();
  std::fill(values, values + mass.nonZeros(), 0.0);
  for (int i : sp.elements) {
    const ElementRef& e = topo_.elements[static_cast<std::size_t>(i)];
    if (topo_.rigid_of_rod[static_cast<std::size_t>(e.rod)] >= 0) continue;  // no free equation
    const SectionInertia& in = topo_.inertia[static_cast<std::size_t>(e.rod)];
    state_.with_element(e, [&](const auto& el) { scatter(sp, static_cast<std::size_t>(i), el.mass_matrix(in), values); });
  }
  return mass;
}

void Assembler::form_rayleigh(const SolveSpace& sp, std::vector<Eigen::MatrixXd>& damping) const {
  for (int ei : sp.elements) {
    const std::size_t i = static_cast<std::size_t>(ei);
    const ElementRef& e = topo_.elements[i];
    const RayleighDef& r = topo_.def.rods[static_cast<std::size_t>(e.rod)].rayleigh;
    if (!trial_.dynamic || (r.alpha == 0.0 && r.beta == 0.0) || topo_.rigid_of_rod[static_cast<std::size_t>(e.rod)] >= 0) {
      damping[i].resize(0, 0);
      continue;
    }
    // C = alpha M0 + beta K_t at the committed state (re-formed every step: FORMULATION.md §8 pitfall)
    if (state_.linear_of(topo_, i) != nullptr) {  // alpha M0 + beta K0, applied by linear_element
      damping[i].resize(0, 0);
      continue;
    }
    const RodSection& s = *topo_.section[static_cast<std::size_t>(e.rod)];
    const SectionInertia& m = topo_.inertia[static_cast<std::size_t>(e.rod)];
    state_.with_element(e, [&](const auto& el) {
      using El = std::decay_t<decltype(el)>;
      typename El::Vec rr = El::Vec::Zero();
      typename El::Mat k = El::Mat::Zero();
      el.internal(s, element_trial<El::kNodes>(topo_, state_, trial_, e), rr, &k);
      damping[i] = r.beta * k;
      if (r.alpha != 0.0) damping[i] += r.alpha * el.mass_matrix(m);
    });
  }
}

Vector3d Assembler::trial_velocity(const SolveSpace& sp, int node) const {
  if (!trial_.dynamic) return Vector3d::Zero();
  return sp.nm.a4 * trial_.du(topo_, node) + trial_.v_pred[static_cast<std::size_t>(node)];
}

Vector3d Assembler::trial_angular_velocity(const SolveSpace& sp, int node) const {
  if (!trial_.dynamic) return Vector3d::Zero();
  const Vector3d da = trial_.dalpha(topo_, node);
  return rotation_matrix(da) * (sp.nm.a4 * da + trial_.w_pred[static_cast<std::size_t>(node)]);
}

TrialState Assembler::trial_state(SolveSpace& sp, int iteration, bool angular_velocity, bool tangent) const {
  const std::size_t n = state_.x.size();
  sp.trial_position.resize(n, Vector3d::Zero());
  sp.trial_velocity.resize(n, Vector3d::Zero());
  sp.trial_omega.resize(n, Vector3d::Zero());
  for (int i : sp.nodes) {
    const std::size_t k = static_cast<std::size_t>(i);
    sp.trial_position[k] = state_.x[k] + trial_.du(topo_, i);
    sp.trial_velocity[k] = trial_velocity(sp, i);
    if (angular_velocity) sp.trial_omega[k] = trial_angular_velocity(sp, i);
  }
  TrialState s;
  s.time = sp.t_trial;
  s.dt = trial_.dynamic ? sp.dt : 0.0;
  s.velocity_factor = trial_.dynamic ? sp.nm.a4 : 0.0;
  s.iteration = iteration;
  s.tangent = tangent;
  s.position = &sp.trial_position;
  s.velocity = &sp.trial_velocity;
  s.angular_velocity = angular_velocity ? &sp.trial_omega : nullptr;
  s.contact_radius = &topo_.radius;
  s.solving = sp.whole ? nullptr : &sp.solves;
  return s;
}

int Assembler::recheck_contact_ownership(SolveSpace& sp) const {
  int changed = 0;
  for (std::size_t k = 0; k < sp.contact_pairs.size(); ++k) {
    if (sp.pair_ownership[k] < 0) continue;  // not decided: the point contact was not needed
    const PairGeometry g = pair_geometry(topo_, state_, trial_, sp.contact_pairs[k]);
    if (!(line_weight(g.x).v < 1.0)) continue;
    const SegmentGap s = closest_segment_gap(g.x, g.radius_sum, g.tips, g.next1(), g.next2());
    const signed char now = s.owned ? 1 : 0;
    if (now == sp.pair_ownership[k]) continue;
    if (s.valid && s.gap < 0.0) ++changed;  // only a penetrating pair changes the solution
    sp.pair_ownership[k] = now;
  }
  return changed;
}

void Assembler::clear(const SolveSpace& sp, Assembly& a, bool with_tangent) const {
  const Eigen::Index n = trial_.dq.size();
  if (a.residual.size() != n) {
    for (VectorXd* v : {&a.residual, &a.load, &a.extra_force, &a.damping_force, &a.inertial}) v->setZero(n);
    a.element_energy.assign(topo_.elements.size(), 0.0);
    a.element_contact_energy.assign(topo_.elements.size(), 0.0);
    a.element_contact_power.assign(topo_.elements.size(), 0.0);
    a.node_extra_energy.assign(state_.x.size(), 0.0);
    a.node_extra_power.assign(state_.x.size(), 0.0);
  } else {
    for (int en : sp.equation_nodes)
      for (VectorXd* v : {&a.residual, &a.load, &a.extra_force, &a.damping_force, &a.inertial}) v->segment<6>(6 * en).setZero();
    for (int e : sp.elements) {
      const std::size_t k = static_cast<std::size_t>(e);
      a.element_energy[k] = a.element_contact_energy[k] = a.element_contact_power[k] = 0.0;
    }
    for (int i : sp.nodes) a.node_extra_energy[static_cast<std::size_t>(i)] = a.node_extra_power[static_cast<std::size_t>(i)] = 0.0;
  }
  a.with_tangent = with_tangent;
  if (with_tangent) {
    const SparseMatrix& pattern = sp.element_pattern.matrix();
    if (a.k.nonZeros() != pattern.nonZeros() || a.k.rows() != sp.free_equations) a.k = pattern;
    std::fill(a.k.valuePtr(), a.k.valuePtr() + a.k.nonZeros(), 0.0);
  }
  a.extra_blocks.clear();
  a.contacts = 0;
}

void Assembler::add_elements(const SolveSpace& sp, Assembly& a) const {
  // colours in sequence, the elements of one colour in parallel (disjoint writes)
  const auto element = [&](int e) {
    const std::size_t i = static_cast<std::size_t>(e);
    if (topo_.rigid_of_rod[static_cast<std::size_t>(topo_.elements[i].rod)] >= 0) return;  // rigid: no strain, no unknowns
    state_.with_element(topo_.elements[i], [&](const auto& el) { assemble_element(*this, sp, i, el, a); });
  };
  const bool threads = omp_get_max_threads() > 1 && !omp_in_parallel();
  for (const std::vector<int>& color : sp.element_colors) {
    const int count = static_cast<int>(color.size());
    if (threads && count >= kParallelMin) {
#pragma omp parallel for schedule(static)
      for (int i = 0; i < count; ++i) element(color[static_cast<std::size_t>(i)]);
    } else {  // no region at all: libgomp pays a system call even for a team of one
      for (int e : color) element(e);
    }
  }
}

void Assembler::add_loads(const SolveSpace& sp, Assembly& a) const {
  // nodal loads: dead force, and fixed-axis moment m.dtheta = (Xi^T m).dalpha with stiffness -V(m)
  for (int l : sp.loads) {
    const LoadDef& load = topo_.def.loads[static_cast<std::size_t>(l)];
    const double h = trial_.dynamic ? evaluate(load.history, sp.t_trial) : sp.load_scale;
    const int g = topo_.load_node[static_cast<std::size_t>(l)];
    const Vector3d f = h * load.force, mo = h * load.moment;
    a.residual.segment<3>(topo_.eq(g, 0)) -= f;
    a.load.segment<3>(topo_.eq(g, 0)) += f;
    if (mo.squaredNorm() == 0.0) continue;
    const Vector3d da = trial_.dalpha(topo_, g);
    a.residual.segment<3>(topo_.eq(g, 3)) -= xi_matrix(da).transpose() * mo;
    a.load.segment<3>(topo_.eq(g, 3)) += mo;
    add_block(topo_, sp, a, g, 3, g, 3, -v_matrix(da, mo));
  }
}

void Assembler::add_gravity(SolveSpace& sp, Assembly& a) const {
  // consistent loads of rhoA g on the reference mass points: the same in every assembly of the
  // space, so summed once (times the load factor in statics)
  if (topo_.def.gravity.squaredNorm() == 0.0) return;
  VectorXd& g = sp.gravity_load;
  if (g.size() != trial_.dq.size()) {
    g.setZero(trial_.dq.size());
    for (int i : sp.elements) {
      const ElementRef& e = topo_.elements[static_cast<std::size_t>(i)];
      const Vector3d f = topo_.inertia[static_cast<std::size_t>(e.rod)].rhoA * topo_.def.gravity;
      state_.with_element(e, [&](const auto& el) {
        constexpr int kNodes = std::decay_t<decltype(el)>::kNodes;
        const auto r = el.distributed_load(f);
        const auto eqs = element_equations<kNodes>(topo_, e);
        for (int k = 0; k < 6 * kNodes; ++k) g[eqs[static_cast<std::size_t>(k)]] += r[k];
      });
    }
  }
  const double h = trial_.dynamic ? 1.0 : sp.load_scale;
  for (int en : sp.equation_nodes) {
    a.load.segment<6>(6 * en) += h * g.segment<6>(6 * en);
    a.residual.segment<6>(6 * en) -= h * g.segment<6>(6 * en);
  }
}

void Assembler::add_rod_contact(SolveSpace& sp, Assembly& a) const {
  // rod-rod contact (Sect. 3.2)
  if (!topo_.def.rod_rod.enabled) return;
  const double c_v = trial_.dynamic ? sp.nm.a4 : 0.0;
  const double c_n = trial_.dynamic ? topo_.def.rod_rod.damping : 0.0;
  for (std::size_t k = 0; k < sp.contact_pairs.size(); ++k) {
    const std::array<int, 2>& pair = sp.contact_pairs[k];
    const PairGeometry g = pair_geometry(topo_, state_, trial_, pair);
    const std::array<int, 4>& nd = g.nodes;
    Vector12d xdot;
    for (std::size_t l = 0; l < 4; ++l) xdot.segment<3>(static_cast<Eigen::Index>(3 * l)) = trial_velocity(sp, nd[l]);
    // point contact (Eq. 19-22) blended into a line contact for nearly parallel elements; the
    // node rule of the point contact stays as decided at the first iteration of the solve
    const PairResponse p = rod_pair_contact(g.x, g.radius_sum, g.tips, g.next1(), g.next2(), xdot,
                                            topo_.def.rod_rod.penalty, c_n, c_v, &sp.pair_ownership[k]);
    if (!p.active) continue;
    ++a.contacts;
    a.element_contact_energy[static_cast<std::size_t>(pair[0])] += p.energy;
    a.element_contact_power[static_cast<std::size_t>(pair[0])] += p.power;
    for (std::size_t i = 0; i < 4; ++i) {
      a.residual.segment<3>(topo_.eq(nd[i], 0)) += p.r.segment<3>(static_cast<Eigen::Index>(3 * i));
      for (std::size_t j = 0; j < 4; ++j)
        add_block(topo_, sp, a, nd[i], 0, nd[j], 0,
                  p.k.block<3, 3>(static_cast<Eigen::Index>(3 * i), static_cast<Eigen::Index>(3 * j)));
    }
  }
}

void Assembler::set_references(const SolveSpace& sp, Assembly& a, double internal_force, double internal_moment) const {
  // references for the relative norms (FORMULATION.md §10): largest force-like part over all equations
  a.ref_force = internal_force;
  a.ref_moment = internal_moment;
  for (const VectorXd* part : std::array<const VectorXd*, 3>{&a.inertial, &a.load, &a.extra_force}) {
    double f = 0.0, mo = 0.0;
    for (int en : sp.equation_nodes) {
      f += part->segment<3>(6 * en).squaredNorm();
      mo += part->segment<3>(6 * en + 3).squaredNorm();
    }
    a.ref_force = std::max(a.ref_force, std::sqrt(f));
    a.ref_moment = std::max(a.ref_moment, std::sqrt(mo));
  }
}

void Assembler::assemble_rigid(SolveSpace& sp, Assembly& a, ExternalContribution* extra, const TrialState& s) const {
  clear(sp, a, false);
  add_loads(sp, a);
  add_gravity(sp, a);
  if (extra == nullptr) return;
  Sink sink(topo_, trial_, sp, a);
  extra->assemble(s, sink);
}

void Assembler::assemble(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration,
                         bool with_tangent, Extra how) const {
  clear(sp, a, with_tangent);
  add_elements(sp, a);
  // the internal (and Rayleigh) part of R, for the references
  double internal_force = 0.0, internal_moment = 0.0;
  for (int en : sp.equation_nodes) {
    internal_force += (a.residual.segment<3>(6 * en) - a.inertial.segment<3>(6 * en)).squaredNorm();
    internal_moment += (a.residual.segment<3>(6 * en + 3) - a.inertial.segment<3>(6 * en + 3)).squaredNorm();
  }
  add_loads(sp, a);
  add_gravity(sp, a);
  add_rod_contact(sp, a);
  if (extra != nullptr && how == Extra::evaluate) {
    const TrialState s = trial_state(sp, iteration, extra->uses_angular_velocity(), with_tangent);
    Sink sink(topo_, trial_, sp, a);
    extra->assemble(s, sink);
  } else if (extra != nullptr) {
    if (how == Extra::evaluate_alone) assemble_extra(sp, sp.shortcut.extra, extra, iteration);
    add_extra_alone(sp, sp.shortcut.extra, a);
  }
  set_references(sp, a, std::sqrt(internal_force), std::sqrt(internal_moment));
}

void Assembler::add_extra_alone(const SolveSpace& sp, const Assembly& e, Assembly& a) const {
  for (int en : sp.equation_nodes) {
    a.residual.segment<6>(6 * en) += e.residual.segment<6>(6 * en);
    a.extra_force.segment<6>(6 * en) += e.extra_force.segment<6>(6 * en);
  }
  for (int i : sp.nodes) {
    const std::size_t n = static_cast<std::size_t>(i);
    a.node_extra_energy[n] += e.node_extra_energy[n];
    a.node_extra_power[n] += e.node_extra_power[n];
  }
  a.extra_blocks.insert(a.extra_blocks.end(), e.extra_blocks.begin(), e.extra_blocks.end());
}

}  // namespace giraffe

namespace giraffe {

void Assembler::assemble_extra(SolveSpace& sp, Assembly& e, ExternalContribution* extra, int iteration) const {
  // what a Sink writes, zeroed (clear on first use)
  if (e.residual.size() != trial_.dq.size()) {
    clear(sp, e, false);
  } else {
    for (int en : sp.equation_nodes) {
      e.residual.segment<6>(6 * en).setZero();
      e.extra_force.segment<6>(6 * en).setZero();
    }
    for (int i : sp.nodes) e.node_extra_energy[static_cast<std::size_t>(i)] = e.node_extra_power[static_cast<std::size_t>(i)] = 0.0;
    e.with_tangent = false;
    e.extra_blocks.clear();
  }
  if (extra == nullptr) return;
  const TrialState s = trial_state(sp, iteration, extra->uses_angular_velocity(), false);
  Sink sink(topo_, trial_, sp, e);
  extra->assemble(s, sink);
}

void Assembler::form_linear_shortcut(SolveSpace& sp, double a1) const {
  Assembly elements;
  assemble(sp, elements, nullptr, 0, true);
  sp.shortcut.matrix = elements.k;
  sp.shortcut.a1 = a1;
}

void Assembler::linear_shortcut_factorised(SolveSpace& sp, const SparseMatrix& f) const {
  LinearShortcut& c = sp.shortcut;
  // what is left where F and A agree is the round-off of their (symmetrised) element sums
  const double floor = 1e-13 * c.matrix.coeffs().cwiseAbs().maxCoeff();
  const Eigen::Index nnz = f.nonZeros();
  const bool same_pattern = nnz == c.matrix.nonZeros() && f.cols() == c.matrix.cols() &&
                            std::equal(f.outerIndexPtr(), f.outerIndexPtr() + f.cols() + 1, c.matrix.outerIndexPtr()) &&
                            std::equal(f.innerIndexPtr(), f.innerIndexPtr() + nnz, c.matrix.innerIndexPtr());
  if (!same_pattern) {  // extra blocks outside the element pattern (rod-rod pairs)
    c.d = f - c.matrix;
    c.d.prune([floor](Eigen::Index, Eigen::Index, double v) { return std::abs(v) > floor; });
    return;
  }
  // the grain-rod blocks sit in the element pattern: D is their slots, found by one pass
  std::vector<Eigen::Triplet<double>> entries;
  const double* fv = f.valuePtr();
  const double* av = c.matrix.valuePtr();
  const int* outer = f.outerIndexPtr();
  const int* inner = f.innerIndexPtr();
  for (Eigen::Index j = 0; j < f.cols(); ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const double v = fv[k] - av[k];
      if (std::abs(v) > floor) entries.emplace_back(inner[k], static_cast<int>(j), v);
    }
  c.d.resize(f.rows(), f.cols());
  c.d.setFromTriplets(entries.begin(), entries.end());
}

void Assembler::start_linear_shortcut(SolveSpace& sp, ExternalContribution* extra, int iteration) const {
  assemble_extra(sp, sp.shortcut.extra, extra, iteration);
}

void Assembler::linear_shortcut(SolveSpace& sp, Assembly& a, ExternalContribution* extra, int iteration,
                                const VectorXd& delta) const {
  LinearShortcut& c = sp.shortcut;
  c.extra_before.resize(sp.free_equations);
  for (int en : sp.equation_nodes)
    for (int k = 0; k < 6; ++k) {
      const int f = sp.equation[static_cast<std::size_t>(6 * en + k)];
      if (f >= 0) c.extra_before[f] = c.extra.residual[6 * en + k];
    }
  c.d_delta.noalias() = c.d * delta;
  assemble_extra(sp, c.extra, extra, iteration);
  for (int en : sp.equation_nodes) {
    for (int k = 0; k < 6; ++k) {
      const Eigen::Index e = 6 * en + k;
      const int f = sp.equation[static_cast<std::size_t>(e)];
      if (f >= 0) a.residual[e] = c.extra.residual[e] - c.extra_before[f] - c.d_delta[f];
    }
    a.extra_force.segment<6>(6 * en) = c.extra.extra_force.segment<6>(6 * en);
  }
  for (int i : sp.nodes) {
    const std::size_t n = static_cast<std::size_t>(i);
    a.node_extra_energy[n] = c.extra.node_extra_energy[n];
    a.node_extra_power[n] = c.extra.node_extra_power[n];
  }
  a.extra_blocks = c.extra.extra_blocks;
  a.with_tangent = false;
}

}  // namespace giraffe
