#pragma once

#include <cstdint>
#include <vector>

#include "bauvox/render/FrameSetup.hpp"

namespace bauvox::render {

/// How many volume samples the ray caster takes for @p frame when each pixel's ray ends at
/// @p distances (top row first, as GlRenderer::readDistances() returns them): for every drawn
/// layer, the samples covering its segment up to the ray's end. An upper bound on the work:
/// samples skipped by early ray termination, conditions or clipping are counted too.
std::uint64_t countRaySamples(const FrameSetup& frame, const std::vector<float>& distances);

}  // namespace bauvox::render
