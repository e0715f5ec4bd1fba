// Every render mode, conditions, clipping and compositing on the GPU, compared per pixel with the
// CPU reference at 96 x 96, with a stated tolerance per mode (0..255 units):
//   along-ray modes, cross-section: mean <= 0.5, max <= 3
//   boundary modes, cloud:          mean <= 1.0, at most 2% of pixels off by more than 8 (silhouettes
//                                   and grazing hits, where GL's lower-precision filtering weights
//                                   can move a threshold crossing by a sample)

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;

namespace {

/// A lit sphere scene over a wall, viewed obliquely, for the surface modes.
SceneData sphereScene(const VolumeLayer& layer, std::shared_ptr<const Volume> volume) {
    SceneData s = test::makeScene({layer}, {std::move(volume)}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    return s;
}

}  // namespace

TEST_F(GlRendererTest, BoundaryMatchesTheReference) {
    VolumeLayer layer = test::surfaceLayer("sphere", RenderMode::Boundary, 0.0);
    layer.surface.material = Material{{0.9, 0.6, 0.3}, 1.0, 0.3, 0.8, 0.5, 24.0};
    const FrameSetup f = prepareFrame(sphereScene(layer, test::sphereVolume()));
    test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
}

TEST_F(GlRendererTest, BoundaryDistancesMatchTheReference) {
    const FrameSetup f = prepareFrame(sphereScene(test::surfaceLayer("sphere", RenderMode::Boundary, 0.0), test::sphereVolume()));
    renderer_->render(f);
    const std::vector<float> gl = renderer_->readDistances();
    const auto p = ReferenceRenderer::prepare(f);
    int compared = 0, close = 0;
    for (int row = 0; row < f.height; row += 3) {
        for (int x = 0; x < f.width; x += 3) {
            const float cpu = ReferenceRenderer::tracePixel(p, x + 0.5f, f.height - 1 - row + 0.5f).distance;
            const float g = gl[static_cast<std::size_t>(row * f.width + x)];
            ++compared;
            close += (cpu >= kNoHit && g >= kNoHit) || std::abs(cpu - g) < 2e-3f ? 1 : 0;
        }
    }
    EXPECT_GE(close, compared * 98 / 100) << close << " of " << compared << " distances agree within 2 mm";
}

TEST_F(GlRendererTest, TransparentBoundaryMatchesTheReference) {
    auto shell = test::fieldVolume([](const glm::dvec3& q) { return glm::length(q); });
    VolumeLayer layer = test::surfaceLayer("shell", RenderMode::TransparentBoundary, 0.6, 0.45);
    layer.surface.material.specular = 0.4;
    const FrameSetup f = prepareFrame(sphereScene(layer, shell));
    test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
}

TEST_F(GlRendererTest, TransparentOpaqueBoundaryMatchesTheReference) {
    auto field = test::fieldVolume([](const glm::dvec3& q) { return 1.0 - glm::length(q); });
    VolumeLayer layer = test::surfaceLayer("both", RenderMode::TransparentOpaqueBoundary, 0.2, 0.4);
    layer.opaqueSurface.threshold = 0.6;
    layer.opaqueSurface.material = Material{{1.0, 0.2, 0.1}, 1.0, 0.3, 0.7, 0.3, 16.0};
    const FrameSetup f = prepareFrame(sphereScene(layer, field));
    test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
}

TEST_F(GlRendererTest, CrossSectionMatchesTheReferenceAndTheAnalyticValue) {
    const auto linear = [](const glm::dvec3& q) { return 2.0 * q.x + 3.0 * q.y - q.z + 1.0; };
    VolumeLayer layer = test::probeLayer("linear", RenderMode::CrossSection, -5.0, 7.0);
    layer.cuts[0] = CutPlane{true, 0.3};
    layer.cuts[2] = CutPlane{true, -0.4};
    const FrameSetup f = prepareFrame(sphereScene(layer, test::fieldVolume(linear)));
    const Image image = renderGl(f);
    test::expectMatchesReference(image, f, 0.5, 3);
    // The central pixel: the analytic value on the nearest plane, through the grayscale TF.
    const auto hit = ReferenceRenderer::boundedHit(ReferenceRenderer::prepare(f), 0, f.rays.direction(48.5f, 48.5f), kNoHit);
    ASSERT_TRUE(hit.hit);
    const glm::dvec3 point = glm::dvec3(f.rays.eye) + static_cast<double>(hit.distance) * glm::dvec3(f.rays.direction(48.5f, 48.5f));
    EXPECT_NEAR(test::greyAt(image, 48, 47), (linear(point) + 5.0) / 12.0, 1.5 / 255.0);
}

TEST_F(GlRendererTest, CloudMatchesTheReference) {
    auto blob = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-2.0 * glm::dot(q, q)); });
    VolumeLayer layer = test::probeLayer("blob", RenderMode::Cloud, 0.0, 1.0);
    layer.transferFunction = TransferFunction::preset("viridis");
    layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.3, 0.02}, {1.0, 0.3}});
    layer.surface.material = Material{{1, 1, 1}, 1.0, 0.4, 0.8, 0.3, 16.0};
    for (bool lighting : {false, true}) {
        layer.cloud = CloudSettings{lighting, 0.05};
        const FrameSetup f = prepareFrame(sphereScene(layer, blob));
        test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
    }
}

