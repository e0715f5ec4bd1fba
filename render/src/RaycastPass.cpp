#include "RaycastPass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include <glm/common.hpp>

#include "RaycastProgram.hpp"
#include "ShaderInterface.hpp"
#include "bauvox/core/Error.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

/// std140 mirror of `Layer` in shaders/raycast/layers.glsl. std140 puts a mat4 on 64 bytes and
/// every vec4/ivec4 on 16, in declaration order; the offsets below are the shader's.
struct GlLayer {
    glm::mat4 buildingToIndex;
    glm::mat4 buildingToLocal;
    glm::mat4 normalMatrix;
    glm::vec4 dims;
    glm::vec4 valueMap;
    glm::ivec4 info;
    glm::ivec4 conditionRange;
    glm::vec4 subsetMin, subsetMax;
    glm::vec4 cutPosition;
    glm::ivec4 cutEnabled;
    glm::vec4 thresholds;
    glm::vec4 surfaceColour, surfaceTerms;
    glm::vec4 opaqueColour, opaqueTerms;
    glm::vec4 time;
    glm::mat4 indexToBuilding;
    glm::vec4 bricks;
    glm::ivec4 pages;
    glm::vec4 contourLevels;
    glm::vec4 contourColour;
};
static_assert(offsetof(GlLayer, buildingToIndex) == 0);
static_assert(offsetof(GlLayer, buildingToLocal) == 64);
static_assert(offsetof(GlLayer, normalMatrix) == 128);
static_assert(offsetof(GlLayer, dims) == 192);
static_assert(offsetof(GlLayer, valueMap) == 208);
static_assert(offsetof(GlLayer, info) == 224);
static_assert(offsetof(GlLayer, conditionRange) == 240);
static_assert(offsetof(GlLayer, subsetMin) == 256);
static_assert(offsetof(GlLayer, subsetMax) == 272);
static_assert(offsetof(GlLayer, cutPosition) == 288);
static_assert(offsetof(GlLayer, cutEnabled) == 304);
static_assert(offsetof(GlLayer, thresholds) == 320);
static_assert(offsetof(GlLayer, surfaceColour) == 336);
static_assert(offsetof(GlLayer, surfaceTerms) == 352);
static_assert(offsetof(GlLayer, opaqueColour) == 368);
static_assert(offsetof(GlLayer, opaqueTerms) == 384);
static_assert(offsetof(GlLayer, time) == 400);
static_assert(offsetof(GlLayer, indexToBuilding) == 416);
static_assert(offsetof(GlLayer, bricks) == 480);
static_assert(offsetof(GlLayer, pages) == 496);
static_assert(offsetof(GlLayer, contourLevels) == 512);
static_assert(offsetof(GlLayer, contourColour) == 528);
static_assert(sizeof(GlLayer) == 544, "an array of Layer has a stride of 544 bytes in std140");

/// std140 mirror of ClipBlock in shaders/raycast/masks.glsl.
struct GlClip {
    glm::vec4 planes[kMaxClipPlanes];
    glm::ivec4 planeInfo[kMaxClipPlanes];
    glm::vec4 boxMin, boxMax;
    glm::ivec4 boxInfo;
    glm::ivec4 counts;
};
static_assert(offsetof(GlClip, planes) == 0);
static_assert(offsetof(GlClip, planeInfo) == 16 * kMaxClipPlanes);
static_assert(offsetof(GlClip, boxMin) == 32 * kMaxClipPlanes);
static_assert(offsetof(GlClip, boxMax) == 32 * kMaxClipPlanes + 16);
static_assert(offsetof(GlClip, boxInfo) == 32 * kMaxClipPlanes + 32);
static_assert(offsetof(GlClip, counts) == 32 * kMaxClipPlanes + 48);

/// std140 mirror of `Condition` in shaders/raycast/masks.glsl.
struct GlCondition {
    glm::ivec4 info;
    glm::vec4 range;
};
static_assert(offsetof(GlCondition, info) == 0);
static_assert(offsetof(GlCondition, range) == 16);
static_assert(sizeof(GlCondition) == 32);

/// Cloud layers skip empty space when at least this share of the volume's blocks is transparent
/// under the layer's transfer function; below it the check per sample costs more than it saves
/// (measured on llvmpipe: about a third more time per sample when nothing is skipped).
constexpr double kSkipWorthwhileShare = 0.25;

/// Maximum and minimum layers skip on volumes of at least this many voxels: the blocks that cannot
/// beat a ray's extreme come after it has met the volume's high values, so the saving grows with the
/// length of the rays while the check costs the same per sample. Measured on llvmpipe at 512 x 512
/// (docs/performance.md): 10-15% faster on a 256^3 volume, about 5% on 128^3, 10% slower on the
/// ventilated room's 99 x 79 x 59.
constexpr std::uint64_t kSkipWorthwhileVoxels = 2'000'000;

