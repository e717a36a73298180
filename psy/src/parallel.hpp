#pragma once
// Threading of psy's loops (internal; the cut-off is psy/threading.hpp). Results do not depend
// on it: every loop writes per-item results in a fixed order.
#include <cstddef>

#include <omp.h>

#include "psy/threading.hpp"

namespace psy::detail {

using psy::min_parallel_items;

// body(i) for i in [begin, end): statically scheduled over the threads when the range is long
// enough, otherwise a plain loop. (A region with a false `if` clause is still entered: libgomp
// then forms a team of one and pays a futex system call per region.)
template <class Body>
void parallel_for(std::size_t begin, std::size_t end, Body&& body) {
  if (end - begin > min_parallel_items && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = begin; i < end; ++i) body(i);
  } else {
    for (std::size_t i = begin; i < end; ++i) body(i);
  }
}

// body(c) for the chunks c of [0, items), `chunk` items each (the last may be shorter), on the
// threads when the items are many enough (as parallel_for) however few the chunks: a sum over
// fixed chunks, added in chunk order, is the same for every thread count.
template <class Body>
void parallel_chunks(std::size_t items, std::size_t chunk, Body&& body) {
  const std::size_t chunks = (items + chunk - 1) / chunk;
  if (items > min_parallel_items && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c) body(c);
  } else {
    for (std::size_t c = 0; c < chunks; ++c) body(c);
  }
}

// range(b, e) over consecutive parts of [begin, end), one per thread (as parallel_for). A range
// body that copies the arrays' data pointers into locals first keeps them in registers: in a
// per-item lambda the compiler reloads them after every store through Eigen's SSE types.
template <class Range>
void parallel_ranges(std::size_t begin, std::size_t end, Range&& range) {
  if (end - begin > min_parallel_items && omp_get_max_threads() > 1) {
#pragma omp parallel
    {
      const std::size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
      range(begin + (end - begin) * t / nt, begin + (end - begin) * (t + 1) / nt);
    }
  } else {
    range(begin, end);
  }
}

// The same for a range body returning a value: the largest over the ranges (exact in any order).
template <class Range>
double parallel_ranges_max(std::size_t begin, std::size_t end, Range&& range) {
  if (end - begin > min_parallel_items && omp_get_max_threads() > 1) {
    double result = 0.0;
#pragma omp parallel reduction(max : result)
    {
      const std::size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
      result = range(begin + (end - begin) * t / nt, begin + (end - begin) * (t + 1) / nt);
    }
    return result;
  }
  return range(begin, end);
}

}  // namespace psy::detail
