#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Image.hpp"
#include "bauvox/render/FrameSetup.hpp"

namespace bauvox::render {

/// When a layer is drawn from bricks (docs/design.md, "Bricked volumes", the GL side).
enum class Bricking {
    /// Only volumes that one 3D texture cannot hold (a side beyond GL_MAX_3D_TEXTURE_SIZE); the
    /// rest stay one dense texture, which uploads and samples faster (docs/performance.md).
    WhereNeeded,
    /// Every file layer (for comparisons: the picture is the same either way).
    Always,
};
/// Brick streaming in the last frame: the bricked layers whose bricks exceed the GPU memory budget
/// (GlRenderer::setGpuMemoryBudget) hold only as many bricks as fit; a brick that is not resident
/// is drawn from a stand-in (its mean value; its mean gradient) until it is uploaded after a frame
/// that sampled it (docs/design.md, "Streaming under a GPU memory budget").
struct BrickStreaming {
    /// Layers of the frame drawn streamed (0: everything was resident, the rest is zero too).
    std::size_t layers = 0;
    /// True when the frame sampled no stand-in: its picture is what an unlimited budget draws.
    bool exact = true;
    /// Bricks the frame sampled that were not resident (it drew their stand-ins) / that were.
    std::size_t wanted = 0, used = 0;
    /// Bricks uploaded after the frame (for the next one), and how many of those evicted another
    /// (the least recently used of the slots the frame did not sample).
    std::size_t uploaded = 0, evicted = 0;
    /// Pool slots of the streamed layers, and their bricks that need a slot (a stored value or gradient).
    std::size_t slotCount = 0, bricks = 0;
    /// Non-empty when wanted bricks could not be uploaded because the frame sampled every slot:
    /// "the frame needs at least N bricks of volume ..., the GPU memory budget holds M".
    std::string shortfall;
};

/// GPU time of the two passes of the last frame, in milliseconds (0 when timing is off).
struct PassTimings {
    double meshMs = 0.0;
    double volumeMs = 0.0;
};

/// What the last frame shows under one pixel, from the mesh pass's part-id targets and the
/// distances along the pixel's ray (building metres from the eye; kNoHit where there is none).
struct PixelParts {
    /// Index + 1 in Mesh::parts of the nearest opaque mesh surface; 0 where there is none.
    std::uint32_t opaquePart = 0;
    float opaqueDistance = kNoHit;
    /// Index + 1 of the nearest translucent surface (glazing, an x-rayed part) in front of the
    /// opaque one (the first peeled layer); 0 where there is none.
    std::uint32_t translucentPart = 0;
    float translucentDistance = kNoHit;
    /// The nearest opaque surface, the mesh or a drawn layer's boundary or cut (readDistances).
    float surfaceDistance = kNoHit;

    /// A part a click selects and where along the ray.
    struct Selection {
        std::size_t part = 0;
        float distance = kNoHit;
        bool translucent = false;
    };
    /// What a click on the pixel selects, by ReferenceRenderer::pickPart's rule: the translucent
    /// surface if it lies in front of the surface, else the opaque part if nothing (a layer's
    /// boundary or cut) lies in front of it; nothing otherwise.
    std::optional<Selection> selected() const noexcept {
        if (translucentPart > 0 && translucentDistance < surfaceDistance) return Selection{translucentPart - 1u, translucentDistance, true};
        if (opaquePart > 0 && opaqueDistance <= surfaceDistance) return Selection{opaquePart - 1u, opaqueDistance, false};
        return std::nullopt;
    }
};

/// The last frame's part-id targets, top row first: part index + 1, 0 where there is none.
struct PartIds {
    int width = 0, height = 0;
    /// The nearest opaque mesh surface's part.
    std::vector<std::uint32_t> opaque;
    /// The nearest translucent surface's part in front of it (the first peeled layer).
    std::vector<std::uint32_t> translucent;
};

/// The OpenGL 4.5 renderer. Pass 1 draws the building mesh into an off-screen framebuffer
/// (colour, the eye distance and the part id of each pixel); pass 2 ray-casts the volume layers over it,
/// ending every ray at the mesh. It works in whatever 4.5 core context is current (an
/// EglContext headless, or the viewer's widget) and owns the GPU copies of meshes and volumes,
/// uploading them once and reusing them while the same objects are drawn.
///
/// Not thread-safe; use it on the thread whose context is current, and destroy it while that
/// context is still current.
class GlRenderer {
public:
    /// Compiles the shaders. Precondition: an OpenGL 4.5 core context is current.
    /// @throws Error with the shader log if a program does not build.
    GlRenderer();
    ~GlRenderer();
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    /// Draws @p frame into the renderer's own framebuffer (resized to the frame).
    /// @throws Error on a GL error or if a bricked volume's stored bricks exceed one pool texture.
    void render(const FrameSetup& frame);

    /// Draws only GL rows [@p firstRow, @p firstRow + @p rowCount) of @p frame (row 0 at the
    /// bottom) and leaves the rest of the framebuffer as the previous call left it, so a frame can
    /// be drawn in bands across several calls (the viewer's progressive full-quality frame). The
    /// bands of one frame together give exactly render(frame)'s pixels, provided the frame's size
    /// does not change between them (a new size reallocates the framebuffer).
    void renderRows(const FrameSetup& frame, int firstRow, int rowCount);