/// The share of @p tex's blocks that @p layer's transfer table makes fully transparent (the CPU
/// mirror of transparentRange in shaders/raycast/layers.glsl; @p opaqueFrom is the layer's row).
double transparentBlockShare(const VolumeTexture& tex, const LayerSetup& layer, const float* opaqueFrom) {
    if (tex.blockValues.empty()) return 0.0;
    const float scale = 1.0f / (layer.rangeMax - layer.rangeMin);
    std::size_t transparent = 0;
    for (const glm::vec2& range : tex.blockValues) {
        const glm::vec2 x = glm::clamp((range - layer.rangeMin) * scale, 0.0f, 1.0f) * static_cast<float>(kTransferTableSize - 1);
        const int first = static_cast<int>(std::floor(x.x));
        const int last = static_cast<int>(std::ceil(x.y));
        if (opaqueFrom[first] > static_cast<float>(last)) ++transparent;
    }
    return static_cast<double>(transparent) / static_cast<double>(tex.blockValues.size());
}


/// Whether layer @p l skips empty space this frame: where its mode can and, measured, it pays.
bool skipsEmptySpace(const LayerSetup& l, const VolumeTexture& tex, const float* opaqueFrom) {
    // A derived layer's block ranges are those of its grid evaluation, not of the expression between
    // grid points (operands on other grids): they do not bound what a sample can be.
    if (l.derived()) return false;
    // A bricked layer's surface searches leap the bricks their threshold cannot cross in (their
    // page-table ranges; a dense texture keeps no block ranges for the boundary modes).
    switch (traits(l.mode).bounded) {
        case BoundedKernel::SurfaceCrossing:
        case BoundedKernel::OpaqueSurfaceCrossing: return tex.bricked;
        case BoundedKernel::None:
        case BoundedKernel::CutPlanes: break;
    }
    switch (traits(l.mode).unbounded) {
        case UnboundedKernel::TransparentSurfaces: return tex.bricked;
        case UnboundedKernel::None:
        case UnboundedKernel::AlongRay:
        case UnboundedKernel::Cloud: break;
    }
    switch (traits(l.mode).skipping) {
        case EmptySpaceSkipping::None: return false;
        case EmptySpaceSkipping::RunningExtreme: return static_cast<double>(l.dims.x) * l.dims.y * l.dims.z >= static_cast<double>(kSkipWorthwhileVoxels);
        case EmptySpaceSkipping::TransparentBlocks: return transparentBlockShare(tex, l, opaqueFrom) >= kSkipWorthwhileShare;
    }
    return false;
}

}  // namespace

