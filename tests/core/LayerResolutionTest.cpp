#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/LayerResolution.hpp"

using namespace bauvox;

namespace {

/// A float volume of @p dims with spacing @p spacing whose voxel i holds @p value(i).
Volume rampVolume(const Dims3& dims, const glm::dvec3& spacing, float first, float last) {
    Volume v(dims, ScalarType::Float32);
    v.setSpacing(spacing);
    auto values = v.mutableValues<float>();
    for (std::size_t i = 0; i < values.size(); ++i) {
        values[i] = first + (last - first) * static_cast<float>(i) / static_cast<float>(values.size() - 1);
    }
    return v;
}

}  // namespace

TEST(LayerResolution, ValueRangeIsTheLayersElseTheDatasElseUnit) {
    VolumeLayer layer;
    Volume v = rampVolume({4, 3, 2}, glm::dvec3(1.0), 2.0f, 5.0f);
    EXPECT_EQ(resolveLayer(layer, v).valueRange, (std::array<double, 2>{2.0, 5.0}));
    layer.valueRange = std::array<double, 2>{-1.0, 1.0};
    EXPECT_EQ(resolveLayer(layer, v).valueRange, (std::array<double, 2>{-1.0, 1.0}));
    layer.valueRange.reset();
    Volume constant = rampVolume({2, 2, 2}, glm::dvec3(1.0), 2.0f, 2.0f);
    EXPECT_EQ(resolveLayer(layer, constant).valueRange, (std::array<double, 2>{2.0, 3.0})) << "constant data";
    Volume empty({2, 2, 2}, ScalarType::Float32);
    for (float& x : empty.mutableValues<float>()) x = std::nanf("");
    EXPECT_EQ(resolveLayer(layer, empty).valueRange, (std::array<double, 2>{0.0, 1.0})) << "no data at all";
}

TEST(LayerResolution, ValueRangeFollowsWritesToTheVolume) {
    VolumeLayer layer;
    Volume v = rampVolume({2, 2, 2}, glm::dvec3(1.0), 0.0f, 1.0f);
    EXPECT_EQ(resolveLayer(layer, v).valueRange, (std::array<double, 2>{0.0, 1.0}));
    v.mutableValues<float>()[0] = -4.0f;  // the cached range must be forgotten
    EXPECT_EQ(resolveLayer(layer, v).valueRange, (std::array<double, 2>{-4.0, 1.0}));
}

TEST(LayerResolution, AutomaticThresholdsSitAtTheirFractionsOfTheRange) {
    VolumeLayer layer;
    layer.valueRange = std::array<double, 2>{10.0, 20.0};
    Volume v = rampVolume({2, 2, 2}, glm::dvec3(1.0), 0.0f, 1.0f);
    ResolvedLayer r = resolveLayer(layer, v);
    EXPECT_DOUBLE_EQ(r.surfaceThreshold, 10.0 + kAutomaticSurfaceFraction * 10.0);
    EXPECT_DOUBLE_EQ(r.opaqueSurfaceThreshold, 10.0 + kAutomaticOpaqueSurfaceFraction * 10.0);
    layer.surface.threshold = 12.0;
    layer.opaqueSurface.threshold = 19.0;
    r = resolveLayer(layer, v);
    EXPECT_DOUBLE_EQ(r.surfaceThreshold, 12.0);
    EXPECT_DOUBLE_EQ(r.opaqueSurfaceThreshold, 19.0);
    EXPECT_EQ(resolveSurfaceThresholds(layer, {0.0, 1.0}), (std::array<double, 2>{12.0, 19.0}));
}

TEST(LayerResolution, RegistrationReplacesTheFilesPlacementAndTheLayerTransformFollows) {
    Volume v = rampVolume({2, 2, 2}, glm::dvec3(1.0), 0.0f, 1.0f);
    const glm::dmat4 file = glm::translate(glm::dmat4(1.0), glm::dvec3(100.0, 0.0, 0.0));
    v.setLocalToBuilding(file);
    VolumeLayer layer;
    layer.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, 3.0));
    ResolvedLayer r = resolveLayer(layer, v);
    EXPECT_EQ(r.placement, file);
    EXPECT_EQ(r.localToBuilding, layer.transform * file);
    const glm::dmat4 registered = glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
    r = resolveLayer(layer, v, registered);
    EXPECT_EQ(r.placement, registered);
    EXPECT_EQ(r.localToBuilding, layer.transform * registered);
    EXPECT_EQ(v.localToBuilding(), file) << "the volume's own transform is never overwritten";

    SceneData data;
    data.scene.volumes.push_back(layer);
    data.volumes.push_back(std::make_shared<const Volume>(v));
    EXPECT_EQ(resolveLayer(data, 0).placement, file) << "no placements: the file's";
    data.placements.push_back(registered);
    EXPECT_EQ(resolveLayer(data, 0).placement, registered);
}

