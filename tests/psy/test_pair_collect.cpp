// The pair test and batch fill of the pair stage (psy/src/pair_collect.hpp) and the batched
// law factors (contact_batch.hpp) against plain scalar evaluations, to the bit: the AVX-512
// path (where the CPU has it) and the generic one give the same batch.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "contact_batch.hpp"  // psy/src: internal
#include "pair_collect.hpp"
#include "psy/contact_laws.hpp"
#include "psy/neighbor_list.hpp"

using namespace psy;
using namespace psy::detail;

namespace {

struct Listed {
  std::vector<Vec3> x;
  std::vector<double> r;
  NeighborList list;
};

// 300 grains at random in a 6 cm box, radii 4-6 mm (or all 5 mm): many pairs touch, many do not.
Listed random_bed(bool one_radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.06), radius(0.004, 0.006);
  Listed c;
  for (int k = 0; k < 300; ++k) {
    c.x.emplace_back(u(rng), u(rng), u(rng));
    c.r.push_back(one_radius ? 0.005 : radius(rng));
  }
  c.list.build(c.x, c.r, 0.002, 0.0);
  return c;
}

struct Collected {
  std::vector<ContactBatch> batches;
  std::vector<unsigned char> state;
  std::vector<Vec3> history;
};

// Every listed pair through `collect` in groups of 32, with random earlier states and histories.
template <class Collect>
Collected run(const Listed& c, bool one_radius, double near2, std::uint32_t second_end,
              Collect collect) {
  const std::size_t np = c.list.size();
  std::mt19937 rng(7);
  Collected out;
  out.state.resize(np);
  out.history.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    out.state[k] =
        static_cast<unsigned char>(rng() % 4 == 0 ? 0 : pair_touching | pair_interacting);
    out.history[k] = out.state[k] ? Vec3(1e-6 * (k + 1), 2e-6, -3e-6) : Vec3::Zero();
  }
  const double touch = one_radius ? 2.0 * c.r[0] : 0.0;
  for (std::size_t k = 0; k < np;) {
    ContactBatch& b = out.batches.emplace_back();
    std::memset(static_cast<void*>(&b), 0, sizeof b);
    int n = 0;
    while (k < np && n <= contact_batch_size - pair_state_group) {
      const int g = static_cast<int>(std::min<std::size_t>(pair_state_group, np - k));
      const PairGroup group{c.list.firsts().data() + k, c.list.seconds().data() + k, nullptr, k,
                            g, second_end};
      n = collect(group, c.x.data()->data(), c.r.data(), touch, near2, out.state.data(),
                  out.history.data(), b, n);
      k += g;
    }
    b.count = n;
  }
  return out;
}

}  // namespace

TEST_CASE("collect_pairs keeps the interacting pairs with their separations, in list order",
          "[psy][pairs]") {
  const bool one_radius = GENERATE(true, false);
  const double near2 = GENERATE(0.0, 0.011 * 0.011);  // a near field beyond some contacts
  const Listed c = random_bed(one_radius, 3);
  const std::uint32_t second_end = GENERATE(300u, 200u);  // 200: a block's own pairs only
  const Collected got = run(c, one_radius, near2, second_end, collect_pairs);
  const Collected generic = run(c, one_radius, near2, second_end, collect_pairs_generic);

  // The reference, pair by pair.
  std::size_t q = 0, batch = 0, kept = 0, touching = 0;
  for (std::size_t k = 0; k < c.list.size(); ++k) {
    const std::uint32_t i = c.list.first(k), j = c.list.second(k);
    const Vec3 d = c.x[j] - c.x[i];
    const double dx = d.x(), dy = d.y(), dz = d.z();
    const double dist2 = dx * dx + dy * dy + dz * dz;
    const double rr = c.r[i] + c.r[j];
    const bool contact = dist2 < rr * rr, near = dist2 < near2;
    if (j >= second_end) continue;
    CHECK(got.state[k] ==
          ((contact ? pair_touching : 0) | (contact || near ? pair_interacting : 0)));
    if (!contact) CHECK(got.history[k] == Vec3::Zero());
    touching += contact;
    if (!(contact || near)) continue;
    while (q == static_cast<std::size_t>(got.batches[batch].count)) q = 0, ++batch;
    const ContactBatch& b = got.batches[batch];
    CHECK(b.pair[q] == k);
    CHECK(b.i[q] == i);
    CHECK(b.j[q] == j);
    CHECK(b.dx[q] == dx);
    CHECK(b.dy[q] == dy);
    CHECK(b.dz[q] == dz);
    CHECK(b.gap[q] == dist2);
    ++q, ++kept;
  }
  CHECK(touching > 100);  // the scene tests both outcomes
  CHECK(kept < c.list.size());
  // The generic code: the same batches, states and histories.
  REQUIRE(got.batches.size() == generic.batches.size());
  for (std::size_t n = 0; n < got.batches.size(); ++n) {
    const ContactBatch &a = got.batches[n], &b = generic.batches[n];
    REQUIRE(a.count == b.count);
    for (int s = 0; s < a.count; ++s) {
      CHECK(a.pair[s] == b.pair[s]);
      CHECK((a.i[s] == b.i[s] && a.j[s] == b.j[s]));
      CHECK((a.dx[s] == b.dx[s] && a.dy[s] == b.dy[s] && a.dz[s] == b.dz[s] &&
             a.gap[s] == b.gap[s]));
    }
  }
  CHECK(got.state == generic.state);
  CHECK(got.history == generic.history);
}

TEST_CASE("form_coefficients gives pair_coefficients of each contact to the bit", "[psy][pairs]") {
  const bool plane = GENERATE(false, true);
  const TangentialLaw law = GENERATE(TangentialLaw::stick_slip, TangentialLaw::sliding);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  ContactBatch b{};
  const int count = 37;  // not a multiple of the vector width
  for (int q = 0; q < count; ++q) {
    b.radius_i[q] = 0.005 * u(rng), b.radius_j[q] = 0.005 * u(rng);
    b.mass_i[q] = 1e-3 * u(rng), b.mass_j[q] = 1e-3 * u(rng);
    b.modulus[q] = 1e7 * u(rng), b.shear_modulus[q] = 4e6 * u(rng);
    b.damping_ratio[q] = 0.2 * u(rng), b.friction[q] = 0.3 * u(rng);
    b.inv_mt[q] = 1e3 * u(rng);
  }
  form_coefficients(b, plane ? ContactKind::plane : ContactKind::grain_pair, law, count);
  for (int q = 0; q < count; ++q) {
    const PairProperties p{plane ? b.radius_i[q] : effective_radius(b.radius_i[q], b.radius_j[q]),
                           b.modulus[q], b.shear_modulus[q],
                           plane ? b.mass_i[q] : effective_mass(b.mass_i[q], b.mass_j[q]),
                           b.damping_ratio[q], b.friction[q]};
    const PairCoefficients c =
        pair_coefficients(p, law == TangentialLaw::sliding ? 1.0 / b.inv_mt[q] : 0.0);
    CHECK(b.kn[q] == c.kn);
    CHECK(b.dn[q] == c.dn);
    CHECK(b.kt[q] == c.kt);
    CHECK(b.gt[q] == c.gt);
    CHECK(b.tangential_mass[q] == c.tangential_mass);
  }
}
