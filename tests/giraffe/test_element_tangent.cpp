// Element tangents vs central finite differences of the residual, and residual vs energy
// (giraffe/FORMULATION.md §13 (4)): curved 3-node and straight 2-node elements at a random committed and
// trial state, internal and inertia parts.
#include "element.hpp"
#include "giraffe/reference_geometry.hpp"
#include "rotation.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

template <int NN>
struct Fixture {
  std::array<Vector3d, NN> xr;
  std::array<Eigen::Matrix3d, NN> triads;
  LinearElasticSection section{(Vector6d() << 3.0, 4.0, 50.0, 1.5, 2.0, 1.2).finished()};
  SectionInertia mass{2.0, Vector3d(0.3, 0.4, 0.7)};
};

template <int NN>
Fixture<NN> make_fixture(bool curved) {
  Fixture<NN> f;
  std::vector<Vector3d> nodes;
  for (int a = 0; a < NN; ++a) {
    const double s = static_cast<double>(a) / (NN - 1);
    nodes.push_back(curved ? Vector3d(std::cos(s), std::sin(s), 0.4 * s) : Vector3d(0.2 * s, 0.1, s));
  }
  const auto triads = nodal_triads(nodes, NN == 2 ? ElementType::linear : ElementType::quadratic, std::nullopt);
  for (int a = 0; a < NN; ++a) {
    f.xr[a] = nodes[a];
    f.triads[a] = triads[a];
  }
  return f;
}

template <int NN>
ElementTrial<NN> random_trial(std::mt19937& rng, const std::array<Vector3d, NN>& x, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ElementTrial<NN> t;
  for (int a = 0; a < NN; ++a) {
    t.x[a] = x[a];
    t.du[a] = scale * Vector3d(u(rng), u(rng), u(rng));
    t.dalpha[a] = scale * Vector3d(u(rng), u(rng), u(rng));
  }
  return t;
}

template <int NN>
void perturb(ElementTrial<NN>& t, int dof, double h) {
  const int a = dof / 6, c = dof % 6;
  if (c < 3) t.du[a][c] += h; else t.dalpha[a][c - 3] += h;
}

template <int NN>
void check_element(bool curved) {
  using E = RodElement<NN>;
  std::mt19937 rng(7);
  Fixture<NN> f = make_fixture<NN>(curved);
  E el(f.xr, f.triads);
  // committed state after a random first step
  ElementTrial<NN> first = random_trial<NN>(rng, f.xr, 0.3);
  el.commit(first);
  std::array<Vector3d, NN> xi;
  for (int a = 0; a < NN; ++a) xi[a] = f.xr[a] + first.du[a];
  const ElementTrial<NN> t = random_trial<NN>(rng, xi, 0.4);

  ElementRates<NN> rates;
  rates.c_v = 20.0;
  rates.c_a = 400.0;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int a = 0; a < NN; ++a) {
    rates.v_pred[a] = Vector3d(u(rng), u(rng), u(rng));
    rates.a_pred[a] = Vector3d(u(rng), u(rng), u(rng));
    rates.w_pred[a] = Vector3d(u(rng), u(rng), u(rng));
    rates.wdot_pred[a] = Vector3d(u(rng), u(rng), u(rng));
  }

  auto residual = [&](const ElementTrial<NN>& s, bool with_inertia) {
    typename E::Vec r = E::Vec::Zero();
    el.internal(f.section, s, r, nullptr);
    if (with_inertia) el.inertia(f.mass, s, rates, r, nullptr);
    return r;
  };
  for (bool with_inertia : {false, true}) {
    typename E::Vec r = E::Vec::Zero();
    typename E::Mat k = E::Mat::Zero();
    el.internal(f.section, t, r, &k);
    if (with_inertia) el.inertia(f.mass, t, rates, r, &k);
    typename E::Mat kfd;
    const double h = 1e-6;
    for (int j = 0; j < E::kDofs; ++j) {
      ElementTrial<NN> p = t, m = t;
      perturb(p, j, h);
      perturb(m, j, -h);
      kfd.col(j) = (residual(p, with_inertia) - residual(m, with_inertia)) / (2 * h);
    }
    INFO("nodes " << NN << " curved " << curved << " inertia " << with_inertia);
    CHECK((k - kfd).norm() / k.norm() < 1e-8);
    if (!with_inertia) {
      // internal tangent symmetric (giraffe/FORMULATION.md §6) and r = dW/dq
      CHECK((k - k.transpose()).norm() / k.norm() < 1e-12);
      typename E::Vec rfd;
      for (int j = 0; j < E::kDofs; ++j) {
        ElementTrial<NN> p = t, m = t;
        perturb(p, j, h);
        perturb(m, j, -h);
        typename E::Vec dummy = E::Vec::Zero();
        rfd[j] = (el.internal(f.section, p, dummy, nullptr) - el.internal(f.section, m, dummy, nullptr)) / (2 * h);
      }
      CHECK((r - rfd).norm() / r.norm() < 1e-8);
    }
  }
}

}  // namespace

TEST_CASE("element tangent matches finite differences: 3-node curved", "[giraffe][tangent]") {
  check_element<3>(true);
}

TEST_CASE("element tangent matches finite differences: 3-node straight", "[giraffe][tangent]") {
  check_element<3>(false);
}

TEST_CASE("element tangent matches finite differences: 2-node", "[giraffe][tangent]") {
  check_element<2>(false);
}

TEST_CASE("curved reference configuration is stress-free", "[giraffe][element]") {
  Fixture<3> f = make_fixture<3>(true);
  RodElement<3> el(f.xr, f.triads);
  ElementTrial<3> t;
  for (int a = 0; a < 3; ++a) {
    t.x[a] = f.xr[a];
    t.du[a].setZero();
    t.dalpha[a].setZero();
  }
  RodElement<3>::Vec r = RodElement<3>::Vec::Zero();
  CHECK(el.internal(f.section, t, r, nullptr) == Approx(0.0).margin(1e-28));
  CHECK(r.norm() < 1e-12);
  CHECK(el.triad_misalignment() < 0.05);
}

TEST_CASE("an element's committed frames carry its whole state", "[giraffe][element]") {
  // an element given the frames of a committed one answers a trial exactly as that one does
  std::mt19937 rng(11);
  Fixture<3> f = make_fixture<3>(true);
  RodElement<3> moved(f.xr, f.triads), fresh(f.xr, f.triads);
  const ElementTrial<3> first = random_trial<3>(rng, f.xr, 0.3);
  moved.commit(first);
  fresh.set_frames(moved.frames());
  std::array<Vector3d, 3> xi;
  for (int a = 0; a < 3; ++a) xi[a] = f.xr[a] + first.du[a];
  const ElementTrial<3> t = random_trial<3>(rng, xi, 0.4);
  RodElement<3>::Vec r1 = RodElement<3>::Vec::Zero(), r2 = RodElement<3>::Vec::Zero();
  CHECK(moved.internal(f.section, t, r1, nullptr) == fresh.internal(f.section, t, r2, nullptr));
  CHECK(r1 == r2);
  CHECK(moved.mass_matrix(f.mass) == fresh.mass_matrix(f.mass));
}
