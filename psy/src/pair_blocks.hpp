#pragma once
// Owner-computes partition of the pair list for threads (internal to psy; world.cpp runs it).
// Thread t owns the particles of block t, a contiguous range of slots (after the spatial
// order, reorder.cpp, a compact piece of space), chosen so that every block's rows hold about
// the same number of pairs. A pair whose particles lie in one block is evaluated by its owner
// and its loads go straight to both particles (Newton's third law, no atomics). A pair whose
// second particle lies in a later block (the halo: rows are ascending, so it closes its row)
// is evaluated first, by any thread, into a small table; afterwards each owner adds the halo
// loads of its own particles.
//
// Summation order: the serial loop adds to each particle its pairs in ascending pair index.
// For a particle of block t these are, in that order: its halo pairs as the second particle
// (rows of earlier blocks), its in-block pairs as the second, then as the first, and last its
// halo pairs as the first (the tail of its row). The owner adds them in exactly this order, so
// every load is the same to the bit for any number of threads (one thread: no halo).
#include <cstdint>
#include <vector>

#include "psy/neighbor_list.hpp"
#include "psy/vec.hpp"

namespace psy::detail {

struct PairBlocks {
  int threads = 0;  // 0: to be built for the current list
  std::vector<std::uint32_t> block_begin;  // threads + 1: block t is [block_begin[t], [t + 1])
  std::vector<std::uint32_t> pair_begin;   // threads + 1: its rows' pairs, likewise
  std::vector<std::uint32_t> halo;  // halo pairs, ascending (hence grouped by block of first)
  std::vector<std::uint32_t> halo_begin;  // threads + 1: halo slots of pairs with first in block t
  std::vector<std::uint32_t> incoming;  // halo slots by second particle, ascending within each
  std::vector<std::uint32_t> incoming_begin;  // threads + 1: slots with second in block t
  // Loads of the halo pairs, per slot: force on first [N], moments on first and on second
  // [N m], non-elastic part of the force [N].
  std::vector<Vec3> force, moment_first, moment_second, nonelastic;

  void build(const NeighborList& list, std::size_t particles, int threads);
  void clear() { threads = 0; }
};

}  // namespace psy::detail
