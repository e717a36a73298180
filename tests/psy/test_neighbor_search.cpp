// Cell grid and Verlet list against brute force on random polydisperse packings.
#include <catch2/catch.hpp>
#include <omp.h>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "psy/cell_grid.hpp"
#include "psy/neighbor_list.hpp"

using namespace psy;

namespace {
struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
};
// N random centres in a 1 m box, radii uniform in [r_min, r_max] (overlaps allowed: the
// search must not assume a valid packing).
Cloud random_cloud(int n, double r_min, double r_max, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    c.x.emplace_back(u(rng), u(rng), 0.5 * u(rng));
    c.r.push_back(r_min + (r_max - r_min) * u(rng));
  }
  return c;
}
}  // namespace

TEST_CASE("Verlet list equals brute force on polydisperse clouds", "[psy][neighbours]") {
  const auto [r_lo, r_hi, nf_cut] = GENERATE(std::make_tuple(0.01, 0.01, 0.0),
                                             std::make_tuple(0.004, 0.03, 0.0),
                                             std::make_tuple(0.002, 0.02, 0.05));
  const Cloud c = random_cloud(3000, r_lo, r_hi, 7);
  const double skin = 0.003;
  NeighborList list;
  list.build(c.x, c.r, skin, nf_cut);
  std::set<std::pair<std::uint32_t, std::uint32_t>> found, expected;
  for (std::size_t p = 0; p < list.size(); ++p) {
    REQUIRE(list.first(p) < list.second(p));
    if (p > 0)  // sorted by first then second
      REQUIRE(std::make_pair(list.first(p - 1), list.second(p - 1)) <
              std::make_pair(list.first(p), list.second(p)));
    found.emplace(list.first(p), list.second(p));
  }
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < c.x.size(); ++j) {
      const double cut = std::max(c.r[i] + c.r[j], nf_cut) + skin;
      if ((c.x[i] - c.x[j]).squaredNorm() < cut * cut) expected.emplace(i, j);
    }
  CHECK(found.size() == list.size());  // no duplicates
  CHECK(found == expected);
}

TEST_CASE("Verlet list is the same on 1, 2 and 3 threads", "[psy][neighbours]") {
  const Cloud c = random_cloud(5000, 0.004, 0.03, 13);  // above the serial threshold
  const int saved = omp_get_max_threads();
  std::vector<NeighborList> lists(3);
  for (int t = 1; t <= 3; ++t) {
    omp_set_num_threads(t);
    lists[t - 1].build(c.x, c.r, 0.003, 0.0);
  }
  omp_set_num_threads(saved);
  REQUIRE(lists[0].size() > 5000);
  for (int t = 1; t < 3; ++t) {
    REQUIRE(lists[t].size() == lists[0].size());
    CHECK(lists[t].candidates() == lists[0].candidates());
    bool same = true;
    for (std::size_t p = 0; p < lists[0].size(); ++p)
      same = same && lists[t].first(p) == lists[0].first(p) &&
             lists[t].second(p) == lists[0].second(p);
    CHECK(same);
  }
}

TEST_CASE("Verlet list rebuild criterion is half the skin", "[psy][neighbours]") {
  Cloud c = random_cloud(200, 0.01, 0.02, 3);
  NeighborList list;
  CHECK(list.needs_rebuild(c.x));
  list.build(c.x, c.r, 0.004, 0.0);
  CHECK_FALSE(list.needs_rebuild(c.x));
  c.x[17] += Vec3(0.00199, 0, 0);
  CHECK_FALSE(list.needs_rebuild(c.x));
  c.x[17] += Vec3(0.00002, 0, 0);
  CHECK(list.needs_rebuild(c.x));
}

TEST_CASE("history survives a rebuild only for pairs still listed", "[psy][neighbours]") {
  Cloud c = random_cloud(500, 0.01, 0.02, 11);
  NeighborList list;
  list.build(c.x, c.r, 0.002, 0.0);
  for (std::size_t p = 0; p < list.size(); ++p)
    list.history()[p] = Vec3(list.first(p), list.second(p), 1.0);
  list.build(c.x, c.r, 0.001, 0.0);  // smaller skin: a subset of the pairs
  REQUIRE(list.size() > 0);
  for (std::size_t p = 0; p < list.size(); ++p)
    CHECK(list.history()[p] == Vec3(list.first(p), list.second(p), 1.0));
}

TEST_CASE("CellGrid candidates cover every point within reach, also outside the box",
          "[psy][neighbours]") {
  const Cloud c = random_cloud(2000, 0.0, 0.0, 5);
  const double reach = 0.06;
  CellGrid g;
  g.build(c.x, reach);
  CHECK(g.cell_size() >= reach);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.2, 1.2);  // some queries outside the points' box
  for (int q = 0; q < 300; ++q) {
    const Vec3 x(u(rng), u(rng), u(rng));
    std::vector<int> seen(c.x.size(), 0);
    g.for_each_candidate(x, [&](std::uint32_t j) { ++seen[j]; });
    for (std::size_t j = 0; j < c.x.size(); ++j) {
      REQUIRE(seen[j] <= 1);
      if ((c.x[j] - x).norm() < reach) REQUIRE(seen[j] == 1);
    }
  }
}
