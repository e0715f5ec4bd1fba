// Derived layers on the GPU: the expression compiled into the ray-casting program against the CPU
// reference per pixel in every mode (the tolerances of GlModesTest.cpp), a nested derived layer with
// a mask and a condition on a derived layer, and the closed form of a difference of two ramps.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;

namespace {

void keepImage(const Image& image, const std::string& name) {
    if (const char* dir = std::getenv("BAUVOX_TEST_IMAGES")) writePng(image, std::filesystem::path(dir) / (name + ".png"));
}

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

}  // namespace

TEST_F(GlRendererTest, DerivedLayerMatchesTheReferenceInEveryMode) {
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::surfaceLayer("d", mode, 0.0, 0.5);
        layer.expression = "a - b";
        layer.valueRange = std::array<double, 2>{-0.8, 0.8};
        layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.5, 0.05}, {1.0, 0.6}});
        layer.cuts[1] = CutPlane{true, 0.1};
        layer.opaqueSurface.threshold = 0.2;
        layer.cloud = CloudSettings{true, 0.05};
        const bool alongRay = traits(mode).unbounded == UnboundedKernel::AlongRay || mode == RenderMode::CrossSection;
        if (alongRay) layer.transferFunction.setOpacityKnots({{0.0, 1.0}, {1.0, 1.0}});
        const FrameSetup f = prepareFrame(litScene(layer));
        ASSERT_EQ(f.layers.size(), 3u);
        ASSERT_TRUE(f.layers[0].derived());
        const Image gl = renderGl(f);
        const test::ImageDifference d = alongRay ? test::expectMatchesReference(gl, f, 0.5, 3) : test::expectMatchesReference(gl, f, 1.0, 0, 0.02);
        std::printf("[ measured ] %s: GL vs CPU mean %.3f/255, max %d/255, %.2f%% over 8/255\n", std::string(renderModeName(mode)).c_str(),
                    d.meanAbs, d.maxAbs, 100.0 * d.fractionOver8);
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
