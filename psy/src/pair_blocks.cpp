#include "pair_blocks.hpp"

#include <algorithm>

namespace psy::detail {

void PairBlocks::build(const NeighborList& list, std::size_t particles, int nt) {
  const std::size_t np = list.size();
  threads = nt;
  block_begin.assign(nt + 1, static_cast<std::uint32_t>(particles));
  pair_begin.assign(nt + 1, static_cast<std::uint32_t>(np));
  block_begin[0] = pair_begin[0] = 0;
  // Block t starts at the first particle whose row starts at or after pair np t / nt.
  for (int t = 1; t < nt; ++t) {
    const std::size_t target = np * t / nt;
    std::size_t lo = block_begin[t - 1], hi = particles;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (list.row_begin(mid) < target) lo = mid + 1; else hi = mid;
    }
    block_begin[t] = static_cast<std::uint32_t>(lo);
    pair_begin[t] = list.row_begin(lo);
  }
  halo.clear();
  halo_begin.assign(nt + 1, 0);
  const std::uint32_t* second = list.seconds().data();
  for (int t = 0; t < nt; ++t) {
    const std::uint32_t end = block_begin[t + 1];
    for (std::uint32_t k = pair_begin[t]; k < pair_begin[t + 1]; ++k)
      if (second[k] >= end) halo.push_back(k);
    halo_begin[t + 1] = static_cast<std::uint32_t>(halo.size());
  }
  incoming.resize(halo.size());
  for (std::size_t s = 0; s < halo.size(); ++s) incoming[s] = static_cast<std::uint32_t>(s);
  std::stable_sort(incoming.begin(), incoming.end(), [&](std::uint32_t a, std::uint32_t b) {
    return second[halo[a]] < second[halo[b]];
  });
  incoming_begin.assign(nt + 1, static_cast<std::uint32_t>(halo.size()));
  for (int t = 0; t < nt; ++t)
    incoming_begin[t] = static_cast<std::uint32_t>(
        std::partition_point(incoming.begin(), incoming.end(),
                             [&](std::uint32_t s) { return second[halo[s]] < block_begin[t]; }) -
        incoming.begin());
  force.resize(halo.size());
  moment_first.resize(halo.size());
  moment_second.resize(halo.size());
  nonelastic.resize(halo.size());
}

}  // namespace psy::detail
