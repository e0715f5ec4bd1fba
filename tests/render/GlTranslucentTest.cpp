// Translucent surfaces (glazing, x-rayed parts) on the GPU: the mesh pass's depth peeling and the
// ray caster's segments between the peeled layers, against the CPU reference in every mode and
// against a closed form.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "GlTestFixture.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;

namespace {

const glm::vec4 kRed{1.0f, 0.1f, 0.1f, 0.4f};
const glm::vec4 kBlue{0.1f, 0.2f, 1.0f, 0.6f};

/// GlModesTest's sphere scene with a pane in front of the sphere, one through it and the opaque
/// wall behind it, all in one mesh.
SceneData panesAroundSphere(const VolumeLayer& layer) {
    MeshBuilder b;
    b.beginPart("pane front", kRed, "IfcWindow");
    b.addQuad({-1.5f, -2.0f, -2.0f}, {-1.5f, 2.0f, -2.0f}, {-1.5f, 2.0f, 2.0f}, {-1.5f, -2.0f, 2.0f});
    b.beginPart("pane through", kBlue, "IfcWindow");
    b.addQuad({0.2f, -2.0f, -2.0f}, {0.2f, 2.0f, -2.0f}, {0.2f, 2.0f, 2.0f}, {0.2f, -2.0f, 2.0f});
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({1.19f, -2.0f, -2.0f}, {1.21f, 2.0f, 2.0f});
    SceneData s = test::makeScene({layer}, {test::sphereVolume()}, std::make_shared<const Mesh>(b.build()), {-4, -2.5, 1.5},
                                  {0, 0, 0}, 0.01, 96);
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    return s;
}

void keepImage(const Image& image, const std::string& name) {
    if (const char* dir = std::getenv("BAUVOX_TEST_IMAGES")) writePng(image, std::filesystem::path(dir) / (name + ".png"));
}

}  // namespace

TEST_F(GlRendererTest, TranslucentPanesMatchTheReferenceInEveryMode) {
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        const SceneData s = panesAroundSphere(test::everyModeLayer("sphere", mode));
        const FrameSetup f = prepareFrame(s);
        const Image gl = renderGl(f);
        test::expectModeMatchesReference(gl, f, mode, "translucent panes");
        keepImage(gl, "panes-" + std::string(renderModeName(mode)));
        SceneData opaque = s;
        opaque.scene.model->hiddenParts = {"IfcWindow"};
        EXPECT_GT(test::compareImages(gl, renderGl(prepareFrame(opaque))).meanAbs, 2.0) << "the panes show";
    }
}

TEST_F(GlRendererTest, XrayedWallAndInterleavedCloudsMatchTheReference) {
    SceneData s = panesAroundSphere(test::everyModeLayer("sphere", RenderMode::Cloud));
    VolumeLayer second = test::everyModeLayer("second", RenderMode::TransparentBoundary);
    s.scene.volumes.push_back(second);
    s.volumes.push_back(test::sphereVolume(0.5));
    s.scene.render.compositing = Compositing::Interleaved;
    s.scene.model->xrayParts = {"wall"};
    // Seen from behind the wall, so the x-rayed wall is in front of everything.
    s.scene.camera->position = {4.0, 2.5, 1.0};
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.partXray, (std::vector<std::uint8_t>{0, 0, 1}));
    const Image gl = renderGl(f);
    test::expectModeMatchesReference(gl, f, RenderMode::Cloud, "x-ray, interleaved");
    keepImage(gl, "panes-xray-interleaved");
}

TEST_F(GlRendererTest, PaneInFrontOfAConstantCloudIsTheClosedFormBlend) {
    SceneData s = test::slabScene(RenderMode::Cloud, 1.0, 0.01);
    s.scene.volumes[0].transferFunction.setOpacityKnots({{0.0, 0.1}, {1.0, 0.1}});
    s.scene.volumes[0].cloud = CloudSettings{false, 0.1};
    const FrameSetup slabOnly = prepareFrame(s, 32, 32);
    s.mesh = test::panesAt({{-3.0f, kRed}});
    s.scene.model = ModelSettings{"pane.obj", {}};
    const FrameSetup f = prepareFrame(s, 32, 32);
    const auto p = ReferenceRenderer::prepare(f);
    const auto hits = ReferenceRenderer::translucentHits(p, {1, 0, 0}, kNoHit);
    ASSERT_EQ(hits.size(), 1u);
    const Image cloud = renderGl(slabOnly);
    const Image gl = renderGl(f);
    const float a = kRed.a;
    for (int k = 0; k < 3; ++k) {
        const double expected = 255.0 * (a * hits[0].colour[k]) + (1 - a) * cloud.pixel(16, 16)[k];
        EXPECT_NEAR(gl.pixel(16, 16)[k], expected, 1.5) << "channel " << k;
    }
}