TEST_F(GlRendererTest, EmptySpaceSkippingChangesNothing) {
    // Cloud: a blob whose transfer function is transparent below 0.3, so the outer blocks are
    // skipped; lit and unlit, several steps (block exits fall between samples differently).
    auto blob = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-6.0 * glm::dot(q - glm::dvec3(0.2, 0, 0), q - glm::dvec3(0.2, 0, 0))); });
    VolumeLayer cloud = test::probeLayer("blob", RenderMode::Cloud, 0.0, 1.0);
    cloud.transferFunction = TransferFunction::preset("viridis");
    cloud.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.3, 0.0}, {0.32, 0.4}, {1.0, 0.5}});  // a sharp edge
    cloud.surface.material = Material{{1, 1, 1}, 1.0, 0.4, 0.8, 0.3, 16.0};
    for (bool lighting : {false, true}) {
        for (double step : {0.01, 0.023}) {
            cloud.cloud = CloudSettings{lighting, 0.05};
            SceneData s = sphereScene(cloud, blob);
            s.scene.render.stepSize = step;
            const FrameSetup f = prepareFrame(s);
            const Image gl = renderGl(f);
            ASSERT_EQ(renderer_->lastEmptySpaceSkipping().size(), 1u);
            EXPECT_TRUE(renderer_->lastEmptySpaceSkipping()[0]) << "most blocks are transparent: skipping is on";
            EXPECT_EQ(gl.rgba, renderGlWithoutSkipping(f).rgba) << "skipping leaves out only samples that add nothing";
            test::expectMatchesReference(gl, f, 1.0, 0, 0.02);
            EXPECT_GT(test::distinctColours(gl), 50u);
        }
    }
    // A wall of data starting one voxel past the third block (index 25 -> 26, x = 0.25 -> 0.3): a
    // ray skipping even a little too far past that block loses the wall's front.
    auto wall = test::fieldVolume([](const glm::dvec3& q) { return q.x >= 0.3 - 1e-9 ? 1.0 : 0.0; });
    cloud.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.1, 0.6}, {1.0, 0.6}});
    {
        const FrameSetup f = prepareFrame(sphereScene(cloud, wall));
        const Image gl = renderGl(f);
        EXPECT_TRUE(renderer_->lastEmptySpaceSkipping()[0]);
        EXPECT_EQ(gl.rgba, renderGlWithoutSkipping(f).rgba);
        test::expectMatchesReference(gl, f, 1.0, 0, 0.02);
    }
    // A transfer function opaque everywhere: nothing to skip, so no check per sample.
    cloud.transferFunction.setOpacityKnots({{0.0, 0.01}, {1.0, 0.3}});
    renderGl(prepareFrame(sphereScene(cloud, blob)));
    EXPECT_FALSE(renderer_->lastEmptySpaceSkipping()[0]);

    // Maximum and minimum: a faint bright spot far behind a large dim one, and a dark dip, so rays
    // skip the blocks that cannot beat what they have and must still find the spot.
    // 129^3 voxels: maximum and minimum skip only on volumes of 2 million voxels or more.
    auto spots = test::constantVolume({129, 129, 129}, 0.0f, 2.0 / 128.0, glm::dvec3(-1.0));
    {
        auto values = spots->mutableValues<float>();
        for (std::uint64_t z = 0; z < 129; ++z)
            for (std::uint64_t y = 0; y < 129; ++y)
                for (std::uint64_t x = 0; x < 129; ++x) {
                    const glm::dvec3 q = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * (2.0 / 128.0) - 1.0;
                    const glm::dvec3 a = q - glm::dvec3(0.6, 0.5, -0.3), b = q + glm::dvec3(0.5, 0.4, 0.2);
                    values[spots->linearIndex(x, y, z)] = static_cast<float>(0.6 * std::exp(-4.0 * glm::dot(q, q)) + 0.9 * std::exp(-40.0 * glm::dot(a, a)) -
                                                                            0.5 * std::exp(-30.0 * glm::dot(b, b)));
                }
    }
    for (RenderMode mode : {RenderMode::Maximum, RenderMode::Minimum}) {
        VolumeLayer layer = test::probeLayer("spots", mode, -0.5, 1.0);
        layer.transferFunction = TransferFunction::preset("jet");
        const FrameSetup f = prepareFrame(sphereScene(layer, spots));
        const Image gl = renderGl(f);
        EXPECT_TRUE(renderer_->lastEmptySpaceSkipping()[0]);
        EXPECT_EQ(gl.rgba, renderGlWithoutSkipping(f).rgba) << "skipping leaves out only samples that cannot win";
        test::expectMatchesReference(gl, f, 0.5, 3);
        EXPECT_GT(test::distinctColours(gl), 50u);
    }
}

