#pragma once
// Verlet pair list with a skin, built from a CellGrid in O(N), and the flat contact-history
// table keyed by pair that lives alongside it.
//
// A pair (i, j), i < j, is listed when |x_i - x_j| < max(r_i + r_j, near-field cut-off) + skin.
// The list stays valid until some particle has moved more than skin/2 since the build (then
// two particles may have closed the skin between them). Polydisperse radii are handled by
// cells of edge 2 r_max + skin and the per-pair test above.
// Pairs are sorted by i then j (a CSR "row" per i), independent of the thread count.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "psy/state_archive.hpp"
#include "psy/cell_grid.hpp"
#include "psy/vec.hpp"

namespace psy {

class NeighborList {
 public:
  // Rebuilds the list around the current positions and carries over, for every pair present
  // before and after, its history vector (zero for new pairs). With `asleep` (one flag per
  // particle), pairs of two flagged particles are left out (sleeping grains, psy/sleep.hpp).
  void build(std::span<const Vec3> x, std::span<const double> radius, double skin,
             double near_field_cutoff, std::span<const unsigned char> asleep = {});

  // The list as given, as if built from `build_positions` with `skin`: CSR rows by first
  // index with ascending seconds, one history per pair (World::import_grains). The next build
  // carries the histories over as after a build.
  void assign(std::vector<std::uint32_t> row, std::vector<std::uint32_t> second,
              std::vector<Vec3> history, std::vector<Vec3> build_positions, double skin,
              long builds);
  // Renames particle i to new_of_old[i] (a permutation): every listed pair and its history
  // stay (a pair whose order flips gets -h: h is the tangential spring of first against
  // second), rows stay ascending, and the next build carries them over as before.
  void renumber(std::span<const std::uint32_t> new_of_old);

  // True when some particle moved more than skin/2 since the last build (or never built).
  bool needs_rebuild(std::span<const Vec3> x) const;
  // The same test from max_i |x_i - x_i(build)|^2 (see drift_positions), for n particles.
  bool needs_rebuild(double max_displacement2, std::size_t n) const {
    return x_at_build_.size() != n || max_displacement2 > 0.25 * skin_ * skin_;
  }
  // Positions at the last build (empty before the first).
  std::span<const Vec3> build_positions() const { return x_at_build_; }

  std::size_t size() const { return j_.size(); }
  double skin() const { return skin_; }  // of the last build [m]
  long builds() const { return builds_; }
  // Distance tests of the last build: the points of its half stencil (see build).
  std::size_t candidates() const { return candidates_; }

  // Pair p joins first(p) < second(p).
  std::uint32_t first(std::size_t p) const { return i_[p]; }
  std::uint32_t second(std::size_t p) const { return j_[p]; }
  std::span<const std::uint32_t> firsts() const { return i_; }
  std::span<const std::uint32_t> seconds() const { return j_; }
  // Pairs with first == i: [row_begin(i), row_begin(i+1)).
  std::uint32_t row_begin(std::size_t i) const { return row_[i]; }

  // Per-pair tangential history h (stick-slip law) [m], zero when the pair is apart.
  std::vector<Vec3>& history() { return history_; }
  const std::vector<Vec3>& history() const { return history_; }

  const CellGrid& grid() const { return grid_; }

  // The pairs, their histories and the build positions (psy/src/checkpoint.cpp); the cell grid
  // is rebuilt at the next build.
  void save_state(psy::StateArchive& out, const std::string& prefix) const;
  void restore_state(const psy::StateArchive& in, const std::string& prefix, std::size_t particles);

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> i_, j_, row_;      // pairs and CSR rows by first index
  std::vector<Vec3> history_;
  std::vector<Vec3> x_at_build_;
  double skin_ = 0.0;
  long builds_ = 0;
  std::size_t candidates_ = 0;
  // scratch reused across builds (no allocation once warm)
  std::vector<double> binned_r_;  // the radii in the grid's cell order (see build)
  std::vector<std::vector<std::uint64_t>> thread_pairs_;  // (first << 32 | second) as found
  std::vector<std::size_t> thread_found_, thread_candidates_;
  std::vector<std::uint32_t> old_j_, old_row_, cursor_;
  std::vector<Vec3> old_history_;
};

}  // namespace psy
