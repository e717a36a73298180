#include "psy/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <type_traits>

#include "parallel.hpp"

namespace psy {

namespace {

// f(t, nt) on `threads` threads, or f(0, 1) without a parallel region (see parallel.hpp).
template <class F>
void on_threads(int threads, F&& f) {
  if (threads == 1) {
    f(0, 1);
    return;
  }
#pragma omp parallel num_threads(threads)
  f(omp_get_thread_num(), omp_get_num_threads());
}

// ++counter, atomically where several threads add to the same array.
inline std::uint32_t fetch_increment(std::uint32_t& counter, bool shared) {
  if (!shared) return counter++;
  return std::atomic_ref<std::uint32_t>(counter).fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

// Three passes. (1) Every point against its half stencil: the later points of its own cell and
// the 13 neighbouring cells that come after it in the grid's order (an unordered pair of
// neighbouring cells is visited from exactly one side), read as 5 contiguous runs of the
// points in cell order; each pair within reach is kept as (min id, max id). (2) A counting sort
// of the kept pairs by first particle into the CSR rows. (3) Each row ascending, and the history
// of every pair that was listed before (old and new rows are both ascending: one merge per
// row). The list does not depend on the order the pairs were found in, hence not on threads.
void NeighborList::build(std::span<const Vec3> x, std::span<const double> radius, double skin,
                         double near_field_cutoff, std::span<const unsigned char> asleep) {
  const unsigned char* sleeping = asleep.empty() ? nullptr : asleep.data();
  const std::size_t n = x.size();
  double r_max = 0.0, r_min = n > 0 ? radius[0] : 0.0;
  for (double r : radius) r_max = std::max(r_max, r), r_min = std::min(r_min, r);
  const double reach = std::max(2.0 * r_max, near_field_cutoff) + skin;
  grid_.build(x, reach);
  // One radius (r + r is 2 r exactly): every pair has the cut-off `reach`, no radii are read.
  const bool uniform = r_min == r_max;
  // The points and radii in cell order. The positions go where the build positions are kept:
  // those of the last build are not needed again, and this build's are copied there at the end
  // (at 1M grains the separate copy made psy's peak memory per grain exceed LIGGGHTS').
  const std::span<const std::uint32_t> id = grid_.points_by_cell();
  std::vector<Vec3>& binned_x = x_at_build_;
  binned_x.resize(n);
  binned_r_.resize(uniform ? 0 : n);
  for (std::size_t k = 0; k < n; ++k) binned_x[k] = x[id[k]];
  if (!uniform)
    for (std::size_t k = 0; k < n; ++k) binned_r_[k] = radius[id[k]];

  // Keep the old list for the history carry-over.
  std::swap(old_j_, j_);
  std::swap(old_row_, row_);
  std::swap(old_history_, history_);
  const bool had_rows = old_row_.size() == n + 1;

  const std::array<int, 3> dims = grid_.dims();
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  const int threads = n > detail::min_parallel_items ? omp_get_max_threads() : 1;
  thread_pairs_.resize(threads);
  thread_found_.assign(threads, 0);
  thread_candidates_.assign(threads, 0);
  on_threads(threads, [&](int t, int nt) {
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    // pairs found go to out[0, len); out keeps its length across builds as capacity
    std::vector<std::uint64_t>& out = thread_pairs_[t];
    std::size_t len = 0, candidates = 0;
    // the first cell holding slot `begin`
    std::size_t lo = 0, hi = static_cast<std::size_t>(nx) * ny * nz;
    while (lo + 1 < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (grid_.slot_begin(mid) <= begin) lo = mid; else hi = mid;
    }
    const Vec3* px = binned_x.data();
    const double* pr = binned_r_.data();
    for (std::size_t c = lo; grid_.slot_begin(c) < end; ++c) {
      const int cx = static_cast<int>(c % nx), cy = static_cast<int>(c / nx % ny),
                cz = static_cast<int>(c / nx / ny);
      const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx - 1);
      auto run_of = [&](int y, int z) {
        return std::array<std::uint32_t, 2>{grid_.slot_begin(grid_.cell_index(x0, y, z)),
                                            grid_.slot_begin(grid_.cell_index(x1, y, z) + 1)};
      };
      // Run 0 is the rest of this row of cells (its start depends on the point); then the
      // row above in y and the three rows above in z.
      std::array<std::array<std::uint32_t, 2>, 5> runs;
      runs[0] = {0, grid_.slot_begin(grid_.cell_index(x1, cy, cz) + 1)};
      int nruns = 1;
      if (cy + 1 < ny) runs[nruns++] = run_of(cy + 1, cz);
      if (cz + 1 < nz)
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
          runs[nruns++] = run_of(y, cz + 1);
      std::size_t stencil = 0;
      for (int q = 1; q < nruns; ++q) stencil += runs[q][1] - runs[q][0];
      const std::size_t a_end = std::min<std::size_t>(grid_.slot_begin(c + 1), end);
      for (std::size_t a = std::max<std::size_t>(grid_.slot_begin(c), begin); a < a_end; ++a) {
        runs[0][0] = static_cast<std::uint32_t>(a + 1);
        const std::size_t count = stencil + (runs[0][1] - runs[0][0]);
        candidates += count;
        if (len + count > out.size()) out.resize((len + count) * 5 / 4);  // kept across builds
        std::uint64_t* o = out.data();
        const double ax = px[a].x(), ay = px[a].y(), az = px[a].z();
        const std::uint64_t ia = id[a];
        const bool sleeping_a = sleeping && sleeping[ia];
        // Branch-free: every candidate is written, kept when within reach.
        auto scan = [&](auto one_radius) {
          const double ar = one_radius ? r_max : pr[a];
          for (int q = 0; q < nruns; ++q)
            for (std::uint32_t b = runs[q][0]; b < runs[q][1]; ++b) {
              const double dx = px[b].x() - ax, dy = px[b].y() - ay, dz = px[b].z() - az;
              const double cut =
                  one_radius ? reach : std::max(ar + pr[b], near_field_cutoff) + skin;
              const std::uint64_t ib = id[b];
              o[len] = ia < ib ? ia << 32 | ib : ib << 32 | ia;
              len += (dx * dx + dy * dy + dz * dz < cut * cut) & !(sleeping_a && sleeping[ib]);
            }
        };
        if (uniform) scan(std::true_type{}); else scan(std::false_type{});
      }
    }
    thread_found_[t] = len;
    thread_candidates_[t] = candidates;
  });
  candidates_ = 0;
  for (std::size_t c : thread_candidates_) candidates_ += c;

  row_.assign(n + 1, 0);
  const bool shared = threads > 1;
  on_threads(threads, [&](int t, int nt) {  // (2) row lengths
    for (int b = t; b < threads; b += nt)
      for (std::size_t q = 0; q < thread_found_[b]; ++q)
        fetch_increment(row_[(thread_pairs_[b][q] >> 32) + 1], shared);
  });
  for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
  i_.resize(row_[n]);
  j_.resize(row_[n]);
  history_.resize(row_[n]);
  cursor_.assign(row_.begin(), row_.end() - 1);
  on_threads(threads, [&](int t, int nt) {  // (2) pairs into their rows
    for (int b = t; b < threads; b += nt)
      for (std::size_t q = 0; q < thread_found_[b]; ++q) {
        const std::uint64_t key = thread_pairs_[b][q];
        j_[fetch_increment(cursor_[key >> 32], shared)] = static_cast<std::uint32_t>(key);
      }
  });
  on_threads(threads, [&](int t, int nt) {  // (3)
    for (std::size_t i = n * t / nt, end = n * (t + 1) / nt; i < end; ++i) {
      std::uint32_t* row = j_.data() + row_[i];
      const std::uint32_t len = row_[i + 1] - row_[i];
      for (std::uint32_t a = 1; a < len; ++a)  // rows are short: insertion sort
        for (std::uint32_t b = a; b > 0 && row[b - 1] > row[b]; --b) std::swap(row[b - 1], row[b]);
      std::uint32_t o = had_rows ? old_row_[i] : 0;
      const std::uint32_t o_end = had_rows ? old_row_[i + 1] : 0;
      for (std::uint32_t p = row_[i]; p < row_[i + 1]; ++p) {
        const std::uint32_t j = j_[p];
        i_[p] = static_cast<std::uint32_t>(i);
        while (o < o_end && old_j_[o] < j) ++o;
        history_[p] = o < o_end && old_j_[o] == j ? old_history_[o] : Vec3::Zero();
      }
    }
  });

  x_at_build_.assign(x.begin(), x.end());
  skin_ = skin;
  ++builds_;
}

void NeighborList::renumber(std::span<const std::uint32_t> new_of_old) {
  const std::size_t n = new_of_old.size();
  if (row_.size() != n + 1) return;  // never built for these particles: nothing to keep
  const std::size_t npairs = j_.size();
  // Counting sort of the pairs by their new first particle into the old_* scratch.
  old_row_.assign(n + 1, 0);
  for (std::size_t p = 0; p < npairs; ++p)
    ++old_row_[std::min(new_of_old[i_[p]], new_of_old[j_[p]]) + 1];
  for (std::size_t i = 0; i < n; ++i) old_row_[i + 1] += old_row_[i];
  cursor_.assign(old_row_.begin(), old_row_.end() - 1);
  old_j_.resize(npairs);
  old_history_.resize(npairs);
  for (std::size_t p = 0; p < npairs; ++p) {
    const std::uint32_t a = new_of_old[i_[p]], b = new_of_old[j_[p]];
    const std::uint32_t q = cursor_[std::min(a, b)]++;
    old_j_[q] = std::max(a, b);
    old_history_[q] = a < b ? history_[p] : Vec3(-history_[p]);
  }
  for (std::size_t i = 0; i < n; ++i)  // rows ascending (short: insertion sort)
    for (std::uint32_t a = old_row_[i] + 1; a < old_row_[i + 1]; ++a)
      for (std::uint32_t b = a; b > old_row_[i] && old_j_[b - 1] > old_j_[b]; --b) {
        std::swap(old_j_[b - 1], old_j_[b]);
        std::swap(old_history_[b - 1], old_history_[b]);
      }
  std::swap(row_, old_row_);
  std::swap(j_, old_j_);
  std::swap(history_, old_history_);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t p = row_[i]; p < row_[i + 1]; ++p) i_[p] = static_cast<std::uint32_t>(i);
  std::vector<Vec3> x(x_at_build_.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[new_of_old[i]] = x_at_build_[i];
  x_at_build_.swap(x);
}

bool NeighborList::needs_rebuild(std::span<const Vec3> x) const {
  if (x_at_build_.size() != x.size()) return true;
  double moved2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    moved2 = std::max(moved2, (x[i] - x_at_build_[i]).squaredNorm());
  return needs_rebuild(moved2, x.size());
}

}  // namespace psy
