#pragma once

#include <cstddef>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/Gradient.hpp"
#include "ShaderInterface.hpp"
#include "gl/Handle.hpp"

namespace bauvox::render {

/// Which voxels a volume texture holds: one time step, or two (blended) in its red and green channels.
struct VolumeTextureKey {
    const Volume* volume = nullptr;
    /// A layer kept only as bricks (LayerSetup::bricks; volume is null).
    const BrickedVolume* bricks = nullptr;
    std::size_t step = 0;
    /// == step for a single step.
    std::size_t blendStep = 0;
    auto operator<=>(const VolumeTextureKey&) const = default;
};

/// The texture key of @p layer: its step, with the blended one while it blends two.
VolumeTextureKey textureKey(const LayerSetup& layer) noexcept;


struct BrickStream;

/// The GPU copy of one time step of a volume (or of the two steps a layer blends, red and green),
/// with what the modes that draw it need besides.
///
/// Bricked (`bricked`): `texture` is the brick pool (the stored bricks of BrickedVolume, 34^3 texels
/// each with their border, in slots x fastest; poolScale: 1 / its size in texels), `gradient` the
/// pool of the gradient's bricks, and `blocks` the page table: pageTexelsPerBrick RGBA32F
/// texels per brick along x (uploadBricked in VolumeTextureCache.cpp; pageEntry in layers.glsl).
struct VolumeTexture {
    std::shared_ptr<const Volume> keepAlive;
    std::shared_ptr<const BrickedVolume> keepBricks;
    /// R: the step's values; blending, RG: the two steps' (the shader blends the filtered pair).
    /// Bricked: the brick pool (R; the two steps' bricks side by side).
    gl::Texture texture;
    /// Multiplies the filtered texel to give the data value (normalised integer formats).
    float valueScale = 1.0f;
    /// The gradient of gradientStep, made when a lit mode first needs it.
    gl::Texture gradient;
    std::size_t gradientStep = 0;
    /// The value range of each block of shader::kSkipBlock^3 cells, made when a mode that can skip
    /// empty space first needs it (see blockRanges in VolumeTextureCache.cpp); for two steps the
    /// union of both steps' ranges (a blend lies between its two values).
    gl::Texture blocks;
    /// The same ranges on the CPU (to decide whether skipping pays under a transfer function).
    /// Bricked: per brick (the union of both steps' ranges when blending).
    std::vector<glm::vec2> blockValues;
    /// Dense: the levels of `blocks` (mip levels; level shader::kSkipCoarseLevel, where present, holds
    /// the ranges of 4^3 blocks for the coarse skipping level). Bricked: 1 (the page table).
    int skipLevels = 1;

    bool bricked = false;
    /// Bricked: the page table's texels as uploaded (kept to add the gradient's entries later).
    std::vector<glm::vec4> pageTable;
    glm::vec3 poolScale{0.0f};
    int pageTexelsPerBrick = shader::kPageTexelsOneStep;
    /// GPU bytes of the value texture (or brick pool) with its block ranges (or page table), and of
    /// the gradient (or its pool).
    std::uint64_t gpuBytes = 0, gradientBytes = 0;
    /// Bricked: the brick pool's bytes alone (gpuBytes adds the page table).
    std::uint64_t valueBytes = 0;
    /// Streamed (a bricked layer over its share of the GPU memory budget): which brick each pool
    /// slot holds, the stand-ins, LRU ages (VolumeTextureCache.cpp); null when every brick is resident.
    std::shared_ptr<BrickStream> stream;
    /// Streamed: the first of this layer's uints in the frame's feedback buffer (two per brick), and
    /// the brick grid's x and x * y (the shader's flat brick index).
    int feedbackOffset = 0, gridX = 0, gridXY = 0;
};

/// The CPU half of a volume texture: everything but the GL calls, so it can be made on a worker
/// thread ahead of the frame that needs it (VolumeTextureCache::prefetch).
struct StagedTexture {
    std::shared_ptr<const Volume> volume;
    VolumeTextureKey key;
    /// Converted or interleaved texels (empty when the step's bytes upload as stored).
    std::vector<std::byte> texels;
    /// A dense texture's gradient (computeGradient).
    std::optional<std::vector<glm::vec3>> gradient;
    /// A bricked texture's gradient (brickGradient, or computeBrickedGradient for bricks alone).
    std::optional<BrickedGradient> brickedGradient;
    std::size_t gradientStep = 0;
    std::optional<std::vector<glm::vec2>> blocks;
    /// Drawn from bricks: the step's (and the blended step's) bricks.
    std::shared_ptr<const BrickedVolume> bricks, blendBricks;
};

/// The volume textures of the frames being drawn: a frame's layers are uploaded when first seen
/// (with their gradients and block ranges when their modes need them) and dropped when a frame no
/// longer shows them.
class VolumeTextureCache {
public:
    VolumeTextureCache();
    ~VolumeTextureCache();
    VolumeTextureCache(const VolumeTextureCache&) = delete;
    VolumeTextureCache& operator=(const VolumeTextureCache&) = delete;

