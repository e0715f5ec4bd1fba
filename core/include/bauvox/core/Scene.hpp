#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/core/Animation.hpp"
#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Camera.hpp"
#include "bauvox/core/LayerRegistration.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/RenderMode.hpp"
#include "bauvox/core/RgbaOperator.hpp"
#include "bauvox/core/SceneSchema.hpp"
#include "bauvox/core/TransferFunction.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// Parameters of the accumulation mode.
struct AccumulationSettings {
    /// The transfer function sees scale * (integral of the value along the ray segment, in value x
    /// metres). Unit 1/m; a scale of 1/L shows the mean value over a path of L metres. nullopt:
    /// automatic, so that the brightest line along each axis reaches the top of the value range
    /// (resolveLayer).
    std::optional<double> scale;
    bool operator==(const AccumulationSettings&) const = default;
};

/// How a lit surface reflects the scene's light (Blinn-Phong). Colours and coefficients in [0, 1].
/// Shading: colour * (light.ambient * ambient + light.diffuse * diffuse * max(n.l, 0))
///          + light.diffuse * specular * max(n.h, 0)^shininess.
struct Material {
    glm::dvec3 colour{0.9, 0.9, 0.9};
    /// Opacity of a transparent surface (transparent boundaries); opaque surfaces ignore it.
    double opacity = 1.0;
    double ambient = 1.0;
    double diffuse = 1.0;
    double specular = 0.3;
    /// Blinn-Phong exponent, >= 1.
    double shininess = 32.0;
    bool operator==(const Material&) const = default;
};

/// A threshold surface of the boundary modes: where the value crosses `threshold` (data units).
struct SurfaceSettings {
    /// nullopt: the middle of the layer's value range (three quarters for the opaque surface).
    std::optional<double> threshold;
    Material material;
    bool operator==(const SurfaceSettings&) const = default;
};

/// Iso-lines of a layer drawn on a layer's cross-section and boundary surfaces (VoluViz's contour
/// operator): a line of `widthPx` pixels wherever the contour layer's value crosses a level
/// base + k * step.
struct ContourSettings {
    /// The layer whose values are contoured (sampled at the same building point); empty: the layer
    /// the contours sit on.
    std::string layer;
    /// Distance between levels, the contour layer's data units; > 0.
    double step = 1.0;
    /// The levels are base + k * step for every integer k.
    double base = 0.0;
    /// Line width on screen, pixels.
    double widthPx = schema::kContourWidth.defaultValue;
    /// Line colour, RGBA in [0, 1], blended over the surface's colour with its alpha.
    glm::dvec4 colour{0.0, 0.0, 0.0, 1.0};
    bool operator==(const ContourSettings&) const = default;
};

/// One axis-aligned cut plane of the cross-section mode, in the volume's local frame.
struct CutPlane {
    bool enabled = false;
    /// Local coordinate of the plane along its axis, metres; nullopt: the middle of the box.
    std::optional<double> position;
    bool operator==(const CutPlane&) const = default;
};

/// Parameters of the cloud mode (emission-absorption with gradient lighting).
struct CloudSettings {
    /// Light the samples with the layer's surface material (ambient, diffuse, specular), using the
    /// normalised gradient as normal.
    bool lighting = true;
    /// The path length (building metres) over which a sample's TF opacity applies; opacities are
    /// corrected for the actual step so the picture does not change with it. 0: the layer's
    /// smallest voxel spacing.
    double referenceStep = schema::kCloudReferenceStep.defaultValue;
    bool operator==(const CloudSettings&) const = default;
};

/// A condition between layers: this layer is shown only where layer `layer` has a value in
/// [min, max] (that layer's data units), sampled at the same building point.
struct LayerCondition {
    /// Name of the other layer (it need not be visible).
    std::string layer;
    double min = 0.0;
    double max = 1.0;
    /// What the condition says outside the other layer's box or where it has no data (NaN):
    /// false hides (the default), true shows.
    bool passOutside = false;
    bool operator==(const LayerCondition&) const = default;
};

/// The Min/Max subset of a layer: an axis-aligned box in the volume's local frame (metres).
struct SubsetBox {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    bool operator==(const SubsetBox&) const = default;
};

/// How a layer's value between two of its time steps is found.
enum class TimeInterpolation : std::uint8_t {
    /// The step whose time is closest (the earlier one at a tie).
    Nearest,
    /// The two neighbouring steps blended by where the time lies between theirs.
    Linear,
};

/// The scene's one time line: every layer that is not frozen follows it.
struct SceneTime {
    /// The current time, in each layer's own time unit (seconds where its file gives times, else
    /// the step index); a layer shows the time current + its offset.
    double current = schema::kTimeCurrent.defaultValue;
    TimeInterpolation interpolation = TimeInterpolation::Nearest;
    bool operator==(const SceneTime&) const = default;
};

