// Derived layers on the CPU reference, against closed forms: the difference of two linear fields on
// different grids and placements is a known ramp (exact under trilinear interpolation), NaN outside
// the operand's box leaves exactly that part out, and a mask keeps exactly its value interval.

#include <gtest/gtest.h>

#include <cmath>

#include "RenderTestScenes.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;

namespace {

double rampA(const glm::dvec3& p) { return 2.0 * p.x + p.y + 3.0; }
double rampB(const glm::dvec3& p) { return 2.0 * p.x + p.y - p.z; }

VolumeLayer derivedLayer(const std::string& expression, RenderMode mode) {
    VolumeLayer layer = test::probeLayer("d", mode, 2.0, 4.0);
    layer.expression = expression;
    return layer;
}

/// The layer result of the derived layer (frame layer 0) along the ray from @p eye towards +@p axis.
ReferenceRenderer::LayerResult along(const std::string& expression, RenderMode mode, const glm::dvec3& eye, const glm::dvec3& direction) {
    const FrameSetup f = prepareFrame(test::derivedScene(derivedLayer(expression, mode), test::fieldVolume(rampA), test::shiftedFieldVolume(rampB),
                                                         eye, eye + direction));
    EXPECT_EQ(f.layers.size(), 1 + parseExpression(expression).layers.size()) << "the derived layer and its operands";
    EXPECT_TRUE(f.layers[0].derived());
    EXPECT_FALSE(f.layers[1].drawn);
    return ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(f), 0, glm::vec3(direction), kNoHit);
}

}  // namespace

TEST(ReferenceDerivedLayers, DifferenceOfTwoRampsOnDifferentGridsIsTheClosedForm) {
    // a - b = 3 + z wherever b's box is: along x at z = 0.3 every sample is 3.3.
    const auto mean = along("a - b", RenderMode::Average, {-5.0, 0.1, 0.3}, {1, 0, 0});
    ASSERT_TRUE(mean.contributes);
    EXPECT_NEAR(mean.value, 3.3, 1e-4);
    // The integral covers only b's box, x in [-0.74, 0.94] (a's box is [-1, 1]): 1.68 m of 3.3.
    const auto integral = along("a - b", RenderMode::Accumulation, {-5.0, 0.1, 0.3}, {1, 0, 0});
    EXPECT_NEAR(integral.value, 3.3 * 1.68, 2e-3);
    // Along z the value is the ramp itself; its extremes are the first and last samples in b's box
    // (z in [-0.84, 0.84], samples 0.01 m apart at -0.995 + 0.01 k).
    EXPECT_NEAR(along("a - b", RenderMode::Maximum, {0.2, 0.1, -5.0}, {0, 0, 1}).value, 3.835, 1e-4);
    EXPECT_NEAR(along("a - b", RenderMode::Minimum, {0.2, 0.1, -5.0}, {0, 0, 1}).value, 2.165, 1e-4);
    // Arithmetic and functions on the same operands.
    EXPECT_NEAR(along("abs(b - a) * 2 + -1", RenderMode::Average, {-5.0, 0.1, 0.3}, {1, 0, 0}).value, 2.0 * 3.3 - 1.0, 1e-4);
    EXPECT_NEAR(along("max(a - b, 3.5) - min(a - b, 3)", RenderMode::Average, {-5.0, 0.1, 0.3}, {1, 0, 0}).value, 0.5, 1e-4);
}

TEST(ReferenceDerivedLayers, MaskKeepsExactlyItsInterval) {
    // a = 2x + 3 on the line y = z = 0: in [2, 4] for x in [-0.5, 0.5], elsewhere NaN (transparent).
    const auto mean = along("mask(a, 2, 4)", RenderMode::Average, {-5.0, 0.0, 0.0}, {1, 0, 0});
    EXPECT_NEAR(mean.value, 3.0, 1e-4);
    const auto integral = along("mask(a, 2, 4)", RenderMode::Accumulation, {-5.0, 0.0, 0.0}, {1, 0, 0});
    EXPECT_NEAR(integral.value, 3.0, 1e-3) << "the integral of 2x + 3 over [-0.5, 0.5]";
    EXPECT_NEAR(along("mask(a, 2, 4)", RenderMode::Maximum, {-5.0, 0.0, 0.0}, {1, 0, 0}).value, 3.99, 1e-4);
    EXPECT_NEAR(along("mask(a, 2, 4)", RenderMode::Minimum, {-5.0, 0.0, 0.0}, {1, 0, 0}).value, 2.01, 1e-4);
    // A mask that nothing passes leaves the ray empty.
    EXPECT_FALSE(along("mask(a, 10, 11)", RenderMode::Maximum, {-5.0, 0.0, 0.0}, {1, 0, 0}).contributes);
}