TEST_F(GlRendererTest, CoarseSkippingLevelChangesNothing) {
    // 169 x 121 x 105 voxels (2.1 million: maximum and minimum skip): 21 x 15 x 13 blocks, so the
    // coarse level (4^3 blocks a cell) is 5 x 3 x 3 cells whose last ones along each axis also hold
    // the 1, 3 and 1 blocks left over. A dim smooth background; a bright spot, a dark dip and a
    // cloud's only opaque data lie in those left-over blocks, and a wall of data starts two voxels
    // past the first coarse cell (index 32 -> 34, outside the cell's range widened by one voxel),
    // so a ray leaping a coarse cell too far, or a coarse range missing a left-over block, loses them.
    const Dims3 dims{169, 121, 105};
    const double spacing = 2.0 / 168.0;
    auto field = test::constantVolume(dims, 0.0f, spacing, glm::dvec3(-1.0, -60.0 * spacing, -52.0 * spacing));
    {
        auto values = field->mutableValues<float>();
        const glm::dvec3 spot(150, 110, 100), dip(160, 100, 98);
        for (std::uint64_t z = 0; z < dims[2]; ++z)
            for (std::uint64_t y = 0; y < dims[1]; ++y)
                for (std::uint64_t x = 0; x < dims[0]; ++x) {
                    const glm::dvec3 q(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
                    const glm::dvec3 a = (q - spot) * spacing, b = (q - dip) * spacing;
                    double v = 0.3 * std::exp(-2.0 * glm::dot((q - 84.0) * spacing, (q - 84.0) * spacing)) +
                               0.95 * std::exp(-300.0 * glm::dot(a, a)) - 0.4 * std::exp(-300.0 * glm::dot(b, b));
                    if (x >= 34 && x <= 37 && y >= 20 && y <= 100) v = 0.8;
                    values[field->linearIndex(x, y, z)] = static_cast<float>(v);
                }
    }
    const auto withCoarse = [&](const FrameSetup& f) {
        renderer_->setCoarseSkipping(true);
        Image image = renderGl(f);
        renderer_->setCoarseSkipping(false);
        return image;
    };
    for (RenderMode mode : {RenderMode::Maximum, RenderMode::Minimum, RenderMode::Cloud}) {
        VolumeLayer layer = test::probeLayer("field", mode, -0.4, 1.1);
        layer.transferFunction = TransferFunction::preset("jet");
        if (mode == RenderMode::Cloud) layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.65, 0.0}, {0.66, 0.5}, {1.0, 0.6}});
        for (double step : {0.01, 0.023}) {
            SceneData s = sphereScene(layer, field);
            s.scene.render.stepSize = step;
            const FrameSetup f = prepareFrame(s);
            const Image gl = withCoarse(f);
            const std::string what = std::string(renderModeName(mode)) + ", step " + std::to_string(step);
            ASSERT_TRUE(renderer_->lastEmptySpaceSkipping().at(0)) << what;
            EXPECT_TRUE(renderer_->lastCoarseSkipping().at(0)) << what << ": the coarse level is used";
            const Image blocksOnly = renderGl(f);
            EXPECT_FALSE(renderer_->lastCoarseSkipping().at(0)) << what << ": off by default";
            EXPECT_EQ(gl.rgba, blocksOnly.rgba) << what << ": the coarse level leaves out only samples the blocks would";
            EXPECT_EQ(gl.rgba, renderGlWithoutSkipping(f).rgba) << what;
            test::expectModeMatchesReference(gl, f, mode, what);
            EXPECT_GT(test::distinctColours(gl), 20u) << what;
            test::keepImage(gl, "coarse-skipping-" + std::string(renderModeName(mode)));
        }
    }
}

