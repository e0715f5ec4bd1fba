#pragma once

#include <array>
#include <cstddef>
#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/TimeLine.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// Where in the value range a boundary surface lies when the scene gives no threshold.
inline constexpr double kAutomaticSurfaceFraction = 0.5;
/// The same for the opaque surface of the transparent-opaque boundary (above the transparent one).
inline constexpr double kAutomaticOpaqueSurfaceFraction = 0.75;

/// What a scene layer means once its volume is loaded: every default the scene leaves open,
/// decided once here for the headless renderer, the viewer and the probe alike (docs/scene-format.md
/// says the same rules).
struct ResolvedLayer {
    /// The layer's own time: the scene's current time + its offset, or its frozen step's time (its
    /// unit: `timeUnit`).
    double time = 0.0;
    TimeUnit timeUnit = TimeUnit::Step;
    /// Frozen at a step (it ignores the scene's time).
    bool frozen = false;
    /// The time step shown (< the volume's step count); with linear interpolation the earlier of
    /// the two blended steps (sampleTime).
    std::size_t timeStep = 0;
    /// The step blended in with weight timeBlend (== timeStep and 0 when nothing is blended): the
    /// renderers sample (1 - timeBlend) * timeStep + timeBlend * blendStep.
    std::size_t blendStep = 0;
    double timeBlend = 0.0;
    /// The transfer function's domain, lo < hi: the layer's value_range, else the data range of
    /// the step (widened to lo + 1 when constant; blending, the two steps' ranges blended with the
    /// same weight, so the colours change smoothly), else [0, 1] (a step without data).
    std::array<double, 2> valueRange{0.0, 1.0};
    /// The boundary threshold (data units): the layer's, else kAutomaticSurfaceFraction of the range.
    double surfaceThreshold = 0.5;
    /// The opaque threshold: the layer's, else kAutomaticOpaqueSurfaceFraction of the range.
    double opaqueSurfaceThreshold = 0.75;
    /// Local -> building of the volume before the layer's own transform: the control points'
    /// estimate when the layer has them, else the file's.
    glm::dmat4 placement{1.0};
    /// Local -> building as drawn: layer.transform * placement.
    glm::dmat4 localToBuilding{1.0};
    /// The accumulation scale (1/m): the layer's, else (accumulation layers) the scale at which, along
    /// each of the layer's axes, the brightest grid line (its largest integral, building metres)
    /// reaches at least the top of the value range; 1 / the box diagonal when the data hold no
    /// positive integral. So an accumulation shows its strongest feature in full colour whether the
    /// data fill the box (a room's air) or are sparse (georadar reflections).
    double accumulationScale = 1.0;
    bool accumulationScaleAutomatic = false;
    /// The cross-section planes in the local frame (positions default to the box's middle). A
    /// cross-section layer with no enabled plane gets one through the middle, perpendicular to the
    /// box's shortest axis (automaticCutAxis says which).
    std::array<bool, 3> cutEnabled{false, false, false};
    glm::dvec3 cutPosition{0.0};
    std::optional<int> automaticCutAxis;
};

/// True when @p layer's mode, with its settings, lights the samples and so needs the volume's
/// gradient (the boundary modes always, a cloud when cloud.lighting), whether or not it is visible:
/// the one rule prepareFrame, the scene loader and the viewer apply (a layer kept only as bricks has
/// no gradient yet, so a lit one is refused).
bool layerNeedsGradient(const VolumeLayer& layer) noexcept;

/// The surface and opaque-surface thresholds of @p layer over the transfer-function domain
/// @p valueRange: its own, else kAutomaticSurfaceFraction / kAutomaticOpaqueSurfaceFraction of it.
std::array<double, 2> resolveSurfaceThresholds(const VolumeLayer& layer, const std::array<double, 2>& valueRange);

/// Resolves @p layer over its loaded @p volume at the scene time @p sceneTime. @p registeredPlacement
/// is the local -> building transform its control points determine (nullopt: the layer has none,
/// the file's own applies). A frozen step past the volume's last is held at the last (the scene
/// loader refuses such scenes; a viewer edit may still ask for one).
ResolvedLayer resolveLayer(const VolumeLayer& layer, const Volume& volume,
                           const std::optional<glm::dmat4>& registeredPlacement = std::nullopt,
                           const SceneTime& sceneTime = {});

/// resolveLayer for a layer kept only as bricks: one step (frozen or not, step 0 is shown), its
/// value range and line sums from the bricks (BrickedVolume::valueRange, largestLineSums).
ResolvedLayer resolveLayer(const VolumeLayer& layer, const BrickedVolume& bricks,
                           const std::optional<glm::dmat4>& registeredPlacement = std::nullopt,
                           const SceneTime& sceneTime = {});

/// The resolution of scene layer @p index of @p data (its placement from data.placements, the time
/// from data.scene.time), dense or kept only as bricks.
ResolvedLayer resolveLayer(const SceneData& data, std::size_t index);

}  // namespace bauvox
