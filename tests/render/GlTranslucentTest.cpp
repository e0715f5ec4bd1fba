// Translucent surfaces (glazing, x-rayed parts) on the GPU: the mesh pass's depth peeling and the
// ray caster's segments between the peeled layers, against the CPU reference in every mode and
// against a closed form.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "GlTestFixture.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;
using bauvox::test::keepImage;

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

namespace {

/// A distinct, saturated colour per part id (0: black), for looking at a part-id image.
std::array<std::uint8_t, 3> falseColour(std::uint32_t id) {
    if (id == 0) return {0, 0, 0};
    const std::uint32_t h = id * 2654435761u;
    return {static_cast<std::uint8_t>(64 + (h >> 24) % 192), static_cast<std::uint8_t>(64 + (h >> 16) % 192),
            static_cast<std::uint8_t>(64 + (h >> 8) % 192)};
}

}  // namespace

TEST_F(GlRendererTest, ThePartIdTargetsSelectWhatTheReferencePickSelectsPerPixel) {
    // A small pane in front of the sphere's boundary, a pane through the sphere (hidden where the
    // boundary lies in front of it: the layer wins there), an x-rayed column and the opaque wall,
    // at 96 x 96.
    MeshBuilder b;
    b.beginPart("pane front", kRed, "IfcWindow");
    b.addQuad({-1.5f, -1.2f, -0.6f}, {-1.5f, 0.2f, -0.6f}, {-1.5f, 0.2f, 0.8f}, {-1.5f, -1.2f, 0.8f});
    b.beginPart("pane through", kBlue, "IfcWindow");  // the lower part of the view: the wall shows above
    b.addQuad({0.2f, -2.0f, -2.0f}, {0.2f, 2.0f, -2.0f}, {0.2f, 2.0f, 0.3f}, {0.2f, -2.0f, 0.3f});
    b.beginPart("column", {0.6f, 0.4f, 0.3f, 1.0f}, "IfcColumn");
    b.addBox({-1.0f, 0.5f, -2.0f}, {-0.7f, 0.9f, 2.0f});
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({1.19f, -2.0f, -2.0f}, {1.21f, 2.0f, 2.0f});
    SceneData s = test::makeScene({test::everyModeLayer("sphere", RenderMode::Boundary)}, {test::sphereVolume()},
                                  std::make_shared<const Mesh>(b.build()), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    s.scene.model->xrayParts = {"column"};
    const FrameSetup f = prepareFrame(s, 96, 96);
    ASSERT_EQ(f.partXray, (std::vector<std::uint8_t>{0, 0, 1, 0}));
    const Image gl = renderGl(f);
    const PartIds ids = renderer_->readPartIds();
    ASSERT_EQ(ids.width, 96);
    ASSERT_EQ(ids.height, 96);
    const ReferenceRenderer::Prepared p = ReferenceRenderer::prepare(f);
    std::array<int, 5> selected{};  // per part, and [4]: nothing
    int idDisagreements = 0, pickDisagreements = 0;
    std::vector<PixelParts> whole;
    Image picture(ids.width, ids.height);
    for (int row = 0; row < ids.height; ++row) {
        for (int x = 0; x < ids.width; ++x) {
            const float fx = static_cast<float>(x) + 0.5f, fy = static_cast<float>(ids.height - 1 - row) + 0.5f;
            const glm::vec3 d = f.rays.direction(fx, fy);
            const auto mesh = ReferenceRenderer::traceMesh(p, d);
            const auto panes = ReferenceRenderer::translucentHits(p, d, mesh.distance);
            const float tEnd = ReferenceRenderer::tracePixel(p, fx, fy).distance;
            const auto picked = ReferenceRenderer::pickPart(p, d, mesh, tEnd);
            const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(ids.width) + static_cast<std::size_t>(x);
            const std::uint32_t opaque = mesh.hit ? static_cast<std::uint32_t>(mesh.part) + 1 : 0;
            const std::uint32_t translucent = panes.empty() ? 0 : static_cast<std::uint32_t>(panes.front().part) + 1;
            if (ids.opaque[i] != opaque || ids.translucent[i] != translucent) ++idDisagreements;
            const PixelParts parts = renderer_->partsAt(x, row);
            whole.push_back(parts);
            EXPECT_EQ(parts.opaquePart, ids.opaque[i]);
            EXPECT_EQ(parts.translucentPart, ids.translucent[i]);
            const auto glPick = parts.selected();
            const bool samePick =
                glPick ? picked.hit && glPick->part == picked.part && glPick->translucent == picked.translucent : !picked.hit;
            if (!samePick) {
                ++pickDisagreements;
            } else if (glPick) {
                EXPECT_NEAR(glPick->distance, picked.distance, 1e-4f * picked.distance) << "pixel " << x << ", " << row;
            }
            ++selected[glPick ? glPick->part : 4];
            const auto c = falseColour(glPick ? static_cast<std::uint32_t>(glPick->part) + 1 : 0);
            std::uint8_t* out = picture.pixel(x, row);
            for (int k = 0; k < 3; ++k) out[k] = glPick && glPick->translucent ? static_cast<std::uint8_t>(c[k] / 2 + 127) : c[k];
            out[3] = 255;
        }
    }
    std::printf("[ measured ] part ids: %d of %d pixels differ from the reference's hits, %d picks; "
                "selected per part %d %d %d %d, none %d\n",
                idDisagreements, ids.width * ids.height, pickDisagreements, selected[0], selected[1], selected[2], selected[3],
                selected[4]);
    keepImage(gl, "pick-ids-frame");
    keepImage(picture, "pick-ids-selected");
    // Every case shows: the front pane, the pane through the sphere beside it, the x-rayed column,
    // the wall and the sphere's boundary in front of the pane through it (nothing selected).
    for (std::size_t part = 0; part < 5; ++part) EXPECT_GT(selected[part], 60) << "selection " << part;

    // Drawn in bands over another frame (without the panes), as the viewer's progressive frame is:
    // every band keeps its own peeled layer 0, so each pixel reads back as in the whole frame.
    SceneData other = s;
    other.scene.model->hiddenParts = {"IfcWindow"};
    renderGl(prepareFrame(other, 96, 96));
    renderer_->renderRows(f, 0, 40);
    renderer_->renderRows(f, 40, 33);
    renderer_->renderRows(f, 73, 23);
    int differing = 0;
    for (int row = 0; row < 96; ++row) {
        for (int x = 0; x < 96; ++x) {
            const PixelParts banded = renderer_->partsAt(x, row);
            const PixelParts& once = whole[static_cast<std::size_t>(row) * 96 + static_cast<std::size_t>(x)];
            if (banded.opaquePart != once.opaquePart || banded.translucentPart != once.translucentPart ||
                banded.opaqueDistance != once.opaqueDistance || banded.translucentDistance != once.translucentDistance ||
                banded.surfaceDistance != once.surfaceDistance) {
                ++differing;
            }
        }
    }
    EXPECT_EQ(differing, 0) << "pixels whose parts or distances differ after drawing in bands";
    // Rasterisation and the ray tracer may differ on edge pixels only (and the boundary's hit where
    // it grazes the pane through it).
    EXPECT_LE(idDisagreements, 40);
    EXPECT_LE(pickDisagreements, 40);
}

TEST_F(GlRendererTest, WithoutPartIdsTheFrameIsTheSameAndThePickIsRefused) {
    // What `bauvox render` and `animate` draw: the id writes left out change no pixel of the image
    // (a pane in front of a wall, peeled), and a pick on such a frame is an error, not a stale id.
    MeshBuilder b;
    b.beginPart("pane", kRed, "IfcWindow");
    b.addQuad({-1.5f, -1.2f, -0.6f}, {-1.5f, 0.2f, -0.6f}, {-1.5f, 0.2f, 0.8f}, {-1.5f, -1.2f, 0.8f});
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({1.19f, -2.0f, -2.0f}, {1.21f, 2.0f, 2.0f});
    const SceneData s = test::makeScene({test::everyModeLayer("sphere", RenderMode::Cloud)}, {test::sphereVolume()},
                                        std::make_shared<const Mesh>(b.build()), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 64);
    const FrameSetup f = prepareFrame(s, 64, 64);
    const Image withIds = renderGl(f);
    const PixelParts centre = renderer_->partsAt(32, 32);
    EXPECT_GT(centre.translucentPart + centre.opaquePart, 0u) << "the centre pixel shows the pane or the wall";
    renderer_->setPartIdsEnabled(false);
    const Image withoutIds = renderGl(f);
    EXPECT_THROW(renderer_->partsAt(32, 32), Error);
    EXPECT_THROW(renderer_->readPartIds(), Error);
    ASSERT_EQ(withIds.width, withoutIds.width);
    const test::ImageDifference d = test::compareImages(withIds, withoutIds);
    EXPECT_EQ(d.maxAbs, 0) << "mean " << d.meanAbs;
    renderer_->setPartIdsEnabled(true);
    renderGl(f);
    EXPECT_EQ(renderer_->partsAt(32, 32).opaquePart, centre.opaquePart);
}