TEST_F(GlRendererTest, ConditionsAndClippingMatchTheReference) {
    auto a = test::sphereVolume();
    auto b = test::fieldVolume([](const glm::dvec3& q) { return q.z; }, "height");
    VolumeLayer la = test::surfaceLayer("sphere", RenderMode::Boundary, 0.0);
    la.conditions = {LayerCondition{"height", -0.5, 0.4, false}};
    VolumeLayer lb = test::probeLayer("height", RenderMode::Maximum, -1.0, 1.0);
    lb.visible = false;
    SceneData s = test::makeScene({la, lb}, {a, b}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    s.scene.clipping.planes = {ClipPlane{true, {0, 0, 0}, {-0.3, -1, 0}, false, {"sphere"}}};
    s.scene.clipping.box = ClipBox{true, {0.5, -0.8, -2.0}, {2.0, 0.8, 2.0}, true, true, {}};
    const FrameSetup f = prepareFrame(s);
    test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
}

TEST_F(GlRendererTest, InterleavedCloudsMatchTheReference) {
    auto front = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-4.0 * glm::dot(q + glm::dvec3(0.3, 0, 0), q + glm::dvec3(0.3, 0, 0))); });
    auto back = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-4.0 * glm::dot(q - glm::dvec3(0.3, 0, 0), q - glm::dvec3(0.3, 0, 0))); });
    VolumeLayer red = test::probeLayer("red", RenderMode::Cloud, 0.0, 1.0);
    red.transferFunction = TransferFunction({{0.0, {1, 0.2, 0}}}, {{0.0, 0.0}, {1.0, 0.4}});
    red.cloud = CloudSettings{false, 0.05};
    VolumeLayer blue = red;
    blue.name = "blue";
    blue.transferFunction = TransferFunction({{0.0, {0, 0.3, 1}}}, {{0.0, 0.0}, {1.0, 0.4}});
    SceneData s = test::makeScene({red, blue}, {front, back}, nullptr, {-4, -1.5, 1.0}, {0, 0, 0}, 0.01, 96);
    s.scene.render.compositing = Compositing::Interleaved;
    const FrameSetup f = prepareFrame(s);
    test::expectMatchesReference(renderGl(f), f, 1.0, 0, 0.02);
}

TEST_F(GlRendererTest, MeshMaterialAndClippedModelMatchTheReference) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.02);
    s.mesh = test::wallAt(-2.0f);
    s.scene.model = ModelSettings{"wall.obj", {}};
    s.scene.model->material = Material{{0.2, 0.7, 0.3}, 1.0, 0.5, 0.9, 0.6, 12.0};
    s.scene.model->overrideColour = true;
    s.scene.clipping.planes = {ClipPlane{true, {0, 0, 0.5}, {0, 0.2, 1}, true, {}}};
    s.scene.light.direction = {-1.0, 0.3, 0.4};
    const FrameSetup f = prepareFrame(s);
    test::expectMatchesReference(renderGl(f), f, 0.5, 3);
}

namespace {

/// A two-step series (step times 0 and 1, the index) over the box [-1, 1]^3: @p first and @p second.
std::shared_ptr<Volume> twoStepSeries(const Volume& first, const Volume& second) {
    return test::timeSeries({std::make_shared<const Volume>(first), std::make_shared<const Volume>(second)});
}

/// @p data at scene time @p time, interpolated linearly.
SceneData atTime(SceneData data, double time) {
    data.scene.time = SceneTime{time, TimeInterpolation::Linear};
    return data;
}

}  // namespace

TEST_F(GlRendererTest, TimeBlendMatchesTheReferenceInEveryMode) {
    // Two different fields blended 0.7 : 0.3: a sphere and a shifted, larger one.
    const auto series = twoStepSeries(*test::sphereVolume(0.5),
                                      *test::fieldVolume([](const glm::dvec3& q) { return 0.8 - glm::length(q - glm::dvec3(0.0, 0.3, 0.1)); }));
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        const VolumeLayer layer = test::everyModeLayer("series", mode);
        const FrameSetup f = prepareFrame(atTime(sphereScene(layer, series), 0.3));
        ASSERT_EQ(f.layers.size(), 1u);
        ASSERT_TRUE(f.layers[0].blended());
        EXPECT_FLOAT_EQ(f.layers[0].timeBlend, 0.3f);
        const Image gl = renderGl(f);
        test::expectModeMatchesReference(gl, f, mode, "time blend");  // the file header's tolerances
        const Image first = renderGl(prepareFrame(atTime(sphereScene(layer, series), 0.0)));
        EXPECT_GT(test::compareImages(gl, first).meanAbs, 0.5) << "the second step shows";
        EXPECT_GT(test::distinctColours(gl), 20u);
        if (const char* dir = std::getenv("BAUVOX_TEST_IMAGES")) {  // for looking at them
            writePng(gl, std::filesystem::path(dir) / ("blend-" + std::string(renderModeName(mode)) + ".png"));
            writePng(first, std::filesystem::path(dir) / ("step0-" + std::string(renderModeName(mode)) + ".png"));
        }
    }
}

