#include "psy/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace psy {

namespace {

struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

std::vector<double> draw_radii(const GenerateDef& g, SplitMix64& rng) {
  if (!(g.radius_mean > 0.0)) throw std::invalid_argument("psy: generate needs radius mean > 0");
  const Vec3 size = g.region_max - g.region_min;
  const double target_volume = g.packing_fraction * size.prod();
  std::vector<double> radii;
  double volume = 0.0;
  while (g.count > 0 ? static_cast<int>(radii.size()) < g.count : volume < target_volume) {
    double r = g.radius_mean;
    if (g.radius_std > 0.0) {
      double z;
      do z = rng.normal();
      while (std::abs(z) > g.truncate_sigmas);
      r = g.radius_mean + g.radius_std * z;
    }
    if (!(r > 0.0)) continue;
    radii.push_back(r);
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());
  return radii;
}

}  // namespace

std::vector<ParticleDef> generate_particles(const GenerateDef& g) {
  if (g.count <= 0 && !(g.packing_fraction > 0.0))
    throw std::invalid_argument("psy: generate needs a count or a packing fraction");
  SplitMix64 rng{g.seed};
  const std::vector<double> radii = draw_radii(g, rng);
  if (radii.empty()) return {};
  const double h = 2.0 * radii.front();  // cell edge: any overlapping pair is in adjacent cells
  auto key = [&](const Vec3& x) {
    const Eigen::Vector3i c = ((x - g.region_min) / h).array().floor().cast<int>();
    return (static_cast<std::int64_t>(c[0]) * 1000003 + c[1]) * 1000003 + c[2];
  };
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  std::vector<ParticleDef> out;
  out.reserve(radii.size());
  for (double r : radii) {
    const Vec3 lo = g.region_min + Vec3::Constant(r), span = g.region_max - g.region_min -
                                                           Vec3::Constant(2.0 * r);
    if ((span.array() < 0.0).any())
      throw std::invalid_argument("the region is smaller than a particle of radius " + std::to_string(r) + " m");
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec3 x = lo + Vec3(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(span);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const auto it = cells.find(key(x + h * Vec3(dx, dy, dz)));
            if (it == cells.end()) continue;
            for (int k : it->second) {
              const double s = r + out[k].radius;
              if ((out[k].position - x).squaredNorm() < s * s) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      cells[key(x)].push_back(static_cast<int>(out.size()));
      out.push_back({x, g.velocity, Vec3::Zero(), r, g.material});
      placed = true;
    }
    if (!placed)
      throw std::invalid_argument("no room for particle " + std::to_string(out.size()) + " of " +
                                  std::to_string(radii.size()) + " after 10^5 tries (random sequential "
                                  "addition jams near a solid fraction of 0.38: enlarge the region or "
                                  "lower the count)");
  }
  return out;
}

}  // namespace psy
