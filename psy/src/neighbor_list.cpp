#include "psy/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>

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
  const int threads = n > detail::min_parallel_items ? omp_get_max_threads() : 1;
  thread_i_.resize(threads);
  thread_j_.resize(threads);
  for (int t = 0; t < threads; ++t) {  // a thread the runtime does not start leaves them empty
    thread_i_[t].clear();
    thread_j_[t].clear();
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    std::vector<std::uint32_t>& ti = thread_i_[t];
    std::vector<std::uint32_t>& tj = thread_j_[t];
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t row_start = tj.size();
      const Vec3 xi = x[i];
      const double ri = radius[i];
      grid_.for_each_candidate(xi, [&](std::uint32_t j) {
        if (j <= i) return;
        const double cut = std::max(ri + radius[j], near_field_cutoff) + skin;
        if ((x[j] - xi).squaredNorm() < cut * cut) tj.push_back(j);
      });
      std::sort(tj.begin() + row_start, tj.end());
      ti.resize(tj.size(), static_cast<std::uint32_t>(i));
      row_[i + 1] = static_cast<std::uint32_t>(tj.size() - row_start);
    }
  }
  for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
  const std::size_t npairs = row_[n];
  i_.resize(npairs);
  j_.resize(npairs);
  history_.resize(npairs);
  // Concatenate the per-thread rows; each thread's rows are contiguous and ascending in i.
  std::size_t offset = 0;
  for (int t = 0; t < threads; ++t) {
    std::copy(thread_i_[t].begin(), thread_i_[t].end(), i_.begin() + offset);
    std::copy(thread_j_[t].begin(), thread_j_[t].end(), j_.begin() + offset);
    offset += thread_j_[t].size();
  }

  // History of pairs that survive the rebuild, found by binary search in the old row.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t p = 0; p < npairs; ++p) {
    history_[p] = Vec3::Zero();
    if (!had_rows) continue;
    const std::uint32_t i = i_[p];
    const auto b = old_j_.begin() + old_row_[i], e = old_j_.begin() + old_row_[i + 1];
    const auto it = std::lower_bound(b, e, j_[p]);
    if (it != e && *it == j_[p]) history_[p] = old_history_[it - old_j_.begin()];
  }

  incoming_indexed_ = false;

  x_at_build_.assign(x.begin(), x.end());
  skin_ = skin;
  ++builds_;
}

void NeighborList::index_incoming() {
  if (incoming_indexed_) return;
  const std::size_t n = row_.size() - 1, npairs = j_.size();
  // Pairs grouped by their second particle, ascending pair index.
  in_row_.assign(n + 1, 0);
  for (std::size_t p = 0; p < npairs; ++p) ++in_row_[j_[p] + 1];
  for (std::size_t i = 0; i < n; ++i) in_row_[i + 1] += in_row_[i];
  in_pairs_.resize(npairs);
  cursor_.assign(in_row_.begin(), in_row_.end() - 1);
  for (std::size_t p = 0; p < npairs; ++p)
    in_pairs_[cursor_[j_[p]]++] = static_cast<std::uint32_t>(p);
  incoming_indexed_ = true;
}

bool NeighborList::needs_rebuild(std::span<const Vec3> x) const {
  if (x_at_build_.size() != x.size()) return true;
  double moved2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    moved2 = std::max(moved2, (x[i] - x_at_build_[i]).squaredNorm());
  return needs_rebuild(moved2, x.size());
}

}  // namespace psy