TEST_F(GlRendererTest, BlendingTwoConstantStepsEqualsTheBlendedValue) {
    // Steps of 0.2 and 0.6 at weight 0.3 hold 0.32 everywhere: the picture is that of a volume of 0.32.
    for (RenderMode mode : {RenderMode::Accumulation, RenderMode::Maximum, RenderMode::Average, RenderMode::CrossSection}) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        SceneData blended = test::slabScene(mode, 1.0, 0.01);
        blended.volumes[0] = twoStepSeries(*test::constantVolume({21, 21, 21}, 0.2f, 0.1, glm::dvec3(-1.0)),
                                           *test::constantVolume({21, 21, 21}, 0.6f, 0.1, glm::dvec3(-1.0)));
        SceneData single = test::slabScene(mode, 1.0, 0.01);
        single.volumes[0] = test::constantVolume({21, 21, 21}, 0.32f, 0.1, glm::dvec3(-1.0));
        const FrameSetup fb = prepareFrame(atTime(blended, 0.3));
        const FrameSetup fs = prepareFrame(single);
        const Image gl = renderGl(fb);
        const test::ImageDifference d = test::compareImages(gl, renderGl(fs));
        EXPECT_LE(d.maxAbs, 1) << "GL blend vs GL single step";
        EXPECT_LE(test::compareImages(ReferenceRenderer().render(fb), ReferenceRenderer().render(fs)).maxAbs, 1) << "the same on the CPU";
        EXPECT_GT(test::distinctColours(gl), 1u);
    }
    // 8-bit steps (two-channel normalised texture): 50 and 150 at 0.3 are 80.
    Volume low({21, 21, 21}, ScalarType::UInt8), high({21, 21, 21}, ScalarType::UInt8), mid({21, 21, 21}, ScalarType::UInt8);
    for (Volume* v : {&low, &high, &mid}) {
        v->setSpacing(glm::dvec3(0.1));
        v->setOrigin(glm::dvec3(-1.0));
    }
    std::fill(low.mutableValues<std::uint8_t>().begin(), low.mutableValues<std::uint8_t>().end(), std::uint8_t{50});
    std::fill(high.mutableValues<std::uint8_t>().begin(), high.mutableValues<std::uint8_t>().end(), std::uint8_t{150});
    std::fill(mid.mutableValues<std::uint8_t>().begin(), mid.mutableValues<std::uint8_t>().end(), std::uint8_t{80});
    SceneData blended = test::slabScene(RenderMode::Maximum, 255.0, 0.01);
    blended.volumes[0] = twoStepSeries(low, high);
    SceneData single = test::slabScene(RenderMode::Maximum, 255.0, 0.01);
    single.volumes[0] = std::make_shared<Volume>(mid);
    EXPECT_LE(test::compareImages(renderGl(prepareFrame(atTime(blended, 0.3))), renderGl(prepareFrame(single))).maxAbs, 1);
}

TEST_F(GlRendererTest, PrefetchingTheNextStepChangesNothingButTheWait) {
    const auto series = twoStepSeries(*test::sphereVolume(0.5), *test::sphereVolume(0.7));
    VolumeLayer layer = test::surfaceLayer("series", RenderMode::Boundary, 0.0);
    const SceneData scene = sphereScene(layer, series);
    const FrameSetup now = prepareFrame(atTime(scene, 0.0));
    const FrameSetup next = prepareFrame(atTime(scene, 1.0));
    const Image fresh = renderGl(next);  // the second step, uploaded by the frame itself

    renderer_->render(now);
    const std::size_t hits = renderer_->prefetchHits(), misses = renderer_->textureMisses();
    renderer_->prefetch(next);
    renderer_->render(next);
    EXPECT_EQ(renderer_->prefetchHits(), hits + 1) << "the frame found the step staged or uploaded ahead";
    EXPECT_EQ(renderer_->textureMisses(), misses) << "and uploaded nothing itself";
    EXPECT_EQ(renderer_->readImage().rgba, fresh.rgba);
}
