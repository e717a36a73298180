// The grain-rod surface contact in the coupled step: a grain sliding along a coarse rod across
// its joints at constant height, speed and normal force (where the node spheres of Sect. 4 let
// it fall through), one contact per rod at a welded crossing, and an elastic impact on an
// element joint conserving energy as well as one mid-element.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "coupling/coupled_simulation.hpp"
#include "coupling/resolved_case.hpp"
#include "coupling/simulation.hpp"
#include "coupling_cases.hpp"

using Eigen::Vector3d;

namespace {

constexpr double kGrainRadius = 0.01, kRodRadius = 0.0025, kPenalty = 1e3, kG = 9.81;

// 6.1's grain (r 0.01 m, 1300 kg/m3) under gravity on one rigid rod along x, clamped at its
// start, frictionless and undamped, no drag; the grain at the rest penetration W / eps_n.
coupling::CaseDef grain_on_rigid_rod(coupling::GrainRodGeometry geometry, int elements, double x0, double vx) {
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(5e-5, 0.25);
  c.scene.drag = 0.0;
  c.scene.gravity = {0.0, 0.0, -kG};
  c.grain_rod->geometry = geometry;
  c.grain_rod->penalty = kPenalty;
  const int steel = c.rods.rods[0].material;
  c.rods.rods.clear();
  giraffe::RodDef rod = coupling_test::straight_rod("bar", {0, 0, 0}, {0.3, 0, 0}, elements, 2 * kRodRadius, true);
  rod.element = giraffe::ElementType::linear;
  rod.nodes = giraffe::straight_nodes({0, 0, 0}, {0.3, 0, 0}, elements, rod.element);
  rod.material = steel;
  rod.model = giraffe::RodModel::rigid;
  c.rods.rods.push_back(rod);
  const double mass = 1300.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(kGrainRadius, 3);
  c.scene.particles[0].position = {x0, 0.0, kGrainRadius + kRodRadius - mass * kG / kPenalty};
  c.scene.particles[0].velocity = {vx, 0.0, 0.0};
  return c;
}

double grain_mass() { return 1300.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(kGrainRadius, 3); }

// The grain's height and the contact force over `steps` steps of a simulation.
struct History {
  std::vector<double> z, force;
  double worst_vx = 0.0;  // largest |v_x - v_x(0)| [m/s]
};
History history(coupling::CaseDef c, int steps) {
  auto sim = coupling::make_simulation(c, true);
  History h;
  const double vx = c.scene.particles[0].velocity.x();
  for (int k = 0; k < steps; ++k) {
    sim->advance();
    const psy::ParticleStore p = sim->world()->particle_snapshot();
    h.z.push_back(p.position[0].z());
    h.force.push_back(sim->grain_rod_loads().force[0].z());
    h.worst_vx = std::max(h.worst_vx, std::abs(p.velocity[0].x() - vx));
    REQUIRE(sim->grain_rod_loads().force[0].head<2>().norm() < 1e-12 * kG * grain_mass());  // no push along or across
  }
  REQUIRE(sim->stats().active_contacts == steps);  // one contact in every step, never two
  return h;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

}  // namespace

TEST_CASE("surface contact: a grain slides along a coarse rod across its joints at constant height, speed "
          "and normal force", "[coupling][surface]") {
  // 6 linear elements 0.05 m long, twice the grain's and rod's radii together: the node spheres
  // leave 0.025 m gaps between them. The grain slides at 1 m/s over five joints in 0.25 s; its
  // height and normal force are those of the same grain resting mid-element (the small
  // oscillation of both is the start of the exchange: no reaction in the first half step).
  const int steps = 5000;
  const History slide = history(grain_on_rigid_rod(coupling::GrainRodGeometry::surface, 6, 0.01, 1.0), steps);
  const History rest = history(grain_on_rigid_rod(coupling::GrainRodGeometry::surface, 6, 0.025, 0.0), steps);
  const double W = grain_mass() * kG;
  INFO("height difference " << largest_difference(slide.z, rest.z) << " m, force difference "
                            << largest_difference(slide.force, rest.force) << " N of " << W);
  CHECK(slide.worst_vx < 1e-15);
  CHECK(largest_difference(slide.z, rest.z) < 1e-15);
  CHECK(largest_difference(slide.force, rest.force) < 1e-12 * W);
  CHECK(std::abs(rest.force.back() - W) < 0.02 * W);

  // the same grain on the node spheres bumps over them, 2 mm down between two nodes
  auto spheres = coupling::make_simulation(grain_on_rigid_rod(coupling::GrainRodGeometry::node_spheres, 6, 0.01, 1.0), true);
  double lowest = 1.0;
  while (spheres->time() < 0.25 - 1e-9) {
    spheres->advance();
    lowest = std::min(lowest, spheres->world()->particle_snapshot().position[0].z());
  }
  CHECK(lowest < rest.z.front() - 0.002);
}

TEST_CASE("surface contact: a grain dropped between two nodes of a coarse rod rebounds", "[coupling][surface]") {
  // A grain (r 0.01 m) at 1 m/s onto a rod (r 0.0025 m, 0.3 m long in 6 linear elements),
  // landing on a node and between two nodes. On the surface both rebound; on the node spheres
  // the second passes through the rod.
  for (const double x : {0.1, 0.125}) {
    coupling::CaseDef c = grain_on_rigid_rod(coupling::GrainRodGeometry::surface, 6, x, 0.0);
    c.scene.gravity = Vector3d::Zero();
    c.grain_rod->penalty = 1e4;
    c.scene.particles[0].position = {x, 0.0, 0.04};
    c.scene.particles[0].velocity = {0.0, 0.0, -1.0};
    auto sim = coupling::make_simulation(c, true);
    while (sim->time() < 0.05 - 1e-9) sim->advance();
    const psy::ParticleStore p = sim->world()->particle_snapshot();
    INFO("landing at x = " << x);
    CHECK(p.velocity[0].z() == Approx(1.0).epsilon(1e-3));  // elastic: the speed back (O(dt^2))
    CHECK(std::abs(p.velocity[0].x()) < 1e-12);
    CHECK(p.position[0].z() > 0.0);
  }
  coupling::CaseDef c = grain_on_rigid_rod(coupling::GrainRodGeometry::node_spheres, 6, 0.125, 0.0);
  c.scene.gravity = Vector3d::Zero();
  c.scene.particles[0].position = {0.125, 0.0, 0.04};
  c.scene.particles[0].velocity = {0.0, 0.0, -1.0};
  auto spheres = coupling::make_simulation(c, true);
  while (spheres->time() < 0.05 - 1e-9) spheres->advance();
  CHECK(spheres->world()->particle_snapshot().position[0].z() < -0.005);
  CHECK(spheres->stats().active_contacts == 0);
}

TEST_CASE("surface contact: one contact per rod at a welded crossing", "[coupling][surface]") {
  // Two rigid rods crossing at their middle nodes, welded there; the grain rests on the
  // crossing: two contacts (one per rod, none doubled at the joints of either), each carrying
  // half its weight, vertical, so the grain moves exactly as on one rod of twice the penalty.
  coupling::CaseDef c = grain_on_rigid_rod(coupling::GrainRodGeometry::surface, 4, 0.15, 0.0);
  coupling::CaseDef one = c;
  one.grain_rod->penalty = 2.0 * kPenalty;
  giraffe::RodDef cross = c.rods.rods[0];
  cross.name = "cross";
  cross.nodes = giraffe::straight_nodes({0.15, -0.15, 0}, {0.15, 0.15, 0}, 4, cross.element);
  cross.supports.clear();
  c.rods.rods.push_back(cross);
  c.rods.joints.push_back({{{0, 2}, {1, 2}}});
  const double W = grain_mass() * kG;
  for (coupling::CaseDef* k : {&c, &one}) k->scene.particles[0].position.z() = kGrainRadius + kRodRadius - 0.5 * W / kPenalty;
  auto crossing = coupling::make_simulation(c, true);
  auto single = coupling::make_simulation(one, true);
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    crossing->advance();
    single->advance();
    worst = std::max(worst, std::abs(crossing->world()->particle_snapshot().position[0].z() -
                                     single->world()->particle_snapshot().position[0].z()));
  }
  CHECK(crossing->stats().active_contacts == 2 * crossing->steps());
  CHECK(worst < 1e-15);
  CHECK(std::abs(crossing->grain_rod_loads().force[0].z() - W) < 0.02 * W);
}

