// Independent rod parts of a run (giraffe/partition.hpp): welds and reachable rods join, the
// rest stay apart; the part definitions and the places of the rods in them.
#include "giraffe/partition.hpp"

#include "section_beam.hpp"

#include <catch2/catch.hpp>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

// A clamped vertical rod of length 0.1 m at (x, 0, 0).
RodDef post(double x) {
  RodDef r = test::section_beam(Vector3d(x, 0, 0), Vector3d(x, 0, 0.1), 2, 1.0, 0.01, 1e-3);
  r.supports.push_back(SupportDef{});
  return r;
}

}  // namespace

TEST_CASE("rods are partitioned by welds and by reach", "[giraffe][partition]") {
  ModelDef d;
  for (double x : {0.0, 0.15, 1.0, 1.1}) d.rods.push_back(post(x));
  d.rods.push_back(test::section_beam(Vector3d(5, 0, 0), Vector3d(5, 0, 0.1), 2, 1.0, 0.01, 1e-3));  // free
  // rod 2 tip welded to rod 3 tip (they meet there: make rod 3 end at rod 2's tip)
  d.rods[3].nodes = straight_nodes(Vector3d(1.1, 0, 0), Vector3d(1.0, 0, 0.1), 2, ElementType::quadratic);
  d.joints.push_back({{{2, 4}, {3, 4}}});
  d.loads.push_back({3, 4, Vector3d(1, 0, 0), Vector3d::Zero(), {}});

  SECTION("without rod-rod contact only the weld joins") {
    const RodPartition p = partition_rods(d);
    REQUIRE(p.parts.size() == 4);
    CHECK(p.parts[0].rods == std::vector<int>{0});
    CHECK(p.parts[2].rods == std::vector<int>{2, 3});
    CHECK(p.parts[2].definition.rods.size() == 2);
    CHECK(p.parts[2].definition.joints.size() == 1);
    CHECK(p.parts[2].definition.loads.at(0).rod == 1);  // remapped
    CHECK(p.parts[2].time_dependent);
    CHECK_FALSE(p.parts[0].time_dependent);
    CHECK(p.places[3].part == 2);
    CHECK(p.places[3].rod == 1);
    CHECK(p.places[3].first_node == 5);
    CHECK(p.places[4].part == 3);
  }
  SECTION("with rod-rod contact, rods that can reach each other join, a free rod joins all") {
    d.rod_rod.enabled = true;
    d.rod_rod.penalty = 1e3;
    d.rods.pop_back();  // without the free rod: posts 0.15 m apart reach (0.1 + 0.1 + 2 r), 0.85 m do not
    const RodPartition p = partition_rods(d);
    REQUIRE(p.parts.size() == 2);
    CHECK(p.parts[0].rods == std::vector<int>{0, 1});
    CHECK(p.parts[1].rods == std::vector<int>{2, 3});
    d.rods.push_back(test::section_beam(Vector3d(5, 0, 0), Vector3d(5, 0, 0.1), 2, 1.0, 0.01, 1e-3));
    CHECK(partition_rods(d).parts.size() == 1);
  }
  SECTION("a weld member out of range is refused") {
    d.joints.push_back({{{0, 0}, {9, 0}}});
    CHECK_THROWS_AS(partition_rods(d), std::invalid_argument);
  }
}
