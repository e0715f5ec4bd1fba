#pragma once

#include <vector>

#include "PassPrograms.hpp"
#include "VolumeTextureCache.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "gl/Handle.hpp"

namespace bauvox::render {

/// The ray-casting pass: a full-screen triangle running raycast.frag over the layers of a frame,
/// reading the mesh pass's colour and ray distance. Owns the uniform blocks, the transfer tables
/// and the per-configuration programs, and decides per frame which layers skip empty space.
class RaycastPass {
public:
    /// Creates the buffers and tables and builds the program of the empty configuration, so a
    /// broken shader shows at once. @throws Error (shader log, or too few texture units).
    RaycastPass();

    /// The clip planes and box of @p frame (the mesh pass reads them too).
    void uploadClipping(const FrameSetup& frame);

    /// What the mesh pass leaves for the ray caster: the opaque surface's colour and distance, and
    /// the peeled translucent layers (2D arrays, the first `translucentLayers` of them filled).
    struct MeshTargets {
        GLuint colour = 0, distance = 0;
        GLuint translucentColours = 0, translucentDistances = 0;
        int translucentLayers = 0;
    };

    /// Draws @p frame's layers into the bound framebuffer over the mesh pass's @p mesh targets;
    /// @p skipping allows empty-space skipping where it pays; @p coarseSkipping lets those layers use
    /// the coarse level of their block ranges too.
    void draw(const FrameSetup& frame, const VolumeTextureCache& textures, const MeshTargets& mesh, bool skipping, bool coarseSkipping);

    /// Per layer of the last frame drawn: whether it was compiled with empty-space skipping.
    const std::vector<bool>& lastSkipping() const noexcept { return skippingUsed_; }
    /// Per layer of the last frame drawn: whether its skipping used the coarse level too.
    const std::vector<bool>& lastCoarseSkipping() const noexcept { return coarseUsed_; }

private:
    RaycastProgramCache programs_;
    gl::VertexArray emptyVao_;
    gl::Buffer layerBlock_, clipBlock_, conditionBlock_;
    gl::Texture transferTables_;
    gl::Texture opaqueFromTables_;
    /// Bound to the gradient and block samplers of layers without them (every sampler needs a texture).
    gl::Texture dummyTexture_;
    std::vector<bool> skippingUsed_;
    std::vector<bool> coarseUsed_;
};

}  // namespace bauvox::render