TEST(LayerResolution, AutomaticAccumulationScaleBringsTheBrightestLineOfEveryAxisToTheTop) {
    // 5 x 3 x 2 samples of 2.0 with spacing (0.5, 1, 2): the largest line integrals are 5 (along x:
    // 5 samples x 2 x 0.5 m), 6 (y) and 8 (z); the weakest axis, x, reaches the top of [0, 4].
    Volume v = rampVolume({5, 3, 2}, glm::dvec3(0.5, 1.0, 2.0), 2.0f, 2.0f);
    EXPECT_EQ(v.largestLineSums(0), (std::array<double, 3>{10.0, 6.0, 4.0}));
    VolumeLayer layer;
    layer.mode = RenderMode::Accumulation;
    layer.valueRange = std::array<double, 2>{0.0, 4.0};
    ResolvedLayer r = resolveLayer(layer, v);
    EXPECT_TRUE(r.accumulationScaleAutomatic);
    EXPECT_NEAR(r.accumulationScale, 4.0 / 5.0, 1e-12);
    // Building metres count: a layer transform that doubles the size halves the scale.
    layer.transform = glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
    EXPECT_NEAR(resolveLayer(layer, v).accumulationScale, 4.0 / 10.0, 1e-12);
    layer.transform = glm::dmat4(1.0);

    // Sparse data: one bright voxel. Along every axis its line is the brightest; x is weakest.
    Volume sparse = rampVolume({5, 3, 2}, glm::dvec3(0.5, 1.0, 2.0), 0.0f, 0.0f);
    sparse.mutableValues<float>()[sparse.linearIndex(2, 1, 1)] = 100.0f;
    EXPECT_EQ(sparse.largestLineSums(0), (std::array<double, 3>{100.0, 100.0, 100.0}));
    EXPECT_NEAR(resolveLayer(layer, sparse).accumulationScale, 4.0 / 50.0, 1e-12);

    // No positive data at all: the mean along the box diagonal (sqrt(12) m).
    Volume zero = rampVolume({5, 3, 2}, glm::dvec3(0.5, 1.0, 2.0), 0.0f, 0.0f);
    EXPECT_NEAR(resolveLayer(layer, zero).accumulationScale, 1.0 / std::sqrt(12.0), 1e-12);

    layer.accumulation.scale = 0.25;
    r = resolveLayer(layer, v);
    EXPECT_FALSE(r.accumulationScaleAutomatic);
    EXPECT_DOUBLE_EQ(r.accumulationScale, 0.25);
}

TEST(LayerResolution, CrossSectionWithoutCutsIsCutAcrossItsThinnestAxis) {
    // 1.5 m x 0.2 m x 0.9 m in the local frame: y is thinnest.
    Volume v = rampVolume({16, 3, 10}, glm::dvec3(0.1, 0.1, 0.1), 0.0f, 1.0f);
    v.setOrigin(glm::dvec3(1.0, 2.0, 3.0));
    VolumeLayer layer;
    layer.mode = RenderMode::CrossSection;
    ResolvedLayer r = resolveLayer(layer, v);
    ASSERT_TRUE(r.automaticCutAxis);
    EXPECT_EQ(*r.automaticCutAxis, 1);
    EXPECT_EQ(r.cutEnabled, (std::array<bool, 3>{false, true, false}));
    EXPECT_NEAR(r.cutPosition.y, 2.1, 1e-12) << "the middle of the box";
    // The thinnest axis is measured in building metres: stretch y by 10 and z becomes thinnest.
    layer.transform = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 10.0, 1.0));
    r = resolveLayer(layer, v);
    ASSERT_TRUE(r.automaticCutAxis);
    EXPECT_EQ(*r.automaticCutAxis, 2);
    // An enabled cut is kept as it is, with the middle as its default position.
    layer.cuts[0] = CutPlane{true, std::nullopt};
    r = resolveLayer(layer, v);
    EXPECT_FALSE(r.automaticCutAxis);
    EXPECT_EQ(r.cutEnabled, (std::array<bool, 3>{true, false, false}));
    EXPECT_NEAR(r.cutPosition.x, 1.75, 1e-12);
    // Other modes get no cut.
    layer.cuts = {};
    layer.mode = RenderMode::Maximum;
    EXPECT_FALSE(resolveLayer(layer, v).automaticCutAxis);
}

namespace {

/// Three constant steps holding 10, 20 and 40, at @p times (empty: index times).
Volume steppedVolume(std::vector<double> times) {
    Volume v({2, 2, 2}, ScalarType::Float32, 3);
    const float values[3] = {10.0f, 20.0f, 40.0f};
    for (std::size_t s = 0; s < 3; ++s) {
        for (float& x : v.mutableValues<float>(s)) x = values[s];
    }
    v.setTimes(std::move(times));
    return v;
}

}  // namespace