RaycastPass::RaycastPass() {
    programs_.get(generateLayerCode(FrameSetup{}));
    emptyVao_ = gl::createVertexArray();
    GLint units = 0;
    glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
    if (units < shader::kTextureUnitCount) {
        throw Error("the GPU offers " + std::to_string(units) + " fragment texture units; bauvox needs " +
                    std::to_string(shader::kTextureUnitCount) + " for " + std::to_string(kMaxLayers) + " layers");
    }
    layerBlock_ = gl::createBuffer();
    glNamedBufferStorage(layerBlock_.id(), sizeof(GlLayer) * kMaxLayers, nullptr, GL_DYNAMIC_STORAGE_BIT);
    clipBlock_ = gl::createBuffer();
    glNamedBufferStorage(clipBlock_.id(), sizeof(GlClip), nullptr, GL_DYNAMIC_STORAGE_BIT);
    conditionBlock_ = gl::createBuffer();
    glNamedBufferStorage(conditionBlock_.id(), sizeof(GlCondition) * kMaxConditions, nullptr, GL_DYNAMIC_STORAGE_BIT);
    dummyTexture_ = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(dummyTexture_.id(), 1, GL_RGBA16F, 1, 1, 1);
    transferTables_ = gl::createTexture(GL_TEXTURE_1D_ARRAY);  // one table per layer: filtered along the table only
    glTextureStorage2D(transferTables_.id(), 1, GL_RGBA32F, kTransferTableSize, kMaxLayers);
    glTextureParameteri(transferTables_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(transferTables_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(transferTables_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    opaqueFromTables_ = gl::createTexture(GL_TEXTURE_1D_ARRAY);
    glTextureStorage2D(opaqueFromTables_.id(), 1, GL_R32F, kTransferTableSize, kMaxLayers);
    glTextureParameteri(opaqueFromTables_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(opaqueFromTables_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::checkGlError("creating the ray-casting pass");
}

void RaycastPass::uploadClipping(const FrameSetup& frame) {
    GlClip clip{};
    const ClipSetup& c = frame.clipping;
    for (std::size_t p = 0; p < c.planes.size(); ++p) {
        clip.planes[p] = c.planes[p];
        clip.planeInfo[p] = glm::ivec4(c.planeClipsModel[p], 0, 0, 0);
    }
    clip.boxMin = glm::vec4(c.boxMin, 0.0f);
    clip.boxMax = glm::vec4(c.boxMax, 0.0f);
    clip.boxInfo = glm::ivec4(c.boxEnabled ? 1 : 0, c.boxRemovesInside ? 1 : 0, c.boxClipsModel ? 1 : 0, 0);
    clip.counts = glm::ivec4(static_cast<int>(c.planes.size()), 0, 0, 0);
    glNamedBufferSubData(clipBlock_.id(), 0, sizeof(clip), &clip);
    glBindBufferBase(GL_UNIFORM_BUFFER, shader::kBindingClip, clipBlock_.id());
}

void RaycastPass::draw(const FrameSetup& frame, const VolumeTextureCache& textures, const MeshTargets& mesh, bool skipping,
                       bool coarseSkipping) {
    std::array<GlLayer, kMaxLayers> block{};
    std::array<GlCondition, kMaxConditions> conditions{};
    std::vector<glm::vec4> tables(static_cast<std::size_t>(kTransferTableSize * kMaxLayers), glm::vec4(0.0f));
    int conditionCount = 0;
    for (std::size_t i = 0; i < frame.layers.size(); ++i) {
        const LayerSetup& l = frame.layers[i];
        const VolumeTexture& tex = textures.at(l);
        GlLayer& g = block[i];
        g.buildingToIndex = l.buildingToIndex;
        g.buildingToLocal = l.buildingToLocal;
        g.normalMatrix = glm::mat4(l.normalMatrix);
        g.dims = glm::vec4(l.dims, l.cloudReferenceStep);
        g.valueMap = glm::vec4(tex.valueScale, l.rangeMin, 1.0f / (l.rangeMax - l.rangeMin), l.accumulationScale);
        const int flags = (l.drawn ? shader::kLayerDrawn : 0) | (l.cloudLighting ? shader::kLayerLighting : 0) |
                          (l.hasSubset ? shader::kLayerSubset : 0);
        g.info = glm::ivec4(static_cast<int>(l.mode), flags, static_cast<int>(l.clipMask), l.maxHits);
        g.conditionRange = glm::ivec4(conditionCount, static_cast<int>(l.conditions.size()), 0, 0);
        for (const ConditionSetup& c : l.conditions) {
            conditions[static_cast<std::size_t>(conditionCount++)] = {glm::ivec4(c.source, c.passOutside ? 1 : 0, 0, 0),
                                                                      glm::vec4(c.min, c.max, 0.0f, 0.0f)};
        }
        g.subsetMin = glm::vec4(l.subsetMin, 0.0f);
        g.subsetMax = glm::vec4(l.subsetMax, 0.0f);
        g.cutPosition = glm::vec4(l.cutPosition, 0.0f);
        g.cutEnabled = glm::ivec4(l.cutEnabled[0], l.cutEnabled[1], l.cutEnabled[2], 0);
        g.thresholds = glm::vec4(l.surface.threshold, l.opaqueSurface.threshold, 0.0f, 0.0f);
        g.surfaceColour = glm::vec4(l.surface.colour, l.surface.opacity);
        g.surfaceTerms = l.surface.terms;
        g.opaqueColour = glm::vec4(l.opaqueSurface.colour, l.opaqueSurface.opacity);
        g.opaqueTerms = l.opaqueSurface.terms;
        // A single step's texture has no green channel: the weight stays 0 so its samples are exact.
        g.time = glm::vec4(l.blended() ? l.timeBlend : 0.0f, l.timeBack, 0.0f, 0.0f);
        g.indexToBuilding = l.indexToBuilding;
        g.bricks = glm::vec4(tex.poolScale, 0.0f);
        g.pages = tex.stream ? glm::ivec4(tex.pageTexelsPerBrick, tex.feedbackOffset, tex.gridX, tex.gridXY) : glm::ivec4(tex.pageTexelsPerBrick, 0, 0, 0);
        g.contourLevels = glm::vec4(l.contours.base, l.contours.step, l.contours.widthPx, l.contours.spacing);
        g.contourColour = l.contours.colour;
        std::copy(l.transferTable.begin(), l.transferTable.end(), tables.begin() + static_cast<std::ptrdiff_t>(i * kTransferTableSize));
        const auto layerUnit = static_cast<GLuint>(i);
        glBindTextureUnit(shader::kUnitVolumes + layerUnit, tex.texture.id());
        glBindTextureUnit(shader::kUnitGradients + layerUnit, tex.gradient ? tex.gradient.id() : dummyTexture_.id());
        glBindTextureUnit(shader::kUnitBlockRanges + layerUnit, tex.blocks ? tex.blocks.id() : dummyTexture_.id());
    }
    for (std::size_t i = frame.layers.size(); i < static_cast<std::size_t>(kMaxLayers); ++i) {
        glBindTextureUnit(shader::kUnitGradients + static_cast<GLuint>(i), dummyTexture_.id());
        glBindTextureUnit(shader::kUnitBlockRanges + static_cast<GLuint>(i), dummyTexture_.id());
    }
    glNamedBufferSubData(layerBlock_.id(), 0, sizeof(block), block.data());
    glNamedBufferSubData(conditionBlock_.id(), 0, sizeof(conditions), conditions.data());
    glTextureSubImage2D(transferTables_.id(), 0, 0, 0, kTransferTableSize, kMaxLayers, GL_RGBA, GL_FLOAT, tables.data());
    // For empty-space skipping: per entry, the first entry from there on that is not transparent.
    std::vector<float> opaqueFrom(static_cast<std::size_t>(kTransferTableSize * kMaxLayers), static_cast<float>(kTransferTableSize));
    for (std::size_t i = 0; i < frame.layers.size(); ++i) {
        float next = static_cast<float>(kTransferTableSize);
        for (int j = kTransferTableSize - 1; j >= 0; --j) {
            const std::size_t at = i * kTransferTableSize + static_cast<std::size_t>(j);
            if (tables[at].a > 0.0f) next = static_cast<float>(j);
            opaqueFrom[at] = next;
        }
    }
    glTextureSubImage2D(opaqueFromTables_.id(), 0, 0, 0, kTransferTableSize, kMaxLayers, GL_RED, GL_FLOAT, opaqueFrom.data());
    std::vector<bool> skipEmptySpace(frame.layers.size(), false);
    for (std::size_t i = 0; i < frame.layers.size() && skipping; ++i) {
        skipEmptySpace[i] = skipsEmptySpace(frame.layers[i], textures.at(frame.layers[i]), opaqueFrom.data() + i * kTransferTableSize);
    }

    // The pass writes every pixel's depth (gl_FragDepth); the test must be on for the write.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_ALWAYS);
    std::vector<bool> bricked(frame.layers.size(), false), streamed(frame.layers.size(), false);
    std::vector<bool> coarse(frame.layers.size(), false);
    for (std::size_t i = 0; i < frame.layers.size(); ++i) {
        const VolumeTexture& tex = textures.at(frame.layers[i]);
        bricked[i] = tex.bricked;
        streamed[i] = tex.stream != nullptr;
        // The coarse level is a dense texture's (the page table of a bricked one has none yet).
        coarse[i] = coarseSkipping && skipEmptySpace[i] && !tex.bricked && tex.skipLevels > shader::kSkipCoarseLevel;
    }
    const RaycastPassProgram& program = programs_.get(generateLayerCode(frame, skipEmptySpace, bricked, streamed, coarse));
    skippingUsed_ = std::move(skipEmptySpace);
    coarseUsed_ = std::move(coarse);
    glUseProgram(program.id());
    program.setRays(frame.rays, frame.width, frame.height, frame.viewProjection);
    program.setStep(frame.stepSize);
    program.setDetailLevel(frame.detailLevel);
    program.setLighting(frame.lighting);
    glBindBufferBase(GL_UNIFORM_BUFFER, shader::kBindingLayers, layerBlock_.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, shader::kBindingConditions, conditionBlock_.id());
    program.setTranslucentLayers(mesh.translucentLayers);
    glBindTextureUnit(shader::kUnitMeshColour, mesh.colour);
    glBindTextureUnit(shader::kUnitMeshDistance, mesh.distance);
    glBindTextureUnit(shader::kUnitTranslucentColours, mesh.translucentColours);
    glBindTextureUnit(shader::kUnitTranslucentDistances, mesh.translucentDistances);
    glBindTextureUnit(shader::kUnitTransferTables, transferTables_.id());
    glBindTextureUnit(shader::kUnitOpaqueFrom, opaqueFromTables_.id());
    glBindVertexArray(emptyVao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthFunc(GL_LESS);
    glDisable(GL_DEPTH_TEST);
}

}  // namespace bauvox::render