TEST_F(GlRendererTest, PeelingStopsAtTheLayerLimitAsTheReferenceDoes) {
    std::vector<test::Pane> panes;
    for (int i = 0; i < kMaxTranslucentLayers + 2; ++i) {
        panes.push_back({-4.5f + 0.2f * static_cast<float>(i), i % 2 ? kRed : kBlue});
    }
    SceneData s = test::slabScene(RenderMode::Cloud, 1.0, 0.01);
    s.mesh = test::panesAt(panes);
    s.scene.model = ModelSettings{"panes.obj", {}};
    const FrameSetup f = prepareFrame(s, 48, 48);
    test::expectModeMatchesReference(renderGl(f), f, RenderMode::Cloud, "8 panes");
}

TEST_F(GlRendererTest, TheViewsPickSelectsThePaneWhereTheGpuDrawsItAndTheWallElsewhere) {
    // A 1 m pane in front of a 4 m wall (the sphere layer hidden, so only the mesh shows): wherever
    // the GPU draws the pane, the pick (ReferenceRenderer::pickPart, what a click in the viewer
    // selects) names the pane; everywhere else on the wall, the wall.
    MeshBuilder b;
    b.beginPart("pane", kRed, "IfcWindow");
    b.addQuad({-1.5f, -0.5f, -0.5f}, {-1.5f, 0.5f, -0.5f}, {-1.5f, 0.5f, 0.5f}, {-1.5f, -0.5f, 0.5f});
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({1.19f, -2.0f, -2.0f}, {1.21f, 2.0f, 2.0f});
    SceneData s = test::makeScene({test::everyModeLayer("sphere", RenderMode::Maximum)}, {test::sphereVolume()},
                                  std::make_shared<const Mesh>(b.build()), {-4, -0.5, 0.3}, {0, 0, 0}, 0.01, 96);
    s.scene.volumes[0].visible = false;
    const FrameSetup f = prepareFrame(s);
    const Image gl = renderGl(f);
    keepImage(gl, "pick-pane-before-wall");
    SceneData withoutPane = s;
    withoutPane.scene.model->hiddenParts = {"pane"};
    const Image wallOnly = renderGl(prepareFrame(withoutPane));
    const ReferenceRenderer::Prepared p = ReferenceRenderer::prepare(f);
    int onPane = 0, onWall = 0, disagreements = 0;
    for (int row = 0; row < gl.height; ++row) {
        for (int x = 0; x < gl.width; ++x) {
            const glm::vec3 d = f.rays.direction(static_cast<float>(x) + 0.5f, static_cast<float>(gl.height - 1 - row) + 0.5f);
            const auto picked = ReferenceRenderer::pickPart(p, d, ReferenceRenderer::traceMesh(p, d), kNoHit);
            const std::uint8_t* a = gl.pixel(x, row);
            const std::uint8_t* c = wallOnly.pixel(x, row);
            int difference = 0;
            for (int k = 0; k < 3; ++k) difference = std::max(difference, std::abs(int(a[k]) - int(c[k])));
            const bool paneDrawn = difference > 8;
            const bool panePicked = picked.hit && picked.part == 0;
            if (panePicked) {
                ++onPane;
                EXPECT_TRUE(picked.translucent);
            } else if (picked.hit && picked.part == 1) {
                ++onWall;
            }
            if (paneDrawn != panePicked) ++disagreements;
        }
    }
    EXPECT_GT(onPane, 200) << "the pane covers part of the view";
    EXPECT_GT(onWall, 200) << "the wall shows beside the pane";
    // Rasterisation and the ray tracer may differ on the pane's edge pixels only.
    EXPECT_LE(disagreements, 40) << onPane << " pane pixels";
}
