#include "psy/domain/slabs.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace psy::domain {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

int Slabs::owner(double c) const {
  // the last cut <= c (cuts[0] = -inf); a NaN coordinate goes to rank 0
  const auto it = std::upper_bound(cuts.begin() + 1, cuts.end() - 1, c);
  return static_cast<int>(it - cuts.begin()) - 1;
}

std::pair<int, int> Slabs::within(double c, double reach) const {
  return {owner(c - reach), owner(c + reach)};
}

int longest_axis(std::span<const Vec3> x) {
  if (x.empty()) return 0;
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  return axis;
}

Slabs balanced_slabs(std::span<const Vec3> x, int ranks) {
  Slabs s;
  s.axis = longest_axis(x);
  std::vector<double> c(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) c[k] = x[k][s.axis];
  std::sort(c.begin(), c.end());
  s.cuts.assign(ranks + 1, 0.0);
  s.cuts.front() = -inf, s.cuts.back() = inf;
  for (int r = 1; r < ranks; ++r) {
    const std::size_t q = c.size() * r / ranks;
    s.cuts[r] = c.empty() ? 0.0 : c[std::min(q, c.size() - 1)];
  }
  return s;
}

std::vector<double> cuts_from_histogram(std::span<const std::int64_t> counts, double lo, double hi, int ranks) {
  std::vector<double> cuts(ranks + 1, lo);
  cuts.front() = -inf, cuts.back() = inf;
  const std::int64_t total = std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
  const double h = (hi - lo) / static_cast<double>(counts.size());
  std::int64_t below = 0;
  std::size_t b = 0;
  for (int r = 1; r < ranks; ++r) {
    const std::int64_t want = total * r / ranks;
    while (b < counts.size() && below + counts[b] <= want) below += counts[b++];
    // the edge nearer to the wanted count
    const bool next = b < counts.size() && want - below > below + counts[b] - want;
    cuts[r] = lo + h * static_cast<double>(b + (next ? 1 : 0));
    cuts[r] = std::max(cuts[r], cuts[r - 1] == -inf ? cuts[r] : cuts[r - 1]);
  }
  return cuts;
}

double imbalance(std::span<const std::int64_t> load) {
  const std::int64_t total = std::accumulate(load.begin(), load.end(), std::int64_t{0});
  if (total == 0 || load.empty()) return 0.0;
  const double mean = static_cast<double>(total) / static_cast<double>(load.size());
  return static_cast<double>(*std::max_element(load.begin(), load.end())) / mean;
}

}  // namespace psy::domain
