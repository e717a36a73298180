#include "psy/generate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <numbers>
#include <stdexcept>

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

// Dense cell grid over the region with cells of at least h per axis (any two overlapping
// spheres are in neighbouring cells), at most 2 N + 64 cells; each cell a linked list of the
// spheres placed in it (head per cell, next per sphere): O(1) per overlap test.
class PlacementGrid {
 public:
  PlacementGrid(const Vec3& lo, const Vec3& hi, double h, std::size_t n) : lo_(lo) {
    const Vec3 size = (hi - lo).cwiseMax(Vec3::Constant(h));
    const double most = 2.0 * static_cast<double>(n) + 64.0;
    const double volume = (size / h).array().ceil().prod();
    if (volume > most) h *= std::cbrt(volume / most) * (1.0 + 1e-9);
    for (int k = 0; k < 3; ++k) {
      dims_[k] = std::max(1, static_cast<int>(std::min(size[k] / h, 1e9)));
      inv_[k] = dims_[k] / size[k];
    }
    while (static_cast<double>(dims_[0]) * dims_[1] * dims_[2] > most)  // rounding
      for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, dims_[k] / 2), inv_[k] = dims_[k] / size[k];
    head_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], -1);
    next_.reserve(n);
  }

  void add(const Vec3& x) {
    const std::size_t c = index(cell(x));
    next_.push_back(head_[c]);
    head_[c] = static_cast<int>(next_.size()) - 1;
  }

  // f(k) for every sphere k in the 3x3x3 cells around x until f returns false; false then.
  template <class F>
  bool all_of_near(const Vec3& x, F&& f) const {
    const std::array<int, 3> c = cell(x);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        for (int xx = std::max(c[0] - 1, 0); xx <= std::min(c[0] + 1, dims_[0] - 1); ++xx)
          for (int k = head_[index({xx, y, z})]; k >= 0; k = next_[static_cast<std::size_t>(k)])
            if (!f(k)) return false;
    return true;
  }

 private:
  std::array<int, 3> cell(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(std::clamp((x[k] - lo_[k]) * inv_[k], 0.0, 1e9)), 0, dims_[k] - 1);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }

  Vec3 lo_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 inv_ = Vec3::Ones();  // cells per metre along each axis
  std::vector<int> head_, next_;
};

}  // namespace

std::vector<ParticleDef> generate_particles(const GenerateDef& g, const GenerationProgress& progress) {
  if (g.count <= 0 && !(g.packing_fraction > 0.0))
    throw std::invalid_argument("psy: generate needs a count or a packing fraction");
  SplitMix64 rng{g.seed};
  const std::vector<double> radii = draw_radii(g, rng);
  if (radii.empty()) return {};
  // cell edge 2 r_max: any overlapping pair is in neighbouring cells
  PlacementGrid grid(g.region_min, g.region_max, 2.0 * radii.front(), radii.size());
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
      const bool free = grid.all_of_near(x, [&](int k) {
        const double s = r + out[static_cast<std::size_t>(k)].radius;
        return !((out[static_cast<std::size_t>(k)].position - x).squaredNorm() < s * s);
      });
      if (!free) continue;
      grid.add(x);
      out.push_back({x, g.velocity, Vec3::Zero(), r, g.material});
      placed = true;
    }
    if (!placed)
      throw std::invalid_argument("no room for particle " + std::to_string(out.size()) + " of " +
                                  std::to_string(radii.size()) + " after 10^5 tries (random sequential "
                                  "addition jams near a solid fraction of 0.38: enlarge the region or "
                                  "lower the count)");
    if (progress && out.size() % kGenerationProgressEvery == 0) progress(out.size(), radii.size());
  }
  return out;
}

}  // namespace psy
