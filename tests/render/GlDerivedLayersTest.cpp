// Derived layers on the GPU: the expression compiled into the ray-casting program against the CPU
// reference per pixel in every mode (the tolerances of GlModesTest.cpp), a nested derived layer with
// a mask and a condition on a derived layer, grad and laplacian, and the closed forms of a
// difference of two ramps, of a linear field's gradient and a quadratic field's Laplacian.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"
#include "bauvox/core/Image.hpp"

#include <glm/gtc/matrix_transform.hpp>

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;
using bauvox::test::keepImage;

namespace {

/// a: 0.8 - |p| on fieldVolume's grid; b: a gentle ramp on the shifted grid; so a - b is a sphere-like
/// blob pushed along x, cut off where b's box ends.
std::shared_ptr<Volume> sphereA() { return test::sphereVolume(0.8); }
std::shared_ptr<Volume> rampB() {
    return test::shiftedFieldVolume([](const glm::dvec3& p) { return 0.3 * p.x + 0.1 * p.z; });
}

SceneData litScene(const VolumeLayer& derived) {
    SceneData s = test::derivedScene(derived, sphereA(), rampB(), {-4, -2.5, 1.5}, {0, 0, 0}, 96, test::wallAt(1.2f));
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    return s;
}

/// A 21 x 17 x 25 grid, voxels 0.09 x 0.11 x 0.075 m, centred on the building origin, turned and
/// scaled by 1.2 in the building; each sample holds @p f at its building position.
template <class F> std::shared_ptr<Volume> turnedField(F&& f) {
    auto v = test::constantVolume({21, 17, 25}, 0.0f);
    v->setSpacing({0.09, 0.11, 0.075});
    v->setOrigin({-0.9, -0.88, -0.9});
    v->setLocalToBuilding(glm::scale(glm::rotate(glm::dmat4(1.0), 0.5, glm::normalize(glm::dvec3(1.0, -1.0, 2.0))), glm::dvec3(1.2)));
    const glm::dmat4 toBuilding = v->indexToBuilding();
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 25; ++z)
        for (std::uint64_t y = 0; y < 17; ++y)
            for (std::uint64_t x = 0; x < 21; ++x)
                values[v->linearIndex(x, y, z)] = static_cast<float>(f(glm::dvec3(toBuilding * glm::dvec4(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), 1.0))));
    return v;
}

/// Checks the cross-section image of derived layer 0 (a probe layer over [lo, hi]) against @p expected,
/// its value at every hit of the cut plane; returns how many pixels were checked.
int expectCutShows(const Image& image, const FrameSetup& f, double lo, double hi, double expected, double tolerance) {
    const ReferenceRenderer::Prepared prepared = ReferenceRenderer::prepare(f);
    int checked = 0;
    for (int y = 4; y < f.height; y += 6) {
        for (int x = 4; x < f.width; x += 6) {
            const glm::vec3 dir = f.rays.direction(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
            if (!ReferenceRenderer::boundedHit(prepared, 0, dir, kNoHit).hit) continue;
            EXPECT_NEAR(test::greyAt(image, x, f.height - 1 - y) * (hi - lo) + lo, expected, tolerance) << x << ", " << y;
            ++checked;
        }
    }
    return checked;
}

}  // namespace