TEST_CASE("surface contact: an elastic impact on an element joint conserves energy as well as one mid-element",
          "[coupling][surface]") {
  // 6.1 elastic on the surface: the grain's centre at the height of a joint of the 10-element
  // rod (z = 0.04 m, the case's) and of a mid node (z = 0.0425 m).
  const auto worst = [](double z) {
    coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 4e-3);
    c.grain_rod->geometry = coupling::GrainRodGeometry::surface;
    c.scene.particles[0].position.z() = z;
    auto sim = coupling::make_simulation(c, true);
    const double e0 = sim->energy().total();
    double err = 0.0;
    while (sim->time() < 4e-3 - 0.5e-6) {
      sim->advance();
      err = std::max(err, std::abs(sim->energy().total() - e0) / e0);
    }
    return err;
  };
  const double joint = worst(0.04), mid = worst(0.0425);
  INFO("max |E - E0| / E0: joint " << joint << ", mid-element " << mid);
  // measured 3.77e-4 and 3.78e-4 (the node spheres: 1.9e-3 on the joint)
  CHECK(joint < 5e-4);
  CHECK(mid < 5e-4);
  CHECK(std::abs(joint - mid) < 0.05 * mid);
}

TEST_CASE("surface contact: the run says which geometry it uses, and the ridge warning is the node spheres' only",
          "[coupling][surface]") {
  const auto lines_of = [](coupling::GrainRodGeometry geometry, bool given) {
    coupling::CaseDef c = grain_on_rigid_rod(geometry, 6, 0.01, 1.0);
    c.grain_rod->geometry_given = given;
    std::string all;
    for (const std::string& line : coupling::resolve_case(c).lines) all += line + "\n";
    return all;
  };
  const std::string surface = lines_of(coupling::GrainRodGeometry::surface, false);
  CHECK_THAT(surface, Catch::Contains("grain-rod geometry \"surface\" (the default)"));
  CHECK_THAT(surface, !Catch::Contains("node spacing"));
  const std::string spheres = lines_of(coupling::GrainRodGeometry::node_spheres, true);
  CHECK_THAT(spheres, Catch::Contains("grain-rod geometry \"node_spheres\""));
  CHECK_THAT(spheres, Catch::Contains("passes between its contact spheres"));
}

