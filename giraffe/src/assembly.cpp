// Assembly of the global residual R and tangent K of one Newton iteration: elements (internal,
// inertia, Rayleigh damping), nodal loads with the moment load stiffness (note §5), gravity,
// rod-rod contact (Sect. 3.2) and the ExternalContribution hook.
#include "model_impl.hpp"

#include "giraffe/history.hpp"
#include "giraffe/rod_contact.hpp"
#include "giraffe/rotation.hpp"

#include <algorithm>

namespace giraffe {

namespace {

// Adds element-level r (all equations) and K (free x free) into the assembly.
template <int N>
void scatter(const Model::Impl& m, const std::array<int, N>& eqs, const Eigen::Matrix<double, N, 1>& r,
             const Eigen::Matrix<double, N, N>* k, VectorXd& residual,
             std::vector<Eigen::Triplet<double, int>>& triplets) {
  for (int i = 0; i < N; ++i) residual[eqs[i]] += r[i];
  if (k == nullptr) return;
  for (int j = 0; j < N; ++j) {
    const int cj = m.equation[static_cast<std::size_t>(eqs[j])];
    if (cj < 0) continue;
    for (int i = 0; i < N; ++i) {
      const int ri = m.equation[static_cast<std::size_t>(eqs[i])];
      if (ri >= 0 && (*k)(i, j) != 0.0) triplets.emplace_back(ri, cj, (*k)(i, j));
    }
  }
}

template <int NN>
std::array<int, 6 * NN> element_equations(const Model::Impl& m, const ElementRef& e) {
  std::array<int, 6 * NN> eqs{};
  for (int a = 0; a < NN; ++a)
    for (int k = 0; k < 6; ++k) eqs[static_cast<std::size_t>(6 * a + k)] = m.eq(e.nodes[static_cast<std::size_t>(a)], k);
  return eqs;
}

class Sink final : public ContributionSink {
 public:
  Sink(const Model::Impl& m, Assembly& a) : m_(m), a_(a) {}
  void add_force(int node, const Vector3d& r) override {
    const int e = m_.eq(node, 0);
    a_.residual.segment<3>(e) += r;
    a_.extra_force.segment<3>(e) += r;
  }
  void add_stiffness(int row_node, int col_node, const Matrix3d& k) override {
    for (int j = 0; j < 3; ++j) {
      const int cj = m_.equation[static_cast<std::size_t>(m_.eq(col_node, j))];
      if (cj < 0) continue;
      for (int i = 0; i < 3; ++i) {
        const int ri = m_.equation[static_cast<std::size_t>(m_.eq(row_node, i))];
        if (ri >= 0) a_.triplets.emplace_back(ri, cj, k(i, j));
      }
    }
  }
  void add_energy(double potential) override { a_.extra_energy += potential; }
  void add_dissipated_power(double power) override { a_.extra_power += power; }

