#pragma once

#include <cstddef>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Camera.hpp"
#include "bauvox/core/Expression.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/RenderMode.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::render {

/// Most volume layers drawn in one pass.
inline constexpr int kMaxLayers = 8;
/// Entries of each layer's sampled transfer function table.
inline constexpr int kTransferTableSize = 256;
/// Most samples along one ray through one layer; prepareFrame widens the step to stay below it.
inline constexpr int kMaxSamplesPerRay = 16384;
/// Ray distance written where no mesh was hit.
inline constexpr float kNoHit = 1e30f;
/// Most clip planes in a scene.
inline constexpr int kMaxClipPlanes = 6;
/// Translucent surfaces (glazing, x-rayed parts) drawn per pixel, nearest first: the GL mesh pass
/// peels this many depth layers; surfaces further back along the same ray are not drawn (both
/// renderers), the volumes behind them still are.
inline constexpr int kMaxTranslucentLayers = 6;
/// Most conditions over all layers of a frame.
inline constexpr int kMaxConditions = 32;

/// A threshold surface, ready to shade: threshold in data units, material as in core's Material.
struct SurfaceSetup {
    float threshold = 0.5f;
    glm::vec3 colour{0.9f};
    float opacity = 1.0f;
    /// ambient, diffuse, specular, shininess.
    glm::vec4 terms{1.0f, 1.0f, 0.3f, 32.0f};
};

/// Iso-lines on a layer's cross-section and boundary surfaces (core's ContourSettings, resolved).
struct ContourSetup {
    /// The layer whose values are contoured, an index into FrameSetup::layers; -1: no contours.
    int source = -1;
    /// Levels base + k * step, the source's data units (step > 0).
    float base = 0.0f, step = 1.0f;
    /// Line width on screen, pixels.
    float widthPx = 1.5f;
    /// Distance (building metres) of the central differences that give the source's gradient: its
    /// smallest voxel spacing.
    float spacing = 1.0f;
    /// RGBA, blended over the surface colour with its alpha.
    glm::vec4 colour{0.0f, 0.0f, 0.0f, 1.0f};
    bool enabled() const noexcept { return source >= 0; }
};

/// A condition of a layer on another: `source` indexes FrameSetup::layers.
struct ConditionSetup {
    int source = 0;
    float min = 0.0f, max = 1.0f;
    bool passOutside = false;
};

/// The scene's clipping in building coordinates. A plane removes p where dot(n, p) + d > 0.
struct ClipSetup {
    std::vector<glm::vec4> planes;
    std::vector<std::uint8_t> planeClipsModel;
    bool boxEnabled = false;
    glm::vec3 boxMin{0.0f}, boxMax{0.0f};
    bool boxRemovesInside = true;
    bool boxClipsModel = false;

    /// Bit of the clip box in a layer's clip mask (planes use bits 0..kMaxClipPlanes-1).
    static constexpr std::uint32_t kBoxBit = 1u << kMaxClipPlanes;
};

/// The primary ray through each pixel, shared by both renderers. Pixel (x, y) counts from the
/// bottom-left (GL window coordinates); its centre is (x + 0.5, y + 0.5).
struct PixelRays {
    glm::vec3 eye{0.0f};
    glm::vec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};
    float tanHalfFovY = 0.5f;
    float aspect = 1.0f;
    int width = 1, height = 1;

    /// Unit direction of the ray through window position @p fragX, @p fragY (pixel centres at +0.5).
    glm::vec3 direction(float fragX, float fragY) const noexcept;
};

