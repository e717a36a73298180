// RodModel "auto" on a part with a translation no support holds: the linear static estimate
// with inertia relief (rod_model_choice.cpp) against the beam solution, and the choice it gives.
#include "giraffe/rod_model_choice.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace giraffe;
using Eigen::Vector3d;

namespace {

constexpr double kE = 2.1e11, kNu = 0.3, kD = 0.01, kA = 0.25;  // steel, arm length a [m]
const double kEI = kE * std::numbers::pi * std::pow(kD, 4) / 64.0;

// A cross of two rods in the x-y plane welded at its centre, each of its four ends held in x and
// z only (a shaken screen's corners): free to translate along y, no rigid rotation left.
ModelDef cross(bool held_in_y) {
  ModelDef d;
  d.materials.push_back({"steel", kE, kNu, 7850.0});
  const Vector3d ends[2][2] = {{Vector3d(-kA, 0, 0), Vector3d(kA, 0, 0)}, {Vector3d(0, -kA, 0), Vector3d(0, kA, 0)}};
  for (int r = 0; r < 2; ++r) {
    RodDef rod;
    rod.name.assign(1, r == 0 ? 'x' : 'y');
    rod.material = 0;
    rod.diameter = kD;
    rod.nodes = straight_nodes(ends[r][0], ends[r][1], 4, ElementType::quadratic);  // centre: node 4
    for (int node : {0, 8}) {
      SupportDef s;
      s.node = node;
      s.fix = {true, held_in_y, true, false, false, false};
      rod.supports.push_back(s);
    }
    rod.model = RodModel::automatic;
    d.rods.push_back(rod);
  }
  d.joints.push_back(WeldDef{{{0, 4}, {1, 4}}});
  return d;
}

}  // namespace

TEST_CASE("auto choice: inertia relief along a translation no support holds", "[giraffe][linear]") {
  ExpectedContact impact;
  impact.impact_force = 10.0;  // N at the centre, the node farthest from the supports
  const ModelDef free_y = cross(false);
  const LinearEstimate e = estimate_linear_response(free_y, impact);
  REQUIRE(e.solved);
  CHECK(e.free_translations == "y");
  // The worst impact is along z: four arms, each a cantilever from the centre (no slope there
  // by symmetry) under F/4 at its held end, rotate there by (F/4) a^2 / (2 EI). Without the
  // relief the impact along y had no equilibrium: an infinite estimate, and the exact model.
  const double along_z = impact.impact_force * kA * kA / (8.0 * kEI);
  CHECK(std::isfinite(e.rotation));
  CHECK(e.rotation == Approx(along_z).epsilon(0.03));
  // The relief changes nothing where every translation is held.
  const LinearEstimate held = estimate_linear_response(cross(true), impact);
  CHECK(held.free_translations.empty());
  CHECK(held.rotation == Approx(along_z).epsilon(0.03));

  ModelDef d = free_y;
  const std::vector<std::string> lines = choose_rod_models(d, impact);
  REQUIRE_FALSE(lines.empty());
  INFO(lines[0]);
  CHECK(d.rods[0].model == RodModel::automatic);  // starts linear
  CHECK(d.rods[1].model == RodModel::automatic);
  CHECK(lines[0].find(" linear (linear static estimate") != std::string::npos);
  CHECK(lines[0].find("inertia relief along y, which no support holds") != std::string::npos);
}
