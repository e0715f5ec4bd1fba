#include "bauvox/core/LayerResolution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace bauvox {

namespace {

/// The axis (0, 1, 2) along which the volume's box is thinnest, in building metres.
template <class Grid> int shortestAxis(const Grid& volume, const glm::dmat4& localToBuilding) {
    const glm::dmat3 indexToBuilding(localToBuilding * volume.indexToLocal());
    int best = 0;
    double shortest = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        const double n = static_cast<double>(volume.dims()[static_cast<std::size_t>(a)]);
        const double length = glm::length(indexToBuilding[a]) * std::max(n - 1.0, 0.0);
        if (length < shortest) {
            shortest = length;
            best = a;
        }
    }
    return best;
}

/// The automatic accumulation scale of a grid whose largest line sums are @p sums: along every axis
/// of the layer, the brightest grid line (the largest integral of the value, building metres)
/// reaches at least @p top, the top of the value range. So looking along any axis, the strongest
/// feature shows in full colour, whether the data fill the box (a room's air) or are sparse
/// (georadar reflections); looking along a longer axis saturates sooner. 1 / the box diagonal when
/// the data hold no positive integral.
template <class Grid>
double automaticAccumulationScale(const Grid& volume, const std::array<double, 3>& sums, const glm::dmat4& localToBuilding, double top) {
    const glm::dmat3 indexToBuilding(localToBuilding * volume.indexToLocal());
    double weakestAxis = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        const double integral = sums[static_cast<std::size_t>(a)] * glm::length(indexToBuilding[a]);
        if (integral > 0.0 && volume.dims()[static_cast<std::size_t>(a)] > 1) weakestAxis = std::min(weakestAxis, integral);
    }
    if (std::isfinite(weakestAxis) && top > 0.0) return top / weakestAxis;
    const double diagonal = glm::length(indexToBuilding * (glm::dvec3(volume.dims()[0], volume.dims()[1], volume.dims()[2]) - 1.0));
    return diagonal > 0.0 ? 1.0 / diagonal : 1.0;
}

/// What resolveLayer reads of a dense volume: its steps, their ranges and line sums.
struct DenseSteps {
    const Volume& volume;
    TimeUnit unit() const noexcept { return timeUnit(volume); }
    std::size_t count() const noexcept { return volume.timeStepCount(); }
    double time(std::size_t step) const noexcept { return stepTime(volume, step); }
    TimeSample sample(double t, TimeInterpolation interpolation) const noexcept { return sampleTime(volume, t, interpolation); }
    ValueRange range(std::size_t step) const noexcept { return volume.valueRange(step); }
    double accumulationScale(std::size_t step, const glm::dmat4& localToBuilding, double top) const {
        return automaticAccumulationScale(volume, volume.largestLineSums(step), localToBuilding, top);
    }
};

/// The same of a layer kept only as bricks: one step, counted in steps (readVdbBricked reads one
/// grid, never a series), so whatever the scene time, step 0 is shown.
struct BrickedStep {
    const BrickedVolume& volume;
    TimeUnit unit() const noexcept { return TimeUnit::Step; }
    std::size_t count() const noexcept { return 1; }
    double time(std::size_t) const noexcept { return 0.0; }
    TimeSample sample(double, TimeInterpolation) const noexcept { return TimeSample{0, 0, 0.0}; }
    ValueRange range(std::size_t) const noexcept { return volume.valueRange(); }
    double accumulationScale(std::size_t, const glm::dmat4& localToBuilding, double top) const {
        return automaticAccumulationScale(volume, volume.largestLineSums(), localToBuilding, top);
    }
};

}  // namespace

bool layerNeedsGradient(const VolumeLayer& layer) noexcept {
    switch (traits(layer.mode).gradient) {
        case GradientUse::Never: return false;
        case GradientUse::Always: return true;
        case GradientUse::WhenCloudLit: return layer.cloud.lighting;
    }
    return false;
}

std::array<double, 2> resolveSurfaceThresholds(const VolumeLayer& layer, const std::array<double, 2>& valueRange) {
    const double lo = valueRange[0], span = valueRange[1] - valueRange[0];
    return {layer.surface.threshold.value_or(lo + kAutomaticSurfaceFraction * span),
            layer.opaqueSurface.threshold.value_or(lo + kAutomaticOpaqueSurfaceFraction * span)};
}

