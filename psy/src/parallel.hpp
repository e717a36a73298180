#pragma once
// Threading policy of psy's loops (internal). Loops over fewer items than this run on one
// thread: a fork-join costs microseconds, more than a small system's whole stage. Results do
// not depend on it: every loop writes per-item results in a fixed order.
#include <cstddef>

namespace psy::detail {
inline constexpr std::size_t min_parallel_items = 2048;
}