TEST(LayerResolution, LayersFollowTheScenesTimeWithTheirOffset) {
    const Volume v = steppedVolume({0.0, 60.0, 120.0});
    VolumeLayer layer;
    SceneTime time{50.0, TimeInterpolation::Nearest};
    ResolvedLayer r = resolveLayer(layer, v, std::nullopt, time);
    EXPECT_EQ(r.timeStep, 1u) << "50 s is nearer to 60 s";
    EXPECT_EQ(r.timeBlend, 0.0);
    EXPECT_EQ(r.timeUnit, TimeUnit::Seconds);
    EXPECT_EQ(r.time, 50.0);
    EXPECT_EQ(r.valueRange, (std::array<double, 2>{20.0, 21.0})) << "the shown step's (constant) range";
    layer.time.offset = 65.0;
    r = resolveLayer(layer, v, std::nullopt, time);
    EXPECT_EQ(r.time, 115.0);
    EXPECT_EQ(r.timeStep, 2u);

    time.interpolation = TimeInterpolation::Linear;
    layer.time.offset = 0.0;
    time.current = 75.0;
    r = resolveLayer(layer, v, std::nullopt, time);
    EXPECT_EQ(r.timeStep, 1u);
    EXPECT_EQ(r.blendStep, 2u);
    EXPECT_DOUBLE_EQ(r.timeBlend, 0.25);
    EXPECT_DOUBLE_EQ(r.valueRange[0], 0.75 * 20.0 + 0.25 * 40.0) << "the two ranges blended with the same weight";
    EXPECT_DOUBLE_EQ(r.surfaceThreshold, r.valueRange[0] + 0.5 * (r.valueRange[1] - r.valueRange[0]));

    time.current = -10.0;
    r = resolveLayer(layer, v, std::nullopt, time);
    EXPECT_EQ(r.timeStep, 0u) << "before the first step: the first";
    EXPECT_EQ(r.timeBlend, 0.0);
    time.current = 500.0;
    r = resolveLayer(layer, v, std::nullopt, time);
    EXPECT_EQ(r.timeStep, 2u) << "after the last: the last";
    EXPECT_EQ(r.timeBlend, 0.0);
}

TEST(LayerResolution, AFrozenLayerIgnoresTheScenesTime) {
    const Volume v = steppedVolume({});
    VolumeLayer layer;
    layer.time.frozenStep = 2;
    layer.time.offset = -7.0;
    const ResolvedLayer r = resolveLayer(layer, v, std::nullopt, SceneTime{0.4, TimeInterpolation::Linear});
    EXPECT_TRUE(r.frozen);
    EXPECT_EQ(r.timeStep, 2u);
    EXPECT_EQ(r.blendStep, 2u);
    EXPECT_EQ(r.timeBlend, 0.0);
    EXPECT_EQ(r.time, 2.0) << "its step's time (the index: no times in the file)";
    EXPECT_EQ(r.timeUnit, TimeUnit::Step);
    layer.time.frozenStep = 9;
    EXPECT_EQ(resolveLayer(layer, v).timeStep, 2u) << "held at the last step";
}

TEST(LayerResolution, SceneDataResolvesAtItsScenesTime) {
    SceneData data;
    data.scene.volumes.emplace_back();
    data.volumes.push_back(std::make_shared<const Volume>(steppedVolume({})));
    data.scene.time = {1.5, TimeInterpolation::Linear};
    const ResolvedLayer r = resolveLayer(data, 0);
    EXPECT_EQ(r.timeStep, 1u);
    EXPECT_EQ(r.blendStep, 2u);
    EXPECT_DOUBLE_EQ(r.timeBlend, 0.5);
}

TEST(LayerNeedsGradient, TheBoundaryModesAlwaysAndACloudOnlyWhenLit) {
    VolumeLayer layer;
    for (const RenderMode mode : {RenderMode::Boundary, RenderMode::TransparentBoundary, RenderMode::TransparentOpaqueBoundary}) {
        layer.mode = mode;
        EXPECT_TRUE(layerNeedsGradient(layer)) << renderModeName(mode);
    }
    for (const RenderMode mode : {RenderMode::Maximum, RenderMode::Minimum, RenderMode::Accumulation, RenderMode::CrossSection}) {
        layer.mode = mode;
        EXPECT_FALSE(layerNeedsGradient(layer)) << renderModeName(mode);
    }
    layer.mode = RenderMode::Cloud;
    layer.cloud.lighting = true;
    EXPECT_TRUE(layerNeedsGradient(layer));
    layer.cloud.lighting = false;
    EXPECT_FALSE(layerNeedsGradient(layer));
    // Hidden or not: whether it is drawn is the caller's question.
    layer.cloud.lighting = true;
    layer.visible = false;
    EXPECT_TRUE(layerNeedsGradient(layer));
}
