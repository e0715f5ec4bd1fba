// Contours on the GPU against the CPU reference per pixel (the tolerances of GlModesTest.cpp): on a
// cross-section and on boundary surfaces (opaque, transparent, transparent-opaque), with contours of
// another layer, a derived one among them; and the closed form of a linear field's lines on a cut
// plane facing the camera, read from the GL image.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/trigonometric.hpp>
#include <cstdlib>
#include <filesystem>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;
using bauvox::test::keepImage;

namespace {

/// Layer 0 (@p mode, everyModeLayer, on a: 0.8 - |p|) contoured by @p source: "b" (a shifted ramp
/// 0.3 x + 0.1 z + 0.4 y), or the derived "d" = a - b; hidden layers a, b and d; a wall behind.
SceneData contouredScene(RenderMode mode, const std::string& source) {
    VolumeLayer shown = test::everyModeLayer("shown", mode);
    shown.contours = ContourSettings{source, source == "d" ? 0.1 : 0.05, 0.02, 2.0, {1.0, 1.0, 1.0, 0.9}};
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    VolumeLayer b = test::probeLayer("b", RenderMode::Maximum, -1.0, 1.0);
    VolumeLayer d = test::probeLayer("d", RenderMode::Maximum, -1.0, 1.0);
    d.expression = "a - b";
    a.visible = b.visible = d.visible = false;
    const auto sphere = test::sphereVolume(0.8);
    const auto ramp = test::shiftedFieldVolume([](const glm::dvec3& p) { return 0.3 * p.x + 0.1 * p.z + 0.4 * p.y; });
    SceneData s = test::makeScene({shown, a, b, d}, {sphere, sphere, ramp, nullptr}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    evaluateDerivedLayers(s);
    return s;
}

}  // namespace

TEST_F(GlRendererTest, ContoursOfAnotherLayerMatchTheReference) {
    for (RenderMode mode : {RenderMode::CrossSection, RenderMode::Boundary, RenderMode::TransparentBoundary, RenderMode::TransparentOpaqueBoundary}) {
        for (const std::string source : {"b", "d"}) {
            SCOPED_TRACE(std::string(renderModeName(mode)) + ", contours of " + source);
            const FrameSetup f = prepareFrame(contouredScene(mode, source));
            ASSERT_TRUE(f.layers[0].contours.enabled());
            const Image gl = renderGl(f);
            test::expectModeMatchesReference(gl, f, mode, "contours of " + source);
            // The lines are there: the picture differs from the one without them.
            SceneData plain = contouredScene(mode, source);
            plain.scene.volumes[0].contours.reset();
            EXPECT_GT(test::compareImages(gl, renderGl(prepareFrame(plain))).meanAbs, 0.5) << "the contours show";
            keepImage(gl, "contours-" + source + "-" + std::string(renderModeName(mode)));
        }
    }
}

TEST_F(GlRendererTest, ContoursOfALinearFieldLieWhereTheCameraPutsTheLevels) {
    // v = y on [-1, 1]^3 cut at x = 0, seen along +x from 5 m (ReferenceContoursTest's closed form):
    // column x + 0.5 sees y = -5 tan(15 deg) nx and a pixel is 10 tan(15 deg) / 64 m wide.
    VolumeLayer layer = test::probeLayer("ramp", RenderMode::CrossSection, -1.0, 1.0);
    layer.cuts[0] = CutPlane{true, 0.0};
    const ContourSettings c{"", 0.5, 0.1, 2.0, {1.0, 0.0, 0.0, 1.0}};  // 12 pixels apart
    layer.contours = c;
    const auto field = test::fieldVolume([](const glm::dvec3& p) { return p.y; }, "ramp");
    const FrameSetup f = prepareFrame(test::makeScene({layer}, {field}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01, 64));
    const Image gl = renderGl(f);
    test::expectMatchesReference(gl, f, 0.5, 3);
    keepImage(gl, "contours-closed-form");
    const double tanHalf = std::tan(glm::radians(15.0));
    int lined = 0, clear = 0;
    for (int x = 0; x < 64; ++x) {
        const double y = -5.0 * tanHalf * ((x + 0.5) / 64.0 * 2.0 - 1.0);
        if (std::abs(y) > 0.98) continue;
        const double level = c.base + std::floor((y - c.base) / c.step + 0.5) * c.step;
        const double cover = std::clamp(0.5 * c.widthPx + 0.5 - std::abs(y - level) / (10.0 * tanHalf / 64.0), 0.0, 1.0);
        const double grey = (y + 1.0) / 2.0;  // the layer's TF: black at -1, white at 1
        for (int row : {8, 32, 55}) {
            const std::uint8_t* px = gl.pixel(x, row);
            EXPECT_NEAR(px[1] / 255.0, grey * (1.0 - cover), 2.5 / 255.0) << "column " << x << " row " << row;
            EXPECT_NEAR(px[0] / 255.0, grey + (1.0 - grey) * cover, 2.5 / 255.0) << "column " << x << " row " << row;
        }
        (cover > 0.0 ? lined : clear) += 1;
    }
    EXPECT_GE(lined, 8) << "four levels, two or three columns each";
    EXPECT_GT(clear, lined);
}
