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

}  // namespace psy::detail
