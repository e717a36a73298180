// Grain-rod broad phase (coupling/broad_phase.hpp): the candidates against an all-pairs search,
// with nodes asking (fewer nodes than binned grains) and grains asking (more nodes), and nodes
// outside the box given to bin().
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "coupling/broad_phase.hpp"

using coupling::CandidatePair;
using coupling::GrainRodBroadPhase;

namespace {

struct Scene {
  std::vector<Eigen::Vector3d> grains, nodes;
  std::vector<double> grain_radius, node_radius;
};

// Nodes along a 1 m line in x at z = 0, grains in a 1.2 x 0.4 x 0.6 m box around it.
Scene scene(int node_count, int grain_count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  for (int n = 0; n < node_count; ++n) {
    s.nodes.emplace_back(static_cast<double>(n) / (node_count - 1), 0.01 * u(rng), 0.0);
    s.node_radius.push_back(0.01);
  }
  for (int j = 0; j < grain_count; ++j) {
    s.grains.emplace_back(-0.1 + 1.2 * u(rng), -0.2 + 0.4 * u(rng), -0.3 + 0.6 * u(rng));
    s.grain_radius.push_back(0.02 + 0.01 * u(rng));
  }
  return s;
}

std::vector<CandidatePair> all_pairs(const Scene& s, double margin) {
  std::vector<CandidatePair> out;
  for (std::size_t a = 0; a < s.nodes.size(); ++a)
    for (std::size_t j = 0; j < s.grains.size(); ++j) {
      const double touch = s.node_radius[a] + s.grain_radius[j] + margin;
      if ((s.grains[j] - s.nodes[a]).squaredNorm() < touch * touch)
        out.push_back({static_cast<int>(a), static_cast<std::uint32_t>(j)});
    }
  return out;
}

void require_same(const std::vector<CandidatePair>& got, const std::vector<CandidatePair>& expected) {
  REQUIRE(got.size() == expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    REQUIRE(got[k].site == expected[k].site);
    REQUIRE(got[k].grain == expected[k].grain);
  }
}

}  // namespace

TEST_CASE("grain-rod broad phase: the candidates of an all-pairs search, sorted by node and grain", "[coupling][broad_phase]") {
  const double margin = 0.005, reach = 0.03 + 0.01 + margin;
  for (const auto& [nodes, grains] : {std::pair{40, 2000}, std::pair{2000, 300}}) {
    const Scene s = scene(nodes, grains, 7u);
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& x : s.nodes) box.extend(x);
    GrainRodBroadPhase broad;
    broad.bin(s.grains, reach, box);
    std::vector<CandidatePair> got;
    broad.query(s.nodes, s.node_radius, s.grains, s.grain_radius, margin, got);
    const std::vector<CandidatePair> expected = all_pairs(s, margin);
    REQUIRE(expected.size() > 50);
    require_same(got, expected);
  }
}

TEST_CASE("grain-rod broad phase: a node outside the binned box is checked against every grain", "[coupling][broad_phase]") {
  const double margin = 0.005, reach = 0.03 + 0.01 + margin;
  Scene s = scene(300, 400, 11u);
  Eigen::AlignedBox3d box;  // the box of the first half of the nodes only
  for (std::size_t a = 0; a < s.nodes.size() / 2; ++a) box.extend(s.nodes[a]);
  GrainRodBroadPhase broad;
  broad.bin(s.grains, reach, box);
  std::vector<CandidatePair> got;
  broad.query(s.nodes, s.node_radius, s.grains, s.grain_radius, margin, got);
  const std::vector<CandidatePair> expected = all_pairs(s, margin);
  REQUIRE(expected.back().site > static_cast<int>(s.nodes.size() / 2));  // outside nodes have candidates
  require_same(got, expected);
}