/// How one layer follows the scene's time line (VoluViz's local time difference and freezing).
struct LayerTime {
    /// Added to the scene's current time (the layer's unit): +5 shows what happened 5 s later.
    double offset = schema::kTimeOffset.defaultValue;
    /// Shown at this step whatever the scene's time (the offset is then ignored); nullopt: follows
    /// the time line.
    std::optional<std::size_t> frozenStep;
    bool operator==(const LayerTime&) const = default;
};

/// One volume layer of a scene: which data, where it sits, and how it is shown.
struct VolumeLayer {
    /// Display name, unique within the scene ("air velocity").
    std::string name;
    /// The volume file (absolute once read from a scene file; written relative to the scene).
    /// Empty for a derived layer.
    std::filesystem::path file;
    /// A derived layer: an expression of other layers (Expression.hpp, docs/scene-format.md)
    /// instead of a file, sampled at each building point; empty for a file layer.
    std::string expression;
    /// A derived layer's grid (its box, sample spacing and the grid its defaults are computed on)
    /// is this layer's; empty: the grid of the first layer the expression reads.
    std::string gridLayer;
    /// Grid, dataset or array within the file; empty means the file's first one.
    std::string grid;
    /// Which time step it shows: the scene's time plus an offset, or a frozen step (resolveLayer).
    LayerTime time;
    bool visible = true;
    RenderMode mode = RenderMode::Maximum;
    /// The data values mapped to the ends of the transfer function; nullopt means the volume's
    /// own value range.
    std::optional<std::array<double, 2>> valueRange;
    TransferFunction transferFunction = TransferFunction::preset("viridis");
    /// Applied after the file's own local -> building transform (the manual "Location"
    /// adjustment). Identity by default.
    glm::dmat4 transform{1.0};
    AccumulationSettings accumulation;
    /// Boundary: its threshold surface (opaque). Transparent boundary: the same surface, composited
    /// with material.opacity. Transparent-opaque boundary: the transparent one of the two.
    SurfaceSettings surface;
    /// Transparent-opaque boundary: the opaque surface.
    SurfaceSettings opaqueSurface;
    /// Transparent boundary (and the transparent part of transparent-opaque): most surfaces shaded per ray.
    int maxHits = static_cast<int>(schema::kMaxHits.defaultValue);
    /// Cross-section: the X, Y and Z cut planes. With none enabled, the layer is cut through the
    /// middle across its shortest axis (resolveLayer).
    std::array<CutPlane, 3> cuts;
    CloudSettings cloud;
    /// How the layer's unbounded contribution (along-ray, transparent surfaces, cloud) is combined
    /// with the composite of the layers below it in the list; bounded hits ignore it (they end rays).
    RgbaOperator rgbaOperator = RgbaOperator::Merge;
    /// Iso-lines drawn on this layer's cross-section and boundary surfaces; nullopt: none.
    std::optional<ContourSettings> contours;
    /// Only this part of the volume is drawn; nullopt: all of it.
    std::optional<SubsetBox> subset;
    /// All must hold for a sample to be shown (AND).
    std::vector<LayerCondition> conditions;
    /// Control points that place the volume: when set, the local -> building transform estimated
    /// from them replaces the file's own; `transform` still applies after it.
    std::optional<LayerRegistration> registration;

    /// True if the layer is an expression of other layers rather than a file.
    bool derived() const noexcept { return !expression.empty(); }

    bool operator==(const VolumeLayer&) const = default;
};

/// The building model of a scene.
struct ModelSettings {
    std::filesystem::path file;
    /// Parts not drawn: matched against each part's id, name or IFC type.
    std::vector<std::string> hiddenParts;
    /// Parts drawn translucent ("x-ray", opacity Mesh::kXrayOpacity) instead of opaque: matched as
    /// hiddenParts are. A part both hidden and x-rayed is hidden.
    std::vector<std::string> xrayParts{};
    /// How the model reflects light; its colour is ignored (the file's colours are kept) unless
    /// `overrideColour` is set. Defaults give plain Lambert shading.
    Material material{{0.8, 0.8, 0.8}, 1.0, 1.0, 1.0, 0.0, 32.0};
    bool overrideColour = false;
    bool operator==(const ModelSettings&) const = default;
};

/// A clip plane: removes the half-space its normal points into, from the model and/or layers.
struct ClipPlane {
    bool enabled = true;
    glm::dvec3 point{0.0};
    /// Points into the removed side; need not be unit, must not be zero.
    glm::dvec3 normal{1.0, 0.0, 0.0};
    /// Cuts the building model (a cutaway view).
    bool clipsModel = true;
    /// Names of the layers it cuts; "*" means every layer.
    std::vector<std::string> layers;
    bool operator==(const ClipPlane&) const = default;
};