TEST_F(GlRendererTest, DerivativesMatchTheReferenceInEveryMode) {
    // 0.6 - |p| + 0.24 x: grad(a) = |p| for a = |p|^2 / 2, laplacian(b) = 1.2 x for b = 0.2 x^3, on
    // two grids and placements (b's box is smaller and shifted: outside it nothing shows).
    const auto a = test::fieldVolume([](const glm::dvec3& p) { return 0.5 * glm::dot(p, p); });
    const auto b = test::shiftedFieldVolume([](const glm::dvec3& p) { return 0.2 * p.x * p.x * p.x; });
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("d", mode);
        layer.expression = "0.6 - grad(a) + laplacian(b) * 0.2";
        SceneData s = test::derivedScene(layer, a, b, {-4, -2.5, 1.5}, {0, 0, 0}, 96, test::wallAt(1.2f));
        s.scene.light.direction = {-0.3, -0.6, 0.7};
        const FrameSetup f = prepareFrame(s);
        ASSERT_EQ(f.layers.size(), 3u);
        const Image gl = renderGl(f);
        test::expectModeMatchesReference(gl, f, mode, "0.6 - grad(a) + laplacian(b) * 0.2");
        EXPECT_GT(test::distinctColours(gl), 20u);
        keepImage(gl, "derived-derivatives-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlRendererTest, GradientOfALinearFieldAndLaplacianOfAQuadraticShowTheirConstants) {
    // On a turned, scaled grid with a different voxel size per axis: |grad| = |(1.5, -2, 0.75)| = 2.61,
    // laplacian = 2 tr(A) = 7, everywhere in the box, faces included.
    const glm::dvec3 c(1.5, -2.0, 0.75);
    const glm::dmat3 quadratic(1.0, 0.4, -0.3, 0.4, 3.0, 0.8, -0.3, 0.8, -0.5);
    const auto linear = turnedField([&](const glm::dvec3& p) { return glm::dot(c, p) + 4.0; });
    const auto curved = turnedField([&](const glm::dvec3& p) { return glm::dot(p, quadratic * p) + p.y; });
    struct Case {
        const char* expression;
        std::shared_ptr<Volume> volume;
        double lo, hi, expected;
    };
    for (const Case& k : {Case{"grad(a)", linear, 2.0, 3.0, glm::length(c)}, Case{"laplacian(a)", curved, 6.0, 8.0, 7.0}}) {
        SCOPED_TRACE(k.expression);
        VolumeLayer layer = test::probeLayer("d", RenderMode::CrossSection, k.lo, k.hi);
        layer.expression = k.expression;
        layer.cuts = {CutPlane{true, 0.1}, CutPlane{true, 0.2}, CutPlane{true, -0.1}};  // the turned grid's planes, all three
        const FrameSetup f = prepareFrame(test::derivedScene(layer, k.volume, test::sphereVolume(), {-4, -2.5, 1.5}, {0, 0, 0}, 96));
        const Image image = renderGl(f);
        test::expectMatchesReference(image, f, 0.5, 3);
        keepImage(image, std::string("derived-closed-form-") + (k.expression[0] == 'g' ? "grad" : "laplacian"));
        EXPECT_GT(expectCutShows(image, f, k.lo, k.hi, k.expected, 1.5 / 255.0 * (k.hi - k.lo)), 40) << "the cut covers part of the view";
    }
}

TEST_F(GlRendererTest, DerivedLayerMatchesTheReferenceInEveryMode) {
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("d", mode);
        layer.expression = "a - b";
        const FrameSetup f = prepareFrame(litScene(layer));
        ASSERT_EQ(f.layers.size(), 3u);
        ASSERT_TRUE(f.layers[0].derived());
        const Image gl = renderGl(f);
        test::expectModeMatchesReference(gl, f, mode, "a - b");
        EXPECT_GT(test::distinctColours(gl), 20u);
        // Not the first operand alone: b shifts what is drawn.
        VolumeLayer plain = layer;
        plain.expression = std::string("a");  // (a literal trips GCC 12's -Wrestrict false positive)
        EXPECT_GT(test::compareImages(gl, renderGl(prepareFrame(litScene(plain)))).meanAbs, 0.3) << "b changes the picture";
        keepImage(gl, "derived-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlRendererTest, NestedDerivedLayerWithMaskAndConditionMatchesTheReference) {
    // m reads the derived layer d; d also conditions it; the mask leaves holes (NaN) in the middle.
    VolumeLayer d = test::probeLayer("d", RenderMode::Maximum, -0.8, 0.8);
    d.expression = "a - b";
    d.visible = false;
    d.file.clear();
    VolumeLayer m = test::probeLayer("m", RenderMode::Maximum, -0.5, 1.5);
    m.expression = "mask(d, -0.3, 0.5) * 2 + min(b, 0.1)";
    m.file.clear();
    m.conditions.push_back(LayerCondition{"d", -0.5, 0.45, false});
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    VolumeLayer b = test::probeLayer("b", RenderMode::Maximum, 0.0, 1.0);
    a.visible = b.visible = false;
    SceneData s = test::makeScene({m, d, a, b}, {nullptr, nullptr, sphereA(), rampB()}, nullptr, {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    evaluateDerivedLayers(s);
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.layers.size(), 4u);
    const Image gl = renderGl(f);
    const test::ImageDifference diff = test::expectMatchesReference(gl, f, 0.5, 3);
    std::printf("[ measured ] nested + mask + condition: GL vs CPU mean %.3f/255, max %d/255\n", diff.meanAbs, diff.maxAbs);
    EXPECT_GT(test::distinctColours(gl), 20u);
    keepImage(gl, "derived-nested-mask");
}

TEST_F(GlRendererTest, NanPropagatesThroughArithmeticAsOnTheCpu) {
    // "b where a is in range": 0 * NaN must stay NaN (a compiler may not fold it to 0), and outside
    // b's box (NaN) nothing shows.
    VolumeLayer layer = test::probeLayer("d", RenderMode::Maximum, -0.5, 0.5);
    for (const char* expression : {"b + 0 * mask(a, 0.2, 1)", "a + 0 * b", "max(a, b) * 0 + min(b, 0.0) - (a - a)"}) {
        SCOPED_TRACE(expression);
        layer.expression = expression;
        const FrameSetup f = prepareFrame(litScene(layer));
        const Image gl = renderGl(f);
        test::expectMatchesReference(gl, f, 0.5, 3);
        VolumeLayer unmasked = layer;
        unmasked.expression = std::string("b");
        EXPECT_GT(test::compareImages(gl, renderGl(prepareFrame(litScene(unmasked)))).meanAbs, 0.3) << "NaN leaves something out";
    }
}

TEST_F(GlRendererTest, DerivedCrossSectionShowsTheClosedFormDifference) {
    const auto rampA = [](const glm::dvec3& p) { return 2.0 * p.x + p.y + 3.0; };
    const auto rampB = [](const glm::dvec3& p) { return 2.0 * p.x + p.y - p.z; };
    VolumeLayer layer = test::probeLayer("d", RenderMode::CrossSection, 2.0, 4.0);
    layer.expression = "a - b";  // = 3 + z inside b's box
    layer.cuts[0] = CutPlane{true, 0.3};
    const FrameSetup f = prepareFrame(test::derivedScene(layer, test::fieldVolume(rampA), test::shiftedFieldVolume(rampB), {-4, -2.5, 1.5},
                                                         {0, 0, 0}, 96));
    const Image image = renderGl(f);
    test::expectMatchesReference(image, f, 0.5, 3);
    keepImage(image, "derived-cross-section-ramp");
    const ReferenceRenderer::Prepared prepared = ReferenceRenderer::prepare(f);
    int checked = 0;
    for (int y = 8; y < 96; y += 8) {
        for (int x = 8; x < 96; x += 8) {
            const glm::vec3 dir = f.rays.direction(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
            const auto hit = ReferenceRenderer::boundedHit(prepared, 0, dir, kNoHit);
            if (!hit.hit) continue;
            const glm::dvec3 point = glm::dvec3(f.rays.eye) + static_cast<double>(hit.distance) * glm::dvec3(dir);
            EXPECT_NEAR(point.x, 0.3, 1e-3) << "the cut plane";
            // Window y counts from the bottom, image rows from the top.
            EXPECT_NEAR(test::greyAt(image, x, 95 - y), (3.0 + point.z - 2.0) / 2.0, 1.5 / 255.0) << x << ", " << y;
            ++checked;
        }
    }
    EXPECT_GT(checked, 20) << "the plane covers part of the view";
}

namespace {

/// A scene of the hidden series "a" (@p series) and the visible derived layer @p derived, at scene
/// time @p time (@p interpolation), evaluated as the scene loader does.
SceneData seriesScene(VolumeLayer derived, std::shared_ptr<const Volume> series, double time, TimeInterpolation interpolation) {
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    a.visible = false;
    derived.file.clear();
    SceneData s = test::makeScene({derived, a}, {nullptr, std::move(series)}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    s.scene.time = SceneTime{time, interpolation};
    evaluateDerivedLayers(s);
    return s;
}

}  // namespace

TEST_F(GlRendererTest, TimeOperatorsMatchTheReferenceInEveryMode) {
    // Three fields at 0 s, 2 s and 3 s; at 2.6 s the layer blends steps 1 and 2 (0.6), its step back
    // steps 0 and 1 with the same weight, 1.4 s earlier.
    const auto series = test::timeSeries({test::sphereVolume(0.5), test::fieldVolume([](const glm::dvec3& q) { return 0.8 - glm::length(q - glm::dvec3(0.0, 0.3, 0.1)); }),
                                          test::fieldVolume([](const glm::dvec3& q) { return 0.9 - glm::length(q + glm::dvec3(0.2, 0.0, 0.0)); })},
                                         {0.0, 2.0, 3.0});
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("d", mode);
        layer.expression = "rate(a) * 2 - 0.3 + prev(a, 2) * 0";
        const FrameSetup f = prepareFrame(seriesScene(layer, series, 2.6, TimeInterpolation::Linear));
        ASSERT_EQ(f.layers.size(), 4u) << "d, a and a one and two steps earlier";
        EXPECT_EQ(f.layers[2].earlierOf, 1);
        EXPECT_EQ(f.layers[2].timeStep, 0u);
        EXPECT_EQ(f.layers[2].blendStep, 1u);
        EXPECT_NEAR(f.layers[2].timeBack, 1.4f, 1e-6f);
        EXPECT_TRUE(std::isnan(f.layers[3].timeBack)) << "two steps back from a blend of steps 1 and 2 is before the first";
        // prev(a, 2) is no data, so is everything: the picture is the wall alone.
        const Image gone = renderGl(f);
        test::expectModeMatchesReference(gone, f, mode, "rate(a) * 2 - 0.3 + prev(a, 2) * 0");
        layer.expression = "rate(a) * 2 - 0.3";
        const FrameSetup rate = prepareFrame(seriesScene(layer, series, 2.6, TimeInterpolation::Linear));
        const Image gl = renderGl(rate);
        test::expectModeMatchesReference(gl, rate, mode, "rate(a) * 2 - 0.3");
        EXPECT_GT(test::distinctColours(gl), 20u);
        EXPECT_GT(test::compareImages(gl, gone).meanAbs, 0.5) << "the rate shows";
        keepImage(gl, "derived-rate-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlRendererTest, TimeOperatorsShowTheClosedFormsOfConstantSteps) {
    // Steps of 1, 4 and 10 at 0 s, 2 s and 5 s: at 5 s prev(a) = 4, prev(a, 2) = 1, rate(a) = 2 /s.
    std::vector<std::shared_ptr<const Volume>> steps;
    for (float v : {1.0f, 4.0f, 10.0f}) steps.push_back(test::constantVolume({21, 21, 21}, v, 0.1, glm::dvec3(-1.0)));
    const auto series = test::timeSeries(steps, {0.0, 2.0, 5.0});
    struct Case {
        const char* expression;
        double time, expected;
    };
    for (const Case& k : {Case{"prev(a)", 5.0, 4.0}, Case{"prev(a, 2)", 5.0, 1.0}, Case{"rate(a)", 5.0, 2.0}, Case{"rate(a)", 2.0, 1.5},
                          Case{"a - prev(a)", 4.0, 6.0}}) {
        SCOPED_TRACE(std::string(k.expression) + " at " + std::to_string(k.time));
        VolumeLayer layer = test::probeLayer("d", RenderMode::CrossSection, 0.0, 8.0);
        layer.expression = k.expression;
        layer.cuts = {CutPlane{true, 0.1}, CutPlane{true, 0.2}, CutPlane{true, -0.1}};
        const FrameSetup f = prepareFrame(seriesScene(layer, series, k.time, TimeInterpolation::Nearest));
        const Image image = renderGl(f);
        test::expectMatchesReference(image, f, 0.5, 3);
        EXPECT_GT(expectCutShows(image, f, 0.0, 8.0, k.expected, 1.5 / 255.0 * 8.0), 40);
    }
    // Before the second step there is no step back: nothing but the wall shows.
    VolumeLayer layer = test::probeLayer("d", RenderMode::CrossSection, 0.0, 8.0);
    layer.expression = "rate(a)";
    layer.cuts[0] = CutPlane{true, 0.1};
    const Image first = renderGl(prepareFrame(seriesScene(layer, series, 0.5, TimeInterpolation::Nearest)));
    layer.visible = false;
    EXPECT_EQ(test::compareImages(first, renderGl(prepareFrame(seriesScene(layer, series, 0.5, TimeInterpolation::Nearest)))).maxAbs, 0);
}
