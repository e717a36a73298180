#include "io/scene_checks.hpp"

#include <algorithm>
#include <cstdio>

#include "psy/cell_grid.hpp"
#include "io/json_input.hpp"
#include "psy/walls.hpp"

namespace io {

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * fraction);
  return buf;
}

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

void law_warnings(const psy::ContactLawDef& law, const std::string& pointer,
                  std::vector<std::string>& out) {
  const auto check = [&](double mu, double xi, const std::string& at) {
    if (mu > 1.0)
      out.push_back(at + "/friction = " + number(mu) +
                    ": a friction coefficient above 1 (dry contacts: 0.1 to 1); a grain sticks "
                    "against any tangential push");
    if (xi > 1.0)
      out.push_back(at + "/damping_ratio = " + number(xi) +
                    ": above 1 (critical damping, Eq. 10): contacts end without rebound, and the "
                    "dashpot's own explicit stability limit is a step below 2 m / c");
  };
  check(law.friction, law.damping_ratio, pointer);
  for (std::size_t k = 0; k < law.pairs.size(); ++k)
    check(law.pairs[k].friction, law.pairs[k].damping_ratio, pointer + "/pairs/" + std::to_string(k));
}

}  // namespace

std::string particle_pointer(std::size_t i, std::size_t listed) {
  if (i < listed) return "/particles/list/" + std::to_string(i);
  return "/particles/generate (generated grain " + std::to_string(i - listed) + ")";
}

void refuse_initial_overlaps(const psy::SceneDef& scene, std::size_t listed, const std::string& file) {
  const std::vector<psy::ParticleDef>& p = scene.particles;
  if (p.empty()) return;
  std::vector<psy::Vec3> x(p.size());
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    x[i] = p[i].position;
    r_max = std::max(r_max, p[i].radius);
  }
  // Grain pairs: an overlapping pair is closer than r_i + r_j <= 2 r_max.
  psy::CellGrid grid;
  grid.build(x, 2.0 * r_max);
  for (std::size_t i = 0; i < p.size(); ++i) {
    grid.for_each_candidate(x[i], [&](std::uint32_t j) {
      if (j <= i) return;
      const double overlap = p[i].radius + p[j].radius - (x[j] - x[i]).norm();
      const double r_small = std::min(p[i].radius, p[j].radius);
      if (overlap > kMaxInitialOverlap * r_small)
        throw CaseError(file, particle_pointer(i, listed),
                        "overlaps " + particle_pointer(j, listed) + " by " + percent(overlap / r_small) +
                            " of the smaller radius at t = 0 (at most " + percent(kMaxInitialOverlap) +
                            ": the Hertz energy of a deeper overlap throws the grains apart)");
    });
  }
  const std::vector<psy::PlaneWall> planes = expand_walls(scene.walls);
  for (const psy::PlaneWall& w : planes)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double overlap = p[i].radius - plane_distance(w, x[i], 0.0);
      if (overlap > kMaxInitialOverlap * p[i].radius)
        throw CaseError(file, particle_pointer(i, listed),
                        "overlaps the wall /walls/" + std::to_string(w.source) + " by " +
                            percent(overlap / p[i].radius) + " of its radius at t = 0 (at most " +
                            percent(kMaxInitialOverlap) + (overlap > p[i].radius ? "; its centre is behind the wall" : "") +
                            ")");
    }
}

std::vector<std::string> scene_warnings(const psy::SceneDef& scene) {
  std::vector<std::string> out;
  for (const psy::MaterialDef& m : scene.materials) {
    const double nu = m.poisson_ratio;
    const double contact = 1.0 / (1.0 - nu * nu), shear = 1.0 / (2.0 * (1.0 + nu));
    if (contact > 10.0)
      out.push_back("/materials/" + pointer_token(m.name) + "/nu = " + number(nu) +
                    ": near -1, the contact modulus E / (1 - nu^2) is " + number(contact) +
                    " E and the shear modulus E / (2 (1 + nu)) " + number(shear) +
                    " E (dt \"auto\" shrinks with them)");
  }
  law_warnings(scene.grain_grain, "/contact/grain_grain", out);
  law_warnings(scene.grain_wall, "/contact/grain_wall", out);
  return out;
}

}  // namespace io