/// A clip box (building frame, axis-aligned): removes what is inside it (a cutaway) or outside it.
struct ClipBox {
    bool enabled = true;
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    /// True: removes the inside; false: keeps only the inside.
    bool removeInside = true;
    bool clipsModel = true;
    std::vector<std::string> layers;
    bool operator==(const ClipBox&) const = default;
};

/// Model and layer clipping of a scene.
struct Clipping {
    std::vector<ClipPlane> planes;
    std::optional<ClipBox> box;
    bool operator==(const Clipping&) const = default;
};

/// How the unbounded layers' contributions are combined.
enum class Compositing : std::uint8_t {
    /// Each layer integrated on its own, combined with VoluViz's order-free merge operator.
    Merge,
    /// As Merge, except that cloud layers are composited together sample by sample in depth
    /// order, so overlapping clouds occlude each other.
    Interleaved,
};

/// One directional light (plus ambient) that lights the mesh and, in later modes, the volumes.
struct Light {
    /// Direction from the scene towards the light, building coordinates (need not be unit).
    glm::dvec3 direction{0.4, -0.5, 0.8};
    double ambient = schema::kLightAmbient.defaultValue;
    double diffuse = schema::kLightDiffuse.defaultValue;
    /// When true the light sits at the camera and `direction` is ignored.
    bool headlight = false;
    bool operator==(const Light&) const = default;
};

/// Settings of the whole image.
struct RenderSettings {
    int width = static_cast<int>(schema::kRenderWidth.defaultValue);
    int height = static_cast<int>(schema::kRenderHeight.defaultValue);
    /// Distance between samples along a ray, building metres; 0 means half the smallest voxel
    /// spacing of the visible layers.
    double stepSize = schema::kRenderStep.defaultValue;
    /// Colour where no mesh is hit, RGB in [0, 1].
    glm::dvec3 background{1.0, 1.0, 1.0};
    Compositing compositing = Compositing::Merge;
    /// The GPU memory budget of brick pools in MiB (render.gpu_memory_mb; `--gpu-memory` overrides);
    /// nullopt: what the driver reports (docs/design.md, "Streaming under a GPU memory budget").
    std::optional<int> gpuMemoryMb;
    bool operator==(const RenderSettings&) const = default;
};

/// A scene: the building model, its volume layers, the camera, the light and the render
/// settings. Read from and written to JSON (docs/scene-format.md) by SceneJson.
struct Scene {
    std::string name;
    std::optional<ModelSettings> model;
    std::vector<VolumeLayer> volumes;
    /// nullopt: frame the model (or the volumes) automatically.
    std::optional<Camera> camera;
    Light light;
    Clipping clipping;
    RenderSettings render;
    SceneTime time;
    /// The video `bauvox animate` renders; nullopt: the scene has none.
    std::optional<Animation> animation;

    bool operator==(const Scene&) const = default;
};

/// A scene with its files loaded: what the renderers draw. volumes[i] belongs to
/// scene.volumes[i]; a derived layer's is its expression evaluated on its grid at load time
/// (evaluateDerivedLayers: the source of its defaults and normals, never of its drawn values). Shared pointers to const because the viewer and the renderer share them.
struct SceneData {
    Scene scene;
    std::shared_ptr<const Mesh> mesh;
    /// Null for a layer kept only as bricks (bricks[i]).
    std::vector<std::shared_ptr<const Volume>> volumes;
    /// bricks[i]: scene.volumes[i] kept only as bricks, never densified (a sparse OpenVDB grid,
    /// loadSceneData's rule), volumes[i] being null then; null (or missing) for every other layer.
    /// resolveLayer and prepareFrame read either; layerBricks() says which.
    std::vector<std::shared_ptr<const BrickedVolume>> bricks;
    /// placements[i]: the local -> building transform that scene.volumes[i]'s control points
    /// determine, in place of the file's own; nullopt (or missing) when the layer has none. The
    /// volume's own transform is never overwritten: resolveLayer applies this.
    std::vector<std::optional<glm::dmat4>> placements;
};

/// Layer @p index of @p data when it is kept only as bricks (SceneData::bricks), else null.
inline const BrickedVolume* layerBricks(const SceneData& data, std::size_t index) noexcept {
    return index < data.bricks.size() ? data.bricks[index].get() : nullptr;
}

/// True if a mesh part matches a hidden-part pattern: equal to its id (IFC GlobalId), name, IFC
/// class or storey name.
bool partMatches(const MeshPart& part, const std::string& pattern) noexcept;

/// True if any of @p patterns matches @p part (partMatches): whether a part is hidden by
/// `model.hidden_parts` or x-rayed by `model.xray_parts`.
bool partMatchesAny(const MeshPart& part, const std::vector<std::string>& patterns) noexcept;

/// True if a clip's layer list names @p layerName or "*".
bool clipAppliesToLayer(const std::vector<std::string>& layers, const std::string& layerName) noexcept;

}  // namespace bauvox
