#pragma once
// The threads that pay for a coupled run's work per step (io::Simulation::threads_that_pay).
#include <cstddef>

#include "giraffe/model_def.hpp"
#include "io/run_loop.hpp"
#include "psy/threading.hpp"

namespace coupling {

/// All of `available` where the grains share psy's loops (io::grain_threads) or the rods
/// give giraffe concurrent work: two or more rods with kThreadedRodElements elements in all
/// (independent components are solved one per thread; a large one is assembled in parallel
/// colours). Otherwise one: a 10-element rod with one grain (6.1) loses time to fork-joins.
io::ThreadChoice threads_that_pay(int available, std::size_t grains, const giraffe::ModelDef& rods);

/// Measured: 6.2 (30 rods, 600 elements) 164 s on one thread, 100 s on two; 6.1 (1 rod, 10
/// elements) gains nothing.
inline constexpr int kThreadedRodElements = 200;

}  // namespace coupling
