#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "bauvox/core/Volume.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "gl/Handle.hpp"

namespace bauvox::render {

/// The GPU copy of one time step of a volume, with what the modes that draw it need besides.
struct VolumeTexture {
    std::shared_ptr<const Volume> keepAlive;
    gl::Texture texture;
    /// Multiplies the filtered texel to give the data value (normalised integer formats).
    float valueScale = 1.0f;
    /// The gradient, made when a lit mode first needs it.
    gl::Texture gradient;
    /// The value range of each block of shader::kSkipBlock^3 cells, made when a mode that can skip
    /// empty space first needs it (see blockRanges in VolumeTextureCache.cpp).
    gl::Texture blocks;
    /// The same ranges on the CPU (to decide whether skipping pays under a transfer function).
    std::vector<glm::vec2> blockValues;
};

/// The volume textures of the frames being drawn: a frame's layers are uploaded when first seen
/// (with their gradients and block ranges when their modes need them) and dropped when a frame no
/// longer shows them.
class VolumeTextureCache {
public:
    /// Uploads what @p frame needs and drops what it does not. @throws Error when a volume exceeds
    /// the GPU's 3D texture size.
    void sync(const FrameSetup& frame);
    /// The texture of @p layer (after sync of a frame that holds it).
    const VolumeTexture& at(const LayerSetup& layer) const { return textures_.at({layer.volume.get(), layer.timeStep}); }

private:
    std::map<std::pair<const Volume*, std::size_t>, VolumeTexture> textures_;
};

}  // namespace bauvox::render
