#include "coupling/initial_overlaps.hpp"

#include <algorithm>
#include <vector>

#include "coupling/auto_parameters.hpp"
#include "coupling/rod_centreline.hpp"
#include "psy/cell_grid.hpp"
#include "io/json_input.hpp"
#include "io/scene_checks.hpp"

namespace coupling {

void refuse_initial_grain_rod_overlaps(const CaseDef& def, const std::string& file) {
  const std::vector<psy::ParticleDef>& p = def.scene.particles;
  if (p.empty() || def.rods.rods.empty()) return;
  const bool surface = !def.grain_rod || def.grain_rod->geometry == GrainRodGeometry::surface;
  std::vector<Vec3> x(p.size());
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    x[i] = p[i].position;
    r_max = std::max(r_max, p[i].radius);
  }
  // Each piece as a ball holding it; the grid's reach covers the largest ball, its rod's radius
  // and the largest grain, so every grain that may touch a piece is a candidate of its centre.
  struct Piece {
    int rod, index;
    ElementCurve curve;
    Ball ball;
    double radius;
  };
  std::vector<Piece> pieces;
  double reach = r_max;
  for (int r = 0; r < static_cast<int>(def.rods.rods.size()); ++r) {
    const giraffe::RodDef& rod = def.rods.rods[static_cast<std::size_t>(r)];
    const double radius = rod_sphere(def.rods, r).radius;
    const int per = rod.element == giraffe::ElementType::linear ? 1 : 2;
    const int n = static_cast<int>(rod.nodes.size());
    const int count = surface ? (n - 1) / per : n;
    for (int k = 0; k < count; ++k) {
      Piece piece{r, k, {}, {}, radius};
      if (surface) {
        piece.curve.count = per + 1;
        for (int a = 0; a <= per; ++a) piece.curve.node[static_cast<std::size_t>(a)] = rod.nodes[static_cast<std::size_t>(per * k + a)];
        piece.ball = enclosing_ball(piece.curve);
      } else {
        piece.ball = {rod.nodes[static_cast<std::size_t>(k)], 0.0};
      }
      reach = std::max(reach, r_max + piece.ball.radius + radius);
      pieces.push_back(piece);
    }
  }
  psy::CellGrid grid;
  grid.build(x, reach);
  for (const Piece& piece : pieces) {
    grid.for_each_candidate(piece.ball.centre, [&](std::uint32_t i) {
      const Vec3 closest = surface ? closest_point(piece.curve, x[i]).c : piece.ball.centre;
      const double distance = (x[i] - closest).norm();
      const double overlap = p[i].radius + piece.radius - distance;
      const double r_small = std::min(p[i].radius, piece.radius);
      if (!(overlap > io::kMaxInitialOverlap * r_small)) return;
      const giraffe::RodDef& rod = def.rods.rods[static_cast<std::size_t>(piece.rod)];
      const std::string inside = distance < piece.radius ? "; its centre is inside the rod"
                                 : distance < p[i].radius ? "; the rod runs through the grain"
                                                          : "";
      throw io::CaseError(
          file, io::particle_pointer(i, def.scene.listed_particles),
          "overlaps /rods/" + std::to_string(piece.rod) + " (\"" + rod.name + "\", " +
              (surface ? "element " : "node ") + std::to_string(piece.index) + ") by " +
              io::percent(overlap / r_small) + " of the smaller radius at t = 0 (at most " +
              io::percent(io::kMaxInitialOverlap) + ", the grain-rod contact being the " +
              (surface ? "rod's surface" : "node spheres") + inside +
              ": the penalty energy of a deeper overlap throws the grain off)");
    });
  }
}

}  // namespace coupling
