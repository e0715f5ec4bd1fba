#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

/// The bounded numbers of the scene format, each declared once: its JSON key, the object it sits in
/// (as docs/scene-format.md names its table), its default, its range and its unit. SceneJson reads
/// and checks with them, Scene.hpp takes its defaults from them, the viewer sets its widgets'
/// ranges from them, and SceneSchemaTest checks docs/scene-format.md against them.
namespace bauvox::schema {

/// One bounded number of the scene format.
struct NumberField {
    /// The table of docs/scene-format.md whose row documents it: "volumes[i]", "render", "camera",
    /// "light", "material" (the row is the first one naming the key in backticks).
    std::string_view object;
    /// The JSON key.
    std::string_view key;
    /// The value a scene gets without the key; NaN where the default is derived (see the docs).
    double defaultValue;
    /// Allowed values: [min, max], or (min, max] when minExclusive.
    double min;
    double max;
    bool minExclusive;
    bool integer;
    /// Unit of the value ("m", "1/m", "degrees"); empty for plain numbers.
    std::string_view unit;
    /// When > 0, the value is 0 (automatic) or at least this: a step of 1e-12 m would ask for
    /// billions of samples per ray and is refused, not silently clamped.
    double smallestNonZero = 0;

    /// True if @p v is allowed.
    constexpr bool allows(double v) const noexcept {
        if (!((minExclusive ? v > min : v >= min) && v <= max)) return false;
        return smallestNonZero <= 0 || v == 0 || v >= smallestNonZero;
    }
};

inline constexpr double kUnbounded = std::numeric_limits<double>::max();
inline constexpr double kDerived = std::numeric_limits<double>::quiet_NaN();
/// The shortest step along a ray a scene may ask for: 1 micrometre (voxels of building scans and
/// simulations are millimetres and up).
inline constexpr double kSmallestStep = 1e-6;

/// Older scenes' step index; read as time.frozen (written as that).
inline constexpr NumberField kTimeStep{"volumes[i]", "time_step", 0, 0, 1'000'000, false, true, ""};
/// The layer's time offset, in its time unit (seconds, or steps where the file gives no times).
inline constexpr NumberField kTimeOffset{"volumes[i].time", "offset", 0, -1e9, 1e9, false, false, ""};
/// Default: none, the layer follows the scene's time line.
inline constexpr NumberField kFrozenStep{"volumes[i].time", "frozen", kDerived, 0, 1'000'000, false, true, ""};
/// The scene's current time, in each layer's time unit.
inline constexpr NumberField kTimeCurrent{"time", "current", 0, -1e9, 1e9, false, false, ""};
inline constexpr NumberField kMaxHits{"volumes[i]", "max_hits", 8, 1, 64, false, true, ""};
/// Default: automatic, the brightest line along each axis reaches the top of the value range (resolveLayer).
inline constexpr NumberField kAccumulationScale{"volumes[i]", "scale", kDerived, 0, kUnbounded, true, false, "1/m"};
/// 0: the layer's smallest voxel spacing.
inline constexpr NumberField kCloudReferenceStep{"volumes[i]", "reference_step", 0, 0, 1e6, false, false, "m", kSmallestStep};
inline constexpr NumberField kFovY{"camera", "fov_y_deg", 45, 1, 170, false, false, "degrees"};
inline constexpr NumberField kLightAmbient{"light", "ambient", 0.3, 0, 1, false, false, ""};
inline constexpr NumberField kLightDiffuse{"light", "diffuse", 0.7, 0, 1, false, false, ""};
inline constexpr NumberField kRenderWidth{"render", "size", 640, 1, 16384, false, true, "pixels"};
inline constexpr NumberField kRenderHeight{"render", "size", 480, 1, 16384, false, true, "pixels"};
/// 0: half the smallest voxel spacing of the visible layers.
inline constexpr NumberField kRenderStep{"render", "step", 0, 0, 1e6, false, false, "m", kSmallestStep};
/// The GPU memory budget of brick pools (GlRenderer::setGpuMemoryBudget); derived: the driver's report.
inline constexpr NumberField kRenderGpuMemory{"render", "gpu_memory_mb", kDerived, 1, 16'777'216, false, true, "MiB"};
// The animation (`bauvox animate`). Durations and times are seconds of video.
inline constexpr NumberField kAnimationFps{"animation", "fps", 25, 1, 240, false, true, "frames/s"};
/// Either this or frames; duration x fps must be a whole number of frames.
inline constexpr NumberField kAnimationDuration{"animation", "duration", kDerived, 0, 86400, true, false, "s"};
inline constexpr NumberField kAnimationFrames{"animation", "frames", kDerived, 1, 1'000'000, false, true, ""};
/// The video time of a keyframe or of an action's start and end.
inline constexpr NumberField kKeyframeTime{"animation", "at", kDerived, 0, 86400, false, false, "s"};
// Materials (surfaces and the model's material). Their defaults differ between the two (Scene.hpp),
// so only the ranges are shared.
inline constexpr NumberField kMaterialOpacity{"material", "opacity", kDerived, 0, 1, false, false, ""};
inline constexpr NumberField kMaterialAmbient{"material", "ambient", kDerived, 0, 1, false, false, ""};
inline constexpr NumberField kMaterialDiffuse{"material", "diffuse", kDerived, 0, 1, false, false, ""};
inline constexpr NumberField kMaterialSpecular{"material", "specular", kDerived, 0, 1, false, false, ""};
inline constexpr NumberField kMaterialShininess{"material", "shininess", kDerived, 1, 1024, false, false, ""};
// Contours (iso-lines on a layer's cross-sections and boundary surfaces).
/// Levels are base + k * step (the contour layer's data units, base any number); step has no default.
inline constexpr NumberField kContourStep{"volumes[i].contours", "step", kDerived, 0, kUnbounded, true, false, ""};
inline constexpr NumberField kContourWidth{"volumes[i].contours", "width_px", 1.5, 0, 20, true, false, "pixels"};
/// The most levels a contour step may put across the contour layer's value range.
inline constexpr double kMaxContourLevels = 1000;

/// Every field above (the docs test walks them).
inline constexpr std::array<const NumberField*, 25> kNumberFields{
    &kTimeStep,    &kTimeOffset,      &kFrozenStep,        &kTimeCurrent,    &kMaxHits,         &kAccumulationScale, &kCloudReferenceStep, &kFovY,
    &kLightAmbient, &kLightDiffuse,   &kRenderWidth,       &kRenderHeight,       &kRenderStep,        &kRenderGpuMemory,
    &kMaterialOpacity, &kMaterialAmbient, &kMaterialDiffuse, &kMaterialSpecular, &kMaterialShininess,
    &kAnimationFps, &kAnimationDuration, &kAnimationFrames, &kKeyframeTime,
    &kContourStep, &kContourWidth,
};

}  // namespace bauvox::schema