    /// Playback: @p next is the frame that will follow (the next time step). The CPU work of its
    /// missing volume textures starts on a worker thread and what is ready is uploaded now, between
    /// frames, so the step change does not stall the frame that shows it. Only the current and the
    /// next frame's steps are kept on the GPU.
    void prefetch(const FrameSetup& next);
    /// Textures the frames found ready ahead (prefetched) and those they had to make themselves.
    std::size_t prefetchHits() const noexcept;
    std::size_t textureMisses() const noexcept;

    /// The last frame's pixels, top row first.
    Image readImage() const;

    /// The last frame's distance of the nearest opaque surface per pixel (the mesh or a bounded
    /// layer's hit; kNoHit where there is none), building metres along each pixel's ray, top row
    /// first. For picking and tests.
    std::vector<float> readDistances() const;

    /// The parts of the last frame under pixel (@p x, @p y), row @p y counted from the top as in
    /// readImage(): one pixel read back from each target (for a click in the viewer).
    /// @throws Error if the pixel lies outside the last frame.
    PixelParts partsAt(int x, int y) const;

    /// The last frame's part-id targets, whole (for tests and debugging pictures).
    PartIds readPartIds() const;

    /// The GL framebuffer name holding the last frame's colour (attachment 0), for blitting.
    unsigned resultFramebuffer() const noexcept;

    /// Empty-space skipping (on by default): maximum and minimum layers leave out blocks of the
    /// volume that cannot beat a ray's running extreme (on volumes of 2 million voxels or more),
    /// cloud layers blocks their transfer function makes transparent (chosen per frame: only when
    /// at least a quarter of the blocks are). The picture is the same either way; off is for
    /// comparisons.
    void setEmptySpaceSkipping(bool enabled) noexcept;
    /// The coarse level of empty-space skipping (off by default): dense layers that skip also leap
    /// cells of 4^3 blocks (32^3 cells) in one step where none of their samples can matter. The
    /// picture is the same either way. Off by default because on llvmpipe the walk per coarse cell
    /// cost more than it saved (docs/performance.md); kept to be measured on a GPU.
    void setCoarseSkipping(bool enabled) noexcept;
    /// Per layer of the last frame: whether its empty-space skipping used the coarse level.
    const std::vector<bool>& lastCoarseSkipping() const noexcept;
    /// Per layer of the last frame: whether it was drawn with empty-space skipping.
    const std::vector<bool>& lastEmptySpaceSkipping() const noexcept;

    /// Which layers are drawn from bricks (WhereNeeded by default); a change uploads every layer anew.
    void setBricking(Bricking bricking);
    /// Coarser mip levels for dense layers (off by default), so frames with FrameSetup::detailLevel
    /// > 0 (the viewer's interactive previews) sample them; they cost 1/7 more GPU memory and
    /// their generation at upload. Off, a detail level is level 0. A change uploads every layer anew.
    void setLevelOfDetail(bool enabled);
    /// True when the current context rasterises in software (Mesa's llvmpipe, softpipe or swrast),
    /// where mip-mapped sampling costs more than the coarser level saves (docs/performance.md).
    bool softwareRasterizer() const;
    /// GL_MAX_3D_TEXTURE_SIZE of the current context: the longest side a dense layer may have.
    int max3dTextureSize() const;
    /// Per layer of the last frame: whether it was drawn from bricks.
    std::vector<bool> lastBricked() const;
    /// GPU bytes of the volume textures the last frame kept resident (dense textures, or brick pools
    /// and page tables, with gradients and block ranges).
    std::uint64_t residentVolumeBytes() const noexcept;

    /// The GPU memory budget of the brick pools, in bytes (0: none). A bricked layer whose pool,
    /// gradient pool and page table exceed what is left of it (layers in frame order) holds only as
    /// many bricks as fit and streams the rest (BrickStreaming); dense textures are not counted.
    /// Default: half the dedicated video memory the driver reports (GL_NVX_gpu_memory_info, or the
    /// free texture memory of GL_ATI_meminfo), none when it reports nothing (llvmpipe). A change
    /// uploads the bricked layers anew.
    void setGpuMemoryBudget(std::uint64_t bytes);
    std::uint64_t gpuMemoryBudget() const noexcept;
    /// The budget the driver's report gives (see setGpuMemoryBudget), 0 when it reports nothing.
    std::uint64_t driverGpuMemoryBudget() const;
    /// The last frame's brick streaming (after render / renderRows: the bricks it wanted are
    /// already uploaded for the next frame).
    const BrickStreaming& lastStreaming() const noexcept;
    /// Draws @p frame again until it samples no stand-in (at most @p maxFrames draws) and returns
    /// the draws it took (1 when nothing streams or everything needed was resident).
    /// @throws Error when the frame needs more bricks at once than the budget holds, or it does not
    /// converge within @p maxFrames.
    int renderExact(const FrameSetup& frame, int maxFrames = 64);

    /// Whether the mesh passes write the part-id targets (on by default; partsAt and readPartIds
    /// need them). Headless renders that never pick turn them off: the id writes are not free
    /// (docs/performance.md, "Part-id targets (picking)").
    void setPartIdsEnabled(bool enabled) noexcept;

    /// Turns GPU timer queries on or off (they make render() wait for the GPU).
    void setTimingEnabled(bool enabled) noexcept;
    PassTimings lastTimings() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Renders @p frame once in a fresh headless context: the path of `bauvox render`.
/// @throws GlUnavailable when no context can be made, Error otherwise.
Image renderHeadless(const FrameSetup& frame);

}  // namespace bauvox::render