TEST(ReferenceDerivedLayers, DefaultsComeFromTheGridEvaluation) {
    VolumeLayer layer = derivedLayer("a - b", RenderMode::Maximum);
    layer.valueRange.reset();
    const SceneData data = test::derivedScene(layer, test::fieldVolume(rampA), test::shiftedFieldVolume(rampB), {-5, 0, 0}, {0, 0, 0});
    // The grid is a's (the first operand): 41^3 over [-1, 1]^3; outside b's box its samples are NaN.
    ASSERT_TRUE(data.volumes[0]);
    EXPECT_EQ(data.volumes[0]->dims(), (Dims3{41, 41, 41}));
    const ValueRange range = data.volumes[0]->valueRange();
    // 3 + z over b's z extent [-0.84, 0.84] at a's samples (every 0.05 m): [2.2, 3.8].
    EXPECT_NEAR(range.min, 2.2, 1e-5);
    EXPECT_NEAR(range.max, 3.8, 1e-5);
    EXPECT_TRUE(std::isnan(data.volumes[0]->valueAt(0, 20, 20))) << "x = -1 is outside b's box";
    const FrameSetup f = prepareFrame(data);
    EXPECT_NEAR(f.layers[0].rangeMin, 2.2, 1e-5);
    EXPECT_NEAR(f.layers[0].rangeMax, 3.8, 1e-5);
    // grid_layer chooses b's grid instead.
    layer.gridLayer = std::string("b");  // (assigning the literal trips GCC 12's -Wrestrict false positive)
    const SceneData onB = test::derivedScene(layer, test::fieldVolume(rampA), test::shiftedFieldVolume(rampB), {-5, 0, 0}, {0, 0, 0});
    EXPECT_EQ(onB.volumes[0]->dims(), (Dims3{25, 25, 25}));
    EXPECT_NEAR(onB.volumes[0]->buildingBounds().min.x, -0.74, 1e-9);
}

TEST(ReferenceDerivedLayers, EarlierStepsAreHiddenCopiesSharedPerLayerAndStepCount) {
    std::vector<std::shared_ptr<const Volume>> steps;
    for (float v : {1.0f, 4.0f, 10.0f, 12.0f}) steps.push_back(test::constantVolume({5, 5, 5}, v, 0.5, glm::dvec3(-1.0)));
    const auto series = test::timeSeries(steps, {0.0, 2.0, 5.0, 6.0});
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    a.visible = false;
    VolumeLayer d = derivedLayer("rate(a) + prev(a) - prev(a, 2) + prev(a, 1)", RenderMode::Average);
    VolumeLayer e = derivedLayer("prev(a, 2) * 2", RenderMode::Average);
    SceneData s = test::makeScene({d, e, a}, {nullptr, nullptr, series}, nullptr, {-5, 0, 0}, {0, 0, 0});
    s.scene.volumes[0].file.clear();
    s.scene.volumes[1].file.clear();
    s.scene.time.current = 5.5;  // nearest: step 2 (5 s)
    evaluateDerivedLayers(s);
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.layers.size(), 5u) << "d, e, a, and a one and two steps back, once each";
    EXPECT_EQ(f.layers[3].earlierOf, 2);
    EXPECT_EQ(f.layers[3].stepsEarlier, 1u);
    EXPECT_EQ(f.layers[3].timeStep, 1u);
    EXPECT_FLOAT_EQ(f.layers[3].timeBack, 3.0f);
    EXPECT_FALSE(f.layers[3].drawn);
    EXPECT_EQ(f.layers[4].stepsEarlier, 2u);
    EXPECT_EQ(f.layers[4].timeStep, 0u);
    EXPECT_EQ(f.layers[1].earlierOperand(0, 2), 4) << "e shares d's copy two steps back";
    // (10 - 4) / 3 + 4 - 1 + 4 along the ray, and 2 * 1.
    const auto p = ReferenceRenderer::prepare(f);
    EXPECT_NEAR(ReferenceRenderer::integrateLayer(p, 0, glm::vec3(1, 0, 0), kNoHit).value, 9.0, 1e-4);  // a float average
    EXPECT_NEAR(ReferenceRenderer::integrateLayer(p, 1, glm::vec3(1, 0, 0), kNoHit).value, 2.0, 1e-5);
    // The copies count towards the frame's layers.
    s.scene.volumes[0].expression = "prev(a) + prev(a, 2) + prev(a, 3) + a";
    for (int k = 0; k < 5; ++k) {
        VolumeLayer extra = derivedLayer("a * " + std::to_string(k + 2), RenderMode::Average);
        extra.name = "x" + std::to_string(k);
        extra.file.clear();
        s.scene.volumes.push_back(extra);
        s.volumes.push_back(s.volumes[0]);
    }
    try {
        prepareFrame(s);
        ADD_FAILURE() << "11 layers accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("earlier steps included), this scene needs 11"), std::string::npos) << error.what();
    }
}