/// Everything a renderer needs about one volume layer, derived once per frame from the scene so
/// the GL and CPU renderers start from identical numbers.
struct LayerSetup {
    std::string name;
    std::shared_ptr<const Volume> volume;
    /// The time step sampled, and (linear interpolation between two steps) the step blended in:
    /// a sample is (1 - timeBlend) * timeStep's + timeBlend * blendStep's (ResolvedLayer).
    std::size_t timeStep = 0;
    std::size_t blendStep = 0;
    float timeBlend = 0.0f;
    /// The step whose gradient lights the layer: the one of the two with the larger weight (a
    /// blended layer's normals are the nearer step's; see docs/modes.md).
    std::size_t gradientStep = 0;
    /// True when two steps are blended (blendStep != timeStep, timeBlend > 0).
    bool blended() const noexcept { return blendStep != timeStep && timeBlend > 0.0f; }
    RenderMode mode = RenderMode::Maximum;
    /// Building position -> continuous grid index (samples at integer indices).
    glm::mat4 buildingToIndex{1.0f};
    /// Grid dimensions as floats; the layer's box in index space is [0, dims - 1].
    glm::vec3 dims{1.0f};
    /// Transfer-function domain in data units: TF(0) at rangeMin, TF(1) at rangeMax (rangeMin < rangeMax).
    float rangeMin = 0.0f, rangeMax = 1.0f;
    /// Accumulation mode: the TF sees accumulationScale * integral(value dt).
    float accumulationScale = 1.0f;
    /// kTransferTableSize RGBA entries, entry i at normalised value i / (size - 1). For cloud
    /// layers the opacity is already corrected from the reference step to the frame's step.
    std::vector<glm::vec4> transferTable;

    /// False for a layer that is only here because a drawn layer's condition samples it.
    bool drawn = true;
    /// Building position -> the volume's local frame (cut planes and subset box live there).
    glm::mat4 buildingToLocal{1.0f};
    /// Index-space gradient -> building-space gradient (the transpose of buildingToIndex's linear part).
    glm::mat3 normalMatrix{1.0f};
    /// The boundary surface (and the transparent one of transparent-opaque boundary).
    SurfaceSetup surface;
    /// The opaque surface of transparent-opaque boundary.
    SurfaceSetup opaqueSurface;
    int maxHits = 8;
    /// Cross-section planes, local frame.
    std::array<bool, 3> cutEnabled{false, false, false};
    glm::vec3 cutPosition{0.0f};
    /// The Min/Max subset, local frame.
    bool hasSubset = false;
    glm::vec3 subsetMin{0.0f}, subsetMax{0.0f};
    bool cloudLighting = true;
    /// How its unbounded contribution combines with the drawn layers after it (the scene's layers below it).
    RgbaOperator rgbaOperator = RgbaOperator::Merge;
    /// Path length the TF opacity refers to in cloud mode, building metres (> 0).
    float cloudReferenceStep = 1.0f;
    std::vector<ConditionSetup> conditions;
    /// Which clips cut this layer: bit p for clip plane p, ClipSetup::kBoxBit for the box.
    std::uint32_t clipMask = 0;
    /// Iso-lines of a layer drawn on this one's cross-section and boundary surfaces.
    ContourSetup contours;
    /// Whether the renderers need the precomputed gradient of this layer (lit modes).
    bool needsGradient = false;

    /// A derived layer: its expression (null for a file layer). Its values are the expression at
    /// the sample's building point, each operand sampled in its own index space; `volume` is the
    /// expression evaluated on its grid (evaluateDerivedLayers), which only its normals come from.
    std::shared_ptr<const Expression> expression;
    /// Per expression->layers entry: the operand's index in FrameSetup::layers.
    std::vector<int> operands;
    /// A derived layer's operands at an earlier step (prev(a, k), rate(a)): expression->layers entry
    /// `layer` k = `stepsBack` steps back is the hidden frame layer `frameLayer`, a copy of that
    /// operand's layer at that step (earlierOf, timeBack).
    struct EarlierOperand {
        std::size_t layer = 0;
        std::size_t stepsBack = 1;
        int frameLayer = 0;
    };
    std::vector<EarlierOperand> earlierOperands;
    /// The frame layer of expression->layers entry @p layer @p stepsBack steps earlier (-1: none).
    int earlierOperand(std::size_t layer, std::size_t stepsBack) const noexcept {
        for (const EarlierOperand& e : earlierOperands) {
            if (e.layer == layer && e.stepsBack == stepsBack) return e.frameLayer;
        }
        return -1;
    }
    /// For such a copy: the frame layer it is an earlier step of (-1 for every other layer), how many
    /// steps back, and the time between that layer's step(s) and this copy's (earlierSample's
    /// timeBack, the layer's time unit); NaN when the layer has no step that far back (prev and
    /// rate are no data then).
    int earlierOf = -1;
    std::size_t stepsEarlier = 0;
    float timeBack = 0.0f;
    /// Continuous grid index -> building position (the inverse of buildingToIndex).
    glm::mat4 indexToBuilding{1.0f};
    bool derived() const noexcept { return expression != nullptr; }