    /// Uploads what @p frame needs (taking what prefetch made ready) and drops what it does not, so
    /// only this frame's steps (and the prefetched next ones) are resident. @throws Error when a
    /// bricked volume's stored bricks do not fit one pool texture, LimitError past the memory cap.
    void sync(const FrameSetup& frame);
    /// Playback: the frame after the one just drawn will be @p next (the next time step). Its
    /// textures' CPU work (conversion, interleaving two steps, gradient, block ranges) starts on a
    /// worker thread; a later call (or the sync of @p next) uploads what is ready, so a step change
    /// costs the frame at most the upload. Keeps at most the current and the next frame's textures.
    void prefetch(const FrameSetup& next);
    /// Textures a sync found ready ahead (uploaded or staged by prefetch) / had to make itself.
    std::size_t aheadHits() const noexcept { return aheadHits_; }
    std::size_t misses() const noexcept { return misses_; }
    /// The texture of @p layer (after sync of a frame that holds it).
    const VolumeTexture& at(const LayerSetup& layer) const { return textures_.at(textureKey(layer)); }
    /// Which volumes go bricked; a change drops every texture (the next sync makes them anew).
    void setBricking(Bricking bricking);
    Bricking bricking() const noexcept { return bricking_; }
    /// Whether dense textures get coarser mip levels (for FrameSetup::detailLevel > 0); a change
    /// drops every texture (the next sync makes them anew).
    void setMipmaps(bool on);
    /// GPU bytes of the resident textures (what the last sync kept).
    std::uint64_t residentBytes() const noexcept;
    /// The budget of the brick pools (0: none); a change drops every bricked texture.
    void setGpuMemoryBudget(std::uint64_t bytes);
    std::uint64_t gpuMemoryBudget() const noexcept { return budget_; }
    /// Before drawing a frame synced with streamed layers: clears their feedback buffer and binds it
    /// (shader::kBindingBrickFeedback).
    void bindFeedback();
    /// After drawing: reads which bricks the frame sampled, uploads the wanted ones (into free or
    /// least-recently-used slots the frame did not sample) and says what happened.
    BrickStreaming collectFeedback();

private:
    /// Whether @p layer goes bricked: kept only as bricks, or by the policy (queries the GL limit once).
    bool bricks(const LayerSetup& layer);
    /// GL_MAX_3D_TEXTURE_SIZE, queried on first use (on the GL thread).
    int maxTextureSize();
    /// Drops every texture and staged job (after a change of how textures are made).
    void dropTextures();
    /// What the bricked textures of @p kept (but @p except) leave of the budget; 0 when there is none.
    std::uint64_t budgetLeft(const std::map<VolumeTextureKey, VolumeTexture>& kept, const VolumeTextureKey* except = nullptr) const;
    Bricking bricking_ = Bricking::WhereNeeded;
    bool mipmaps_ = false;
    int max3dTextureSize_ = 0;
    std::map<VolumeTextureKey, VolumeTexture> textures_;
    /// Uploaded ahead by prefetch, not yet drawn.
    std::map<VolumeTextureKey, VolumeTexture> ahead_;
    /// Being staged on a worker.
    std::map<VolumeTextureKey, std::future<StagedTexture>> pending_;
    std::size_t aheadHits_ = 0, misses_ = 0;
    std::uint64_t budget_ = 0;
    /// The streamed layers' feedback (two uints per brick) and its size in uints.
    gl::Buffer feedback_;
    std::size_t feedbackSize_ = 0, feedbackUsed_ = 0;
    std::uint64_t frameNumber_ = 0;
};

}  // namespace bauvox::render