 private:
  const Model::Impl& m_;
  Assembly& a_;
};

template <int NN>
void assemble_element(const Model::Impl& m, const ElementRef& e, const RodElement<NN>& el, const ElementTrial<NN>& t,
                      Assembly& a, VectorXd& inertial) {
  using Vec = typename RodElement<NN>::Vec;
  using Mat = typename RodElement<NN>::Mat;
  const auto eqs = element_equations<NN>(m, e);
  const std::size_t rod = static_cast<std::size_t>(e.rod);
  Vec r = Vec::Zero();
  Mat k = Mat::Zero();
  a.strain_energy += el.internal(*m.section[rod], t, r, &k);
  const bool damped = m.damping[static_cast<std::size_t>(&e - m.elements.data())].size() > 0;
  if (m.dynamic) {
    ElementRates<NN> rates;
    rates.c_v = m.nm.a4;
    rates.c_a = m.nm.c1 * m.nm.a1;
    for (int n = 0; n < NN; ++n) {
      const std::size_t g = static_cast<std::size_t>(e.nodes[static_cast<std::size_t>(n)]);
      rates.v_pred[n] = m.v_pred[g];
      rates.a_pred[n] = m.a_pred[g];
      rates.w_pred[n] = m.w_pred[g];
      rates.wdot_pred[n] = m.wdot_pred[g];
    }
    Vec ri = Vec::Zero();
    el.inertia(m.inertia[rod], t, rates, ri, &k);
    for (int i = 0; i < 6 * NN; ++i) inertial[eqs[static_cast<std::size_t>(i)]] += ri[i];
    r += ri;
    if (damped) {
      // Rayleigh force C v_{i+1} with the exact derivative of v_{i+1} = [v; Q(Da) w~] (note §8)
      const Eigen::MatrixXd& c = m.damping[static_cast<std::size_t>(&e - m.elements.data())];
      Vec vel;
      Mat dv = Mat::Zero();
      for (int n = 0; n < NN; ++n) {
        const int g = e.nodes[static_cast<std::size_t>(n)];
        vel.template segment<3>(6 * n) = m.trial_velocity(g);
        vel.template segment<3>(6 * n + 3) = m.trial_angular_velocity(g);
        const Vector3d da = t.dalpha[n];
        dv.template block<3, 3>(6 * n, 6 * n).diagonal().setConstant(m.nm.a4);
        dv.template block<3, 3>(6 * n + 3, 6 * n + 3) =
            m.nm.a4 * rotation_matrix(da) - skew(vel.template segment<3>(6 * n + 3)) * xi_matrix(da);
      }
      const Vec fd = c * vel;
      for (int i = 0; i < 6 * NN; ++i) a.damping_force[eqs[static_cast<std::size_t>(i)]] += fd[i];
      r += fd;
      k.noalias() += c * dv;
    }
  }
  scatter<6 * NN>(m, eqs, r, &k, a.residual, a.triplets);
}

}  // namespace

template <int NN>
static ElementTrial<NN> make_trial(const Model::Impl& m, const ElementRef& e) {
  ElementTrial<NN> t;
  for (int a = 0; a < NN; ++a) {
    const int g = e.nodes[static_cast<std::size_t>(a)];
    t.x[a] = m.x[static_cast<std::size_t>(g)];
    t.du[a] = m.du(g);
    t.dalpha[a] = m.dalpha(g);
  }
  return t;
}

ElementTrial<2> Model::Impl::trial2(const ElementRef& e) const { return make_trial<2>(*this, e); }
ElementTrial<3> Model::Impl::trial3(const ElementRef& e) const { return make_trial<3>(*this, e); }

Vector3d Model::Impl::trial_velocity(int node) const {
  if (!dynamic) return Vector3d::Zero();
  return nm.a4 * du(node) + v_pred[static_cast<std::size_t>(node)];
}

Vector3d Model::Impl::trial_angular_velocity(int node) const {
  if (!dynamic) return Vector3d::Zero();
  const Vector3d da = dalpha(node);
  return rotation_matrix(da) * (nm.a4 * da + w_pred[static_cast<std::size_t>(node)]);
}

std::vector<Vector3d> Model::Impl::trial_positions() const {
  std::vector<Vector3d> p(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) p[i] = x[i] + du(static_cast<int>(i));
  return p;
}

std::vector<Vector3d> Model::Impl::trial_velocities() const {
  std::vector<Vector3d> p(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) p[i] = trial_velocity(static_cast<int>(i));
  return p;
}

void Model::Impl::assemble(Assembly& a, const ExternalContribution* extra, int iteration) const {
  const Eigen::Index n = dq.size();
  a.residual.setZero(n);
  a.load.setZero(n);
  a.extra_force.setZero(n);
  a.damping_force.setZero(n);
  a.triplets.clear();
  a.strain_energy = a.contact_energy = a.contact_power = a.extra_energy = a.extra_power = 0.0;
  a.contacts = 0;
  VectorXd inertial = VectorXd::Zero(n);

  for (const ElementRef& e : elements) {
    if (e.order == 2)
      assemble_element<2>(*this, e, el2[static_cast<std::size_t>(e.index)], trial2(e), a, inertial);
    else
      assemble_element<3>(*this, e, el3[static_cast<std::size_t>(e.index)], trial3(e), a, inertial);
  }
  const VectorXd internal = a.residual - inertial;

  // nodal loads: dead force, and fixed-axis moment m.dtheta = (Xi^T m).dalpha with stiffness -V(m)
  for (std::size_t l = 0; l < def.loads.size(); ++l) {
    const LoadDef& load = def.loads[l];
    const double h = dynamic ? evaluate(load.history, t_trial) : load_scale;
    const int g = load_node[l];
    const Vector3d f = h * load.force, mo = h * load.moment;
    a.residual.segment<3>(eq(g, 0)) -= f;
    a.load.segment<3>(eq(g, 0)) += f;
    if (mo.squaredNorm() == 0.0) continue;
    const Vector3d da = dalpha(g);
    a.residual.segment<3>(eq(g, 3)) -= xi_matrix(da).transpose() * mo;
    a.load.segment<3>(eq(g, 3)) += mo;
    const Matrix3d kv = -v_matrix(da, mo);
    for (int j = 0; j < 3; ++j) {
      const int cj = equation[static_cast<std::size_t>(eq(g, 3 + j))];
      for (int i = 0; i < 3 && cj >= 0; ++i) {
        const int ri = equation[static_cast<std::size_t>(eq(g, 3 + i))];
        if (ri >= 0) a.triplets.emplace_back(ri, cj, kv(i, j));
      }
    }
  }
  // gravity: consistent loads of rhoA g
  if (def.gravity.squaredNorm() > 0.0) {
    const double h = dynamic ? 1.0 : load_scale;
    VectorXd gl = VectorXd::Zero(n);
    for (const ElementRef& e : elements) {
      const Vector3d f = h * inertia[static_cast<std::size_t>(e.rod)].rhoA * def.gravity;
      if (e.order == 2) {
        const auto r = el2[static_cast<std::size_t>(e.index)].distributed_load(f);
        const auto eqs = element_equations<2>(*this, e);
        for (int i = 0; i < 12; ++i) gl[eqs[static_cast<std::size_t>(i)]] += r[i];
      } else {
        const auto r = el3[static_cast<std::size_t>(e.index)].distributed_load(f);
        const auto eqs = element_equations<3>(*this, e);
        for (int i = 0; i < 18; ++i) gl[eqs[static_cast<std::size_t>(i)]] += r[i];
      }
    }
    a.load += gl;
    a.residual -= gl;
  }

  // rod-rod contact (Sect. 3.2)
  if (def.rod_rod.enabled) {
    const double c_v = dynamic ? nm.a4 : 0.0;
    const double c_n = dynamic ? def.rod_rod.damping : 0.0;
    for (const auto& pair : contact_pairs) {
      const ElementRef& e1 = elements[static_cast<std::size_t>(pair[0])];
      const ElementRef& e2 = elements[static_cast<std::size_t>(pair[1])];
      const std::array<int, 4> nd{e1.nodes.front(), e1.nodes.back(), e2.nodes.front(), e2.nodes.back()};
      std::array<Vector3d, 4> xs;
      Vector12d xdot;
      for (int k = 0; k < 4; ++k) {
        xs[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(nd[static_cast<std::size_t>(k)])] + du(nd[static_cast<std::size_t>(k)]);
        xdot.segment<3>(3 * k) = trial_velocity(nd[static_cast<std::size_t>(k)]);
      }
      const NodeRange r1 = rod_range[static_cast<std::size_t>(e1.rod)], r2 = rod_range[static_cast<std::size_t>(e2.rod)];
      const SegmentTips tips{nd[0] == r1.first, nd[1] == r1.first + r1.count - 1, nd[2] == r2.first,
                             nd[3] == r2.first + r2.count - 1};
      const double rsum = radius[static_cast<std::size_t>(nd[0])] + radius[static_cast<std::size_t>(nd[2])];
      const PairResponse p = pair_response(segment_gap(xs, rsum, tips), xdot, def.rod_rod.penalty, c_n, c_v);
      if (!p.active) continue;
      ++a.contacts;
      a.contact_energy += p.energy;
      a.contact_power += p.power;
      std::array<int, 12> eqs{};
      for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c) eqs[static_cast<std::size_t>(3 * k + c)] = eq(nd[static_cast<std::size_t>(k)], c);
      scatter<12>(*this, eqs, p.r, &p.k, a.residual, a.triplets);
    }
  }

  if (extra != nullptr) {
    const std::vector<Vector3d> pos = trial_positions();
    const std::vector<Vector3d> vel = trial_velocities();
    TrialState s;
    s.time = t_trial;
    s.dt = dynamic ? dt : 0.0;
    s.velocity_factor = dynamic ? nm.a4 : 0.0;
    s.iteration = iteration;
    s.position = &pos;
    s.velocity = &vel;
    s.contact_radius = &radius;
    Sink sink(*this, a);
    extra->assemble(s, sink);
  }

  // references for the relative norms (§10): largest force-like part over all equations
  a.ref_force = a.ref_moment = 0.0;
  for (const VectorXd* part : std::array<const VectorXd*, 4>{&internal, &inertial, &a.load, &a.extra_force}) {
    double f = 0.0, mo = 0.0;
    for (Eigen::Index i = 0; i < n; i += 6) {
      f += part->segment<3>(i).squaredNorm();
      mo += part->segment<3>(i + 3).squaredNorm();
    }
    a.ref_force = std::max(a.ref_force, std::sqrt(f));
    a.ref_moment = std::max(a.ref_moment, std::sqrt(mo));
  }
}

}  // namespace giraffe
