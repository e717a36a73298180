#pragma once
// The pair test of the pair stage (internal to psy): every listed pair's contact state from the
// positions, and the interacting pairs packed into a ContactBatch (contact_batch.hpp) with
// their separations, in list order.
#include <cstddef>
#include <cstdint>

#include "contact_batch.hpp"
#include "psy/vec.hpp"

namespace psy::detail {

// Contact state of listed pairs from positions x and radii r: touching
// (0 < |x_j - x_i|^2 < (r_i + r_j)^2) and within the near field (0 < |x_j - x_i|^2 < near2).
inline constexpr unsigned char pair_interacting = 1, pair_touching = 2;
inline constexpr int pair_state_group = 32;  // pairs at most per collect_pairs call

// The pairs of one group, tested by collect_pairs.
struct PairGroup {
  const std::uint32_t* first;   // first and second particle of pair t < count
  const std::uint32_t* second;
  const std::uint32_t* halo;    // null: the group is pairs k0 + t of the list; else halo[k0 + t]
  std::size_t k0;
  int count;                    // at most pair_state_group
  std::uint32_t second_end;     // pairs with second particle >= this are another pass's (the
                                // halo's): neither kept nor their state touched
};
// Tests the pairs of g: updates their state byte in `state` (by pair index; a pair that stopped
// touching gets a zero `history`) and writes every interacting pair (pair and position in the
// group's list, particles, x_j - x_i and its square) to b from slot c on; returns the next free
// slot. touch > 0: every r_i + r_j equals it (one radius), r is not read. c + g.count <= the
// batch size.
int collect_pairs(const PairGroup& g, const double* __restrict x, const double* __restrict r,
                  double touch, double near2, unsigned char* __restrict state,
                  Vec3* __restrict history, ContactBatch& __restrict b, int c);
// The same in the generic code whatever the CPU (collect_pairs uses AVX-512 where the CPU has
// it; the tests compare the two).
int collect_pairs_generic(const PairGroup& g, const double* __restrict x,
                          const double* __restrict r, double touch, double near2,
                          unsigned char* __restrict state, Vec3* __restrict history,
                          ContactBatch& __restrict b, int c);
// Which code collect_pairs runs on this CPU and why, for the run's report.
const char* collect_pairs_path();

}  // namespace psy::detail
