#pragma once
// The automatic Verlet skin (internal; World uses it when the case gives no /neighbor/skin).
//
// A larger skin s lists more pairs, each tested every step by the pair stage, and lets the
// list live longer: it is rebuilt once the fastest grain has moved s/2, i.e. every
// T(s) = s / (2 u) steps for a largest displacement u per step. The cost per step, in units of
// one listed pair's test in the pair stage, is modelled as
//   E(s) = P(s) + [c_grain N + c_plane N W + c_cand K(s) + c_pair P(s)] / T(s)
//   P(s) = P0 ((d + s) / (d + s0))^3   listed pairs (within d + s, d = max(2 r_mean, cut-off))
//   K(s) = K0 ((h + s) / (h + s0))^3   the build's distance tests (cells of edge h + s,
//                                      h = max(2 r_max, cut-off))
// with P0 and K0 counted on the list built with skin s0, N grains and W planes. The skin is the
// minimiser of E over 64 geometric steps in [0.1, 1] r_mean (a skin beyond the mean radius
// lists more than half again the pairs of contact), so the choice depends on counts and
// displacements only: the same on every machine and for every thread count.
//
// The constants are measured costs of psy's stages on the project's machine (serial; the
// bench's 10k bed settled, in stored and in random order, NeighborList::build timed over 40
// builds and the pair stage over 400 steps at skins 0.5-5 mm, and the build's passes timed on
// the falling lattice): a listed pair's test in the pair stage 5-6 ns; per build, a grain
// 55-60 ns (grid, binning, its half stencil's loop set-up, row, positions kept), a grain-plane
// 3 ns (wall candidates), a distance test 1.4-2 ns, a listed pair 14-20 ns (counting sort, row
// order, history carried over, pair state). Only their ratios matter.
#include <cstddef>
#include <string>

namespace psy::detail {

inline constexpr double skin_cost_grain = 11.0;
inline constexpr double skin_cost_plane = 0.6;
inline constexpr double skin_cost_candidate = 0.3;
inline constexpr double skin_cost_pair = 3.0;
inline constexpr double skin_min_radii = 0.1, skin_max_radii = 1.0;  // bounds / r_mean

struct SkinCounts {
  std::size_t grains = 0, planes = 0;
  double r_mean = 0.0, r_max = 0.0, near_field_cutoff = 0.0;  // [m]
  double skin = 0.0;                                          // s0 of the counted list [m]
  std::size_t pairs = 0, candidates = 0;                      // P0, K0
  double displacement = 0.0;  // u, the largest displacement of a grain per step [m]
};

// E(s) above.
double skin_cost(const SkinCounts& c, double s);
// The minimiser of E over the 64 skins r_mean 10^(-1 + k/63), k = 0..63 (the smaller on a tie).
double choose_skin(const SkinCounts& c);

}  // namespace psy::detail