namespace {

template <class Grid, class Steps>
ResolvedLayer resolveGrid(const VolumeLayer& layer, const Grid& volume, const Steps& steps, const std::optional<glm::dmat4>& registeredPlacement,
                          const SceneTime& sceneTime) {
    ResolvedLayer r;
    r.timeUnit = steps.unit();
    if (layer.time.frozenStep) {
        r.frozen = true;
        r.timeStep = r.blendStep = std::min(*layer.time.frozenStep, steps.count() - 1);
        r.time = steps.time(r.timeStep);
    } else {
        r.time = sceneTime.current + layer.time.offset;
        const TimeSample sample = steps.sample(r.time, sceneTime.interpolation);
        r.timeStep = sample.step;
        r.blendStep = sample.blendStep;
        r.timeBlend = sample.blend;
    }
    const auto stepRange = [&](std::size_t step) -> std::optional<std::array<double, 2>> {
        const ValueRange data = steps.range(step);
        if (!data.valid()) return std::nullopt;
        return std::array<double, 2>{data.min, data.max > data.min ? data.max : data.min + 1.0};
    };
    if (layer.valueRange) {
        r.valueRange = *layer.valueRange;
    } else if (const auto first = stepRange(r.timeStep)) {
        r.valueRange = *first;
        const auto second = r.timeBlend > 0.0 ? stepRange(r.blendStep) : std::nullopt;
        if (second) {
            for (std::size_t k = 0; k < 2; ++k) r.valueRange[k] = (1.0 - r.timeBlend) * (*first)[k] + r.timeBlend * (*second)[k];
        }
    }
    const auto thresholds = resolveSurfaceThresholds(layer, r.valueRange);
    r.surfaceThreshold = thresholds[0];
    r.opaqueSurfaceThreshold = thresholds[1];

    r.placement = registeredPlacement.value_or(volume.localToBuilding());
    r.localToBuilding = layer.transform * r.placement;

    if (layer.accumulation.scale) {
        r.accumulationScale = *layer.accumulation.scale;
    } else {
        // Only accumulation layers pay for the line sums (the scale of other modes is never read).
        r.accumulationScale = 1.0;
        if (traits(layer.mode).uses(kSettingAccumulation)) {
            r.accumulationScale = steps.accumulationScale(r.timeStep, r.localToBuilding, r.valueRange[1]);
            if (r.timeBlend > 0.0) {
                const double next = steps.accumulationScale(r.blendStep, r.localToBuilding, r.valueRange[1]);
                r.accumulationScale = (1.0 - r.timeBlend) * r.accumulationScale + r.timeBlend * next;
            }
        }
        r.accumulationScaleAutomatic = true;
    }

    const Box3 local = volume.localBounds();
    for (int a = 0; a < 3; ++a) {
        const CutPlane& cut = layer.cuts[static_cast<std::size_t>(a)];
        r.cutEnabled[static_cast<std::size_t>(a)] = cut.enabled;
        r.cutPosition[a] = cut.position.value_or(local.center()[a]);
    }
    const bool anyCut = std::any_of(r.cutEnabled.begin(), r.cutEnabled.end(), [](bool on) { return on; });
    if (traits(layer.mode).uses(kSettingCuts) && !anyCut) {
        const int axis = shortestAxis(volume, r.localToBuilding);
        r.cutEnabled[static_cast<std::size_t>(axis)] = true;
        r.cutPosition[axis] = local.center()[axis];
        r.automaticCutAxis = axis;
    }
    return r;
}

}  // namespace

ResolvedLayer resolveLayer(const VolumeLayer& layer, const Volume& volume, const std::optional<glm::dmat4>& registeredPlacement,
                           const SceneTime& sceneTime) {
    return resolveGrid(layer, volume, DenseSteps{volume}, registeredPlacement, sceneTime);
}

ResolvedLayer resolveLayer(const VolumeLayer& layer, const BrickedVolume& bricks, const std::optional<glm::dmat4>& registeredPlacement,
                           const SceneTime& sceneTime) {
    return resolveGrid(layer, bricks, BrickedStep{bricks}, registeredPlacement, sceneTime);
}

ResolvedLayer resolveLayer(const SceneData& data, std::size_t index) {
    const std::optional<glm::dmat4> placement = index < data.placements.size() ? data.placements[index] : std::nullopt;
    if (const BrickedVolume* bricks = layerBricks(data, index)) return resolveLayer(data.scene.volumes[index], *bricks, placement, data.scene.time);
    return resolveLayer(data.scene.volumes[index], *data.volumes[index], placement, data.scene.time);
}

}  // namespace bauvox
