#pragma once
// Random sequential addition (RSA) of non-overlapping spheres in a box region (GenerateDef).
#include <cstddef>
#include <functional>
#include <vector>

#include "psy/scene_def.hpp"

namespace psy {

// Radii are drawn first (normal(mean, std) truncated at +-truncate_sigmas, or constant), until
// `count` particles or until their volume reaches packing_fraction x region volume; they are
// then placed largest first at uniformly random positions fully inside the region, each
// rejected while it overlaps an earlier one. Deterministic for a given seed on every platform
// (splitmix64 + Box-Muller, no std:: distributions). Throws std::invalid_argument when a sphere
// finds no room in 10^5 tries (RSA jams near a solid fraction of 0.38). The overlap test uses a
// dense cell grid over the region: O(1) per try, O(N) for N spheres away from jamming.
// `progress(placed, total)` (if given) is called every kGenerationProgressEvery spheres.
using GenerationProgress = std::function<void(std::size_t placed, std::size_t total)>;
inline constexpr std::size_t kGenerationProgressEvery = std::size_t{1} << 16;
std::vector<ParticleDef> generate_particles(const GenerateDef& g, const GenerationProgress& progress = {});

}  // namespace psy
