#pragma once
// psy's threading policy, public so that a host can decide whether threads pay for a scene.
#include <cstddef>

namespace psy {

/// psy's loops over fewer items than this run on one thread: a fork-join costs microseconds,
/// more than a small system's whole stage. Results never depend on it.
inline constexpr std::size_t min_parallel_items = 2048;

/// Whether `grains` give psy's loops enough work to share between threads: each of two threads
/// gets at least one serial loop's worth.
inline bool grains_pay_for_threads(std::size_t grains) { return grains > 2 * min_parallel_items; }

}  // namespace psy