TEST(ReferenceDerivedLayers, DerivativesOfADerivedLayerBuiltInCodeAreRefused) {
    VolumeLayer inner = derivedLayer("a * 2", RenderMode::Average);
    inner.name = "inner";
    inner.visible = false;
    SceneData s = test::derivedScene(derivedLayer("a", RenderMode::Average), test::fieldVolume(rampA), test::shiftedFieldVolume(rampB), {-5, 0, 0}, {0, 0, 0});
    inner.file.clear();
    s.scene.volumes.push_back(inner);
    s.volumes.push_back(s.volumes[1]);
    s.scene.volumes[0].expression = "grad(inner)";
    EXPECT_THROW(prepareFrame(s), Error);
}

TEST(ReferenceDerivedLayers, ADerivedLayersUnitFollowsItsExpression) {
    const auto unitOf = [](const std::string& expression, const std::string& unitA, const std::string& unitB) {
        auto a = test::fieldVolume(rampA);
        a->setUnit(unitA);
        auto b = test::shiftedFieldVolume(rampB);
        b->setUnit(unitB);
        const SceneData s = test::derivedScene(derivedLayer(expression, RenderMode::Maximum), a, b, {-5, 0, 0}, {0, 0, 0});
        EXPECT_EQ(s.volumes[0]->unit(), derivedLayerUnit(s, 0)) << "the evaluated grid carries it (the status bar's and the legend's unit)";
        return s.volumes[0]->unit();
    };
    EXPECT_EQ(unitOf("a - b", "degC", "degC"), "degC");
    EXPECT_EQ(unitOf("abs(a - b) * 2 + 1", "degC", "degC"), "degC");
    EXPECT_EQ(unitOf("-min(a, b)", "degC", "degC"), "degC");
    EXPECT_EQ(unitOf("max(a, 0.5)", "m/s", ""), "m/s");
    EXPECT_EQ(unitOf("mask(a, 0, 1)", "m/s", ""), "m/s");
    EXPECT_EQ(unitOf("a / 2", "m/s", ""), "m/s");
    EXPECT_EQ(unitOf("grad(a)", "degC", ""), "degC/m");
    EXPECT_EQ(unitOf("laplacian(a)", "degC", ""), "degC/m^2");
    // Nothing bauvox names: different units added, products and quotients of units, no unit at all.
    EXPECT_EQ(unitOf("a - b", "degC", "m/s"), "");
    EXPECT_EQ(unitOf("a * b", "m/s", "m/s"), "");
    EXPECT_EQ(unitOf("a / b", "m/s", "m/s"), "");
    EXPECT_EQ(unitOf("2 / a", "m/s", ""), "");
    EXPECT_EQ(unitOf("grad(a)", "", ""), "");
}

TEST(ReferenceDerivedLayers, ARatesUnitIsPerSecondWithStepTimesAndPerStepWithout) {
    std::vector<std::shared_ptr<const Volume>> steps;
    for (float v : {1.0f, 4.0f}) steps.push_back(test::constantVolume({5, 5, 5}, v, 0.5, glm::dvec3(-1.0)));
    for (const bool timed : {true, false}) {
        auto series = test::timeSeries(steps, timed ? std::vector<double>{0.0, 2.0} : std::vector<double>{});
        series->setUnit("degC");
        VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
        a.visible = false;
        VolumeLayer d = derivedLayer("rate(a)", RenderMode::Average);
        SceneData s = test::makeScene({d, a}, {nullptr, series}, nullptr, {-5, 0, 0}, {0, 0, 0});
        s.scene.volumes[0].file.clear();
        s.scene.time.current = timed ? 2.0 : 1.0;
        evaluateDerivedLayers(s);
        EXPECT_EQ(s.volumes[0]->unit(), timed ? "degC/s" : "degC/step");
    }
}