TEST_CASE("surface contact: 6.1's rebound converges with the rod's mesh", "[coupling][surface]") {
  // 6.1 elastic on the surface with 10, 20 and 40 quadratic elements: 47.400, 47.488, 47.492 m/s
  // (the node spheres: 44.8, 42.3, 45.7 m/s, and 34.5 at 80; cases/paper/6.1_elastic).
  const auto rebound = [](int elements) {
    coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 4e-3);
    c.grain_rod->geometry = coupling::GrainRodGeometry::surface;
    giraffe::RodDef& rod = c.rods.rods[0];
    rod.nodes = giraffe::straight_nodes(rod.nodes.front(), rod.nodes.back(), elements, rod.element);
    auto sim = coupling::make_simulation(c, true);
    while (sim->time() < 4e-3 - 0.5e-6) sim->advance();
    return sim->world()->particle_snapshot().velocity[0].norm();
  };
  const double v10 = rebound(10), v20 = rebound(20), v40 = rebound(40);
  INFO("rebound speed " << v10 << ", " << v20 << ", " << v40 << " m/s");
  CHECK(std::abs(v20 - v40) < 2e-4 * v40);
  CHECK(std::abs(v10 - v40) < 4e-3 * v40);
  CHECK(std::abs(v10 - v40) > 4.0 * std::abs(v20 - v40));  // converging
}
