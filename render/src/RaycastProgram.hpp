#pragma once

#include <string>
#include <vector>

#include "bauvox/render/FrameSetup.hpp"

namespace bauvox::render {

/// The GLSL that raycast.frag's `#pragma bauvox insert layers` becomes for one frame: the two
/// passes over the drawn layers written out layer by layer, each call with literal arguments (layer
/// index, mode, whether masks apply, lighting), so the compiler builds a loop per layer for exactly
/// its mode with constant sampler indices: what VoluViz does by compiling its scene graph to GLSL.
/// Frames with the same configuration give the same text, which keys the renderer's program cache.
///
/// @p skipEmptySpace[k] (missing: false) compiles layer k (cloud, maximum, minimum) with empty-space
/// skipping: a check per sample of the block's value range, which pays off for clouds only where the
/// transfer function leaves enough of the volume transparent, so the renderer decides per frame.
///
/// @p bricked[k] (missing: false): layer k is drawn from a brick pool through its page table
/// (VolumeTexture::bricked), so its samples go through layerIsBricked's branch of the sampling.
/// @p streamed[k] (missing: false): bricked layer k streams (VolumeTexture::stream), so its samples
/// record the bricks they read in the feedback buffer (layerStreams).
///
/// @p coarseSkipping[k] (missing: false; only with skipEmptySpace[k]): layer k's skipping also checks
/// the coarse level of its block ranges (4^3 blocks, shader::kSkipCoarseLevel) and leaps a coarse
/// cell in one step where none of its samples can matter.
std::string generateLayerCode(const FrameSetup& frame, const std::vector<bool>& skipEmptySpace = {},
                              const std::vector<bool>& bricked = {}, const std::vector<bool>& streamed = {},
                              const std::vector<bool>& coarseSkipping = {});

}  // namespace bauvox::render