    /// A file layer kept only as bricks (a sparse grid, readVdbBricked; SceneData::bricks, or
    /// drawFromBricks): one time step, drawn from its brick pool on the GPU and sampled through
    /// BrickedVolume::sampleIndex by the CPU reference; `volume` is null then. Lit modes shade it with
    /// the gradient computed from the bricks (computeBrickedGradient).
    std::shared_ptr<const BrickedVolume> bricks;
};

/// The model's own material.
struct MeshMaterial {
    /// ambient, diffuse, specular, shininess.
    glm::vec4 terms{1.0f, 1.0f, 0.0f, 32.0f};
    bool overrideColour = false;
    glm::vec3 colour{0.8f};
};

/// How the mesh is lit.
struct MeshLighting {
    /// Unit direction towards the light (ignored when headlight).
    glm::vec3 towardsLight{0, 0, 1};
    float ambient = 0.3f;
    float diffuse = 0.7f;
    bool headlight = false;
};

/// One frame, ready to draw.
struct FrameSetup {
    int width = 1, height = 1;
    Camera camera;
    /// World -> clip, for rasterising the mesh; consistent with `rays`.
    glm::mat4 viewProjection{1.0f};
    PixelRays rays;
    /// Distance between samples along a ray, building metres.
    float stepSize = 0.01f;
    /// The mip level dense volumes (and their gradients) are sampled at: 0, full detail, except in
    /// the viewer's interactive frames (coarsenForInteraction), whose renderer keeps mip levels
    /// (GlRenderer::setLevelOfDetail). Bricked layers are always sampled at full detail.
    float detailLevel = 0.0f;
    glm::vec3 background{1.0f};
    MeshLighting lighting;
    MeshMaterial meshMaterial;
    ClipSetup clipping;
    Compositing compositing = Compositing::Merge;
    /// May be null (a scene without a building model).
    std::shared_ptr<const Mesh> mesh;
    /// One flag per mesh part: drawn (1) or hidden (0), from the part and the scene's hidden_parts.
    std::vector<std::uint8_t> partVisible;
    /// One flag per mesh part: x-rayed (1: drawn translucent, opacity at most Mesh::kXrayOpacity)
    /// or as its material says (0), from the scene's xray_parts.
    std::vector<std::uint8_t> partXray;
    /// The visible layers in scene order, then the invisible ones that conditions, contours and
    /// derived layers sample (drawn = false), then the copies of operands at earlier steps (earlierOf).
    std::vector<LayerSetup> layers;
};

/// Derives a frame from a loaded scene at @p width x @p height (0: the scene's render size); a layer
/// kept only as bricks (layerBricks) is drawn from them.
/// Without a scene camera the view frames the model and volumes from the south-west, above.
/// @throws Error if more than kMaxLayers layers are needed (visible plus condition and contour
///         sources, the operands of derived layers and their earlier steps), a derived layer's
///         operand kept only as bricks, more
///         than kMaxClipPlanes planes or kMaxConditions conditions are given, or a condition names
///         an unknown layer.
FrameSetup prepareFrame(const SceneData& scene, int width = 0, int height = 0);

/// Makes layer @p index of @p frame draw @p bricks instead of its volume: grid, placement (the
/// bricks' local -> building) and time step (0, not blended) become the bricks'; mode, transfer
/// function and value range stay as prepared. For frames built in code (a scene's layers kept as
/// bricks are prepared from them by prepareFrame). @throws Error for a derived layer or a
/// frame step too short for the grid (more than kMaxSamplesPerRay samples along its diagonal).
void drawFromBricks(FrameSetup& frame, std::size_t index, std::shared_ptr<const BrickedVolume> bricks);

/// Makes @p frame an interactive preview @p factor (>= 1) times coarser along the rays: the step
/// grows by the factor, the cloud layers' opacity tables are corrected for the longer step (so a
/// cloud keeps its opacity: the same frame as a scene whose step is factor times as long), and the
/// dense volumes are sampled at mip level log2(factor), whose texels average what the longer step
/// would skip over.
void coarsenForInteraction(FrameSetup& frame, int factor);

}  // namespace bauvox::render
