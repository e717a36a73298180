#include "psy/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>

#include "parallel.hpp"

namespace psy {

void NeighborList::build(std::span<const Vec3> x, std::span<const double> radius, double skin,
                         double near_field_cutoff) {
  const std::size_t n = x.size();
  double r_max = 0.0;
  for (double r : radius) r_max = std::max(r_max, r);
  const double reach = std::max(2.0 * r_max, near_field_cutoff) + skin;
  grid_.build(x, reach);

  // Keep the old list for the history carry-over.
  std::swap(old_j_, j_);
  std::swap(old_row_, row_);
  std::swap(old_history_, history_);
  const bool had_rows = old_row_.size() == n + 1;

  row_.assign(n + 1, 0);
  const std::array<int, 3> grid_dims = grid_.dims();
  const int threads = n > detail::min_parallel_items ? omp_get_max_threads() : 1;
  thread_j_.resize(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    // This thread's rows go to tj[0, len); tj keeps its length across builds as capacity.
    std::vector<std::uint32_t>& tj = thread_j_[t];
    std::size_t len = 0;
    const int nx = grid_dims[0], ny = grid_dims[1], nz = grid_dims[2];
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t row_start = len;
      const Vec3 xi = x[i];
      const double ri = radius[i];
      const std::array<int, 3> c = grid_.cell_of(xi);
      for (int cz = std::max(c[2] - 1, 0); cz <= std::min(c[2] + 1, nz - 1); ++cz)
        for (int cy = std::max(c[1] - 1, 0); cy <= std::min(c[1] + 1, ny - 1); ++cy) {
          // The (up to) three cells of a row along x are contiguous in the grid's point list.
          const std::span<const std::uint32_t> head =
              grid_.cell_points(std::max(c[0] - 1, 0), cy, cz);
          const std::span<const std::uint32_t> mid = grid_.cell_points(c[0], cy, cz);
          const std::span<const std::uint32_t> last =
              grid_.cell_points(std::min(c[0] + 1, nx - 1), cy, cz);
          // Only partners j > i are listed, and each cell lists its points ascending: a row
          // whose cells end at or below i holds none (with slots in spatial order, about half
          // the rows: those below and behind i), and is skipped without a distance test.
          std::uint32_t top = 0;
          for (const std::span<const std::uint32_t> cell : {head, mid, last})
            if (!cell.empty()) top = std::max(top, cell.back());
          if (top <= i) continue;
          const std::uint32_t* cand = head.data();
          const std::size_t count = static_cast<std::size_t>(last.data() + last.size() - cand);
          if (len + count > tj.size()) tj.resize(2 * (len + count));
          // Branch-free: every candidate is written, kept when j > i and within reach.
          std::uint32_t* out = tj.data();
          for (std::size_t q = 0; q < count; ++q) {
            const std::uint32_t j = cand[q];
            const double cut = std::max(ri + radius[j], near_field_cutoff) + skin;
            out[len] = j;
            len += (j > i) & ((x[j] - xi).squaredNorm() < cut * cut);
          }
        }
      // Ascending within the row (rows are short: insertion sort).
      std::uint32_t* row = tj.data() + row_start;
      for (std::size_t a = 1; a < len - row_start; ++a)
        for (std::size_t b = a; b > 0 && row[b - 1] > row[b]; --b) std::swap(row[b - 1], row[b]);
      row_[i + 1] = static_cast<std::uint32_t>(len - row_start);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
      i_.resize(row_[n]);
      j_.resize(row_[n]);
      history_.resize(row_[n]);
    }
    // Each thread's rows into place, with the history of every pair that was listed before
    // (old and new rows are both ascending: one merge per row).
    const std::uint32_t first_pair = begin < end ? row_[begin] : 0;
    for (std::size_t i = begin; i < end; ++i) {
      std::uint32_t o = had_rows ? old_row_[i] : 0;
      const std::uint32_t o_end = had_rows ? old_row_[i + 1] : 0;
      for (std::uint32_t p = row_[i]; p < row_[i + 1]; ++p) {
        const std::uint32_t j = tj[p - first_pair];
        i_[p] = static_cast<std::uint32_t>(i);
        j_[p] = j;
        while (o < o_end && old_j_[o] < j) ++o;
        history_[p] = o < o_end && old_j_[o] == j ? old_history_[o] : Vec3::Zero();
      }
    }
  }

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
