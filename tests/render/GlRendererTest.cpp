#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "RenderTestScenes.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;
using namespace bauvox::render;

#include "GlTestFixture.hpp"

using bauvox::test::GlRendererTest;

TEST_F(GlRendererTest, AccumulationOfAConstantSlabIsDensityTimesThickness) {
    // Integral 0.5 * 2 m = 1.0 on a grayscale TF over [0, 2]: mid grey on the central ray.
    const FrameSetup f = prepareFrame(test::slabScene(RenderMode::Accumulation, 2.0, 0.03));
    const Image image = renderGl(f);
    EXPECT_NEAR(test::greyAt(image, 32, 32), 0.5, 1.0 / 255.0);
    EXPECT_NEAR(test::greyAt(image, 0, 0), 0.0, 1e-9);  // outside the slab: the black background
    test::expectMatchesReference(image, f, 0.5, 2);
}

TEST_F(GlRendererTest, MaximumReturnsTheKnownMaximum) {
    SceneData s = test::slabScene(RenderMode::Maximum, 10.0, 0.02);
    s.volumes[0] = test::plateauVolume();
    const FrameSetup f = prepareFrame(s);
    const Image image = renderGl(f);
    EXPECT_NEAR(test::greyAt(image, 32, 32), 0.7, 1.0 / 255.0);
    test::expectMatchesReference(image, f, 0.5, 2);
}

TEST_F(GlRendererTest, MinimumAndAverageMatchTheReference) {
    SceneData s = test::slabScene(RenderMode::Minimum, 10.0, 0.02);
    s.volumes[0] = test::plateauVolume();
    for (RenderMode mode : {RenderMode::Minimum, RenderMode::Average}) {
        s.scene.volumes[0].mode = mode;
        const FrameSetup f = prepareFrame(s);
        test::expectMatchesReference(renderGl(f), f, 0.5, 2);
    }
}

TEST_F(GlRendererTest, AWallInFrontHidesTheVolume) {
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.01);
    s.mesh = test::wallAt(-2.0f);
    s.scene.model = ModelSettings{"wall.obj", {}};
    s.scene.light.headlight = true;
    FrameSetup f = prepareFrame(s);
    Image image = renderGl(f);
    EXPECT_NEAR(test::greyAt(image, 32, 32), 0.5, 1.0 / 255.0);  // the wall's grey, not the volume's
    test::expectMatchesReference(image, f, 0.5, 3);
    // A wall inside the slab ends the rays halfway: 0.5 * 0.99 m over [0, 2] plus nothing of the wall
    // shows through... except that an opaque TF covers it: the pixel is the TF grey of the half integral.
    s.mesh = test::wallAt(0.0f);
    f = prepareFrame(s);
    image = renderGl(f);
    EXPECT_NEAR(test::greyAt(image, 32, 32), 0.5 * 0.99 / 2.0, 1.5 / 255.0);
    test::expectMatchesReference(image, f, 0.5, 3);
}

TEST_F(GlRendererTest, EveryUploadFormatMatchesTheReference) {
    // 8- and 16-bit volumes go up as normalised textures, the rest as float.
    for (ScalarType type : {ScalarType::UInt8, ScalarType::UInt16, ScalarType::Int16, ScalarType::Int32, ScalarType::Float64}) {
        SCOPED_TRACE(std::string(scalarTypeName(type)));
        auto v = std::make_shared<Volume>(Dims3{16, 12, 10}, type);
        v->setSpacing(glm::dvec3(0.125));
        v->setOrigin({-1.0, -0.75, -0.6});
        visitScalarType(type, [&]<class T>(T) {
            auto values = v->mutableValues<T>();
            for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<T>((i * 7919) % 200);
        });
        SceneData s = test::makeScene({test::probeLayer("v", RenderMode::Average, 0.0, 200.0)}, {v}, nullptr,
                                      {-3.0, -2.0, 1.5}, {0, 0, 0}, 0.02);
        s.scene.volumes[0].transferFunction = TransferFunction::preset("viridis");
        const FrameSetup f = prepareFrame(s);
        test::expectMatchesReference(renderGl(f), f, 0.75, 8);
    }
}

TEST_F(GlRendererTest, MergedLayersMatchTheReference) {
    auto a = test::plateauVolume();
    auto b = test::constantVolume({11, 31, 11}, 0.6f, 0.1, {-0.5, -1.5, -0.5});
    VolumeLayer la = test::probeLayer("a", RenderMode::Maximum, 0.0, 8.0);
    la.transferFunction = TransferFunction::preset("jet");
    VolumeLayer lb = test::probeLayer("b", RenderMode::Accumulation, 0.0, 2.0);
    lb.transferFunction = TransferFunction::preset("cool-warm");
    lb.transferFunction.setOpacityKnots({{0.0, 0.0}, {1.0, 0.6}});
    const SceneData s = test::makeScene({la, lb}, {a, b}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.02, 96);
    const FrameSetup f = prepareFrame(s);
    test::expectMatchesReference(renderGl(f), f, 1.0, 12);
}

TEST_F(GlRendererTest, SampleSceneMatchesTheReferenceAt128) {
    test::TempDir dir;
    const SceneData data = importers::loadSceneFile(samples::writeSamples(dir.path())[0]);
    const FrameSetup f = prepareFrame(data, 128, 128);
    const Image gl = renderGl(f);
    const Image cpu = ReferenceRenderer().render(f);
    const test::ImageDifference d = test::compareImages(gl, cpu);
    // Stated tolerance: mean absolute error at most 1/255 per channel; a few silhouette pixels may
    // differ more (rasterisation vs. ray tracing at exact edges), but no more than 1% of them.
    EXPECT_LE(d.meanAbs, 1.0);
    EXPECT_LE(d.fractionOver8, 0.01);
    EXPECT_GT(test::distinctColours(gl), 1000u) << "the picture is not blank or uniform";
    std::printf("[ GL/CPU   ] sample scene 128x128: mean %.3f, max %d, %.2f%% of pixels off by > 8\n", d.meanAbs,
                d.maxAbs, 100.0 * d.fractionOver8);
}

TEST_F(GlRendererTest, ResizingAndReuseGiveTheSameImage) {
    const FrameSetup small = prepareFrame(test::slabScene(RenderMode::Accumulation, 2.0, 0.03), 32, 32);
    const FrameSetup large = prepareFrame(test::slabScene(RenderMode::Accumulation, 2.0, 0.03), 64, 48);
    const Image first = renderGl(small);
    EXPECT_EQ(renderGl(large).width, 64);
    EXPECT_EQ(renderGl(small).rgba, first.rgba);
}

TEST_F(GlRendererTest, BandsDrawnOneAfterAnotherGiveTheWholeFrame) {
    // The viewer's progressive frame: uneven bands, bottom to top, over a different frame left in
    // the framebuffer, give exactly the frame drawn at once.
    test::TempDir dir;
    const SceneData data = importers::loadSceneFile(samples::writeSamples(dir.path())[0]);
    const FrameSetup f = prepareFrame(data, 96, 80);
    const Image whole = renderGl(f);
    SceneData other = data;
    for (VolumeLayer& layer : other.scene.volumes) layer.visible = false;  // only the room
    renderGl(prepareFrame(other, 96, 80));
    // Only the first band drawn: the rest still shows the other frame.
    renderer_->renderRows(f, 0, 31);
    const Image partial = renderer_->readImage();
    EXPECT_NE(partial.rgba, whole.rgba);
    EXPECT_EQ(std::vector<std::uint8_t>(partial.rgba.end() - 96 * 4 * 31, partial.rgba.end()),
              std::vector<std::uint8_t>(whole.rgba.end() - 96 * 4 * 31, whole.rgba.end()))
        << "the band (the bottom 31 rows, the last of the top-first image) is the frame's";
    renderer_->renderRows(f, 31, 30);
    renderer_->renderRows(f, 61, 19);
    EXPECT_EQ(renderer_->readImage().rgba, whole.rgba);
}

namespace {

/// A sample scene's GL image @p gl of @p f against the CPU reference, with the samples' stated tolerance.
void expectSampleMatchesReference(const Image& gl, const FrameSetup& f, const char* label) {
    const Image cpu = ReferenceRenderer().render(f);
    const test::ImageDifference d = test::compareImages(gl, cpu);
    EXPECT_LE(d.meanAbs, 1.0);
    EXPECT_LE(d.fractionOver8, 0.01);
    EXPECT_GT(test::distinctColours(gl), 500u) << "not blank or uniform";
    std::printf("[ GL/CPU   ] %s %dx%d: mean %.3f, max %d, %.2f%% of pixels off by > 8\n", label, f.width, f.height, d.meanAbs,
                d.maxAbs, 100.0 * d.fractionOver8);
}

}  // namespace

TEST_F(GlRendererTest, ConcreteSpecimenMatchesTheReference) {
    // Two registered layers (georadar in metres, ultrasound in millimetres) over the rebar mesh.
    test::TempDir dir;
    const FrameSetup f = prepareFrame(importers::loadSceneFile(samples::concrete_specimen::write(dir / "concrete-specimen")), 160, 120);
    expectSampleMatchesReference(renderGl(f), f, "concrete specimen");
}

TEST_F(GlRendererTest, DaylitHouseMatchesTheReference) {
    // A cloud limited by its subset and a cross-section of one grid, a model clip plane that cuts
    // the model only, see-through glazing, an IFC4 model.
    test::TempDir dir;
    const FrameSetup f = prepareFrame(importers::loadSceneFile(samples::daylit_house::write(dir / "daylit-house")), 160, 120);
    expectSampleMatchesReference(renderGl(f), f, "daylit house");
}

TEST_F(GlRendererTest, InteractiveFramesSampleCoarserLevelsAndFullDetailStaysAsItWas) {
    // A 32^3 checkerboard (0 and 1 voxel by voxel): every 2^3 texel block of level 1 averages to
    // exactly 0.5, so the maximum along every ray through level 1 is 0.5; through level 0 it is near 1.
    auto checks = test::constantVolume({32, 32, 32}, 0.0f, 0.06, glm::dvec3(-0.93));
    for (std::uint64_t z = 0; z < 32; ++z)
        for (std::uint64_t y = 0; y < 32; ++y)
            for (std::uint64_t x = 0; x < 32; ++x) checks->mutableValues<float>()[checks->linearIndex(x, y, z)] = static_cast<float>((x + y + z) % 2);
    const SceneData scene = test::makeScene({test::probeLayer("checks", RenderMode::Maximum, 0.0, 1.0)}, {checks}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.02);
    const FrameSetup full = prepareFrame(scene);
    FrameSetup coarse = full;
    coarsenForInteraction(coarse, 2);

    const Image withoutLevels = renderGl(full);
    renderer_->setLevelOfDetail(true);
    const Image atLevel0 = renderGl(full);
    const Image atLevel1 = renderGl(coarse);
    // A lit surface and a cloud at full detail read the same texels with or without coarser levels.
    const SceneData sphere = test::makeScene({test::surfaceLayer("sphere", RenderMode::Boundary, 0.0)}, {test::sphereVolume()}, nullptr,
                                             {-3, 1, 1}, {0, 0, 0}, 0.02);
    const SceneData cloud = test::makeScene({test::everyModeLayer("sphere", RenderMode::Cloud)}, {test::sphereVolume()}, nullptr,
                                            {-3, 1, 1}, {0, 0, 0}, 0.02);
    const Image litWithLevels = renderGl(prepareFrame(sphere));
    const Image cloudWithLevels = renderGl(prepareFrame(cloud));
    renderer_->setLevelOfDetail(false);
    EXPECT_EQ(test::compareImages(litWithLevels, renderGl(prepareFrame(sphere))).maxAbs, 0);
    EXPECT_EQ(test::compareImages(cloudWithLevels, renderGl(prepareFrame(cloud))).maxAbs, 0);
    EXPECT_EQ(test::compareImages(atLevel0, withoutLevels).maxAbs, 0);
    // Without coarser levels the coarse frame's level is clamped to the only one: level 0.
    const Image coarseWithoutLevels = renderGl(coarse);
    test::keepImage(atLevel0, "lod_checks_level0");
    test::keepImage(atLevel1, "lod_checks_level1");

    EXPECT_GT(test::greyAt(atLevel0, 32, 32), 0.8);
    EXPECT_GT(test::greyAt(coarseWithoutLevels, 32, 32), 0.8);
    int covered = 0;
    for (int y = 0; y < atLevel1.height; ++y)
        for (int x = 0; x < atLevel1.width; ++x) {
            const double grey = test::greyAt(atLevel1, x, y);
            if (grey < 0.05) continue;  // the black background beside the box
            ++covered;
            ASSERT_NEAR(grey, 0.5, 1.5 / 255.0) << "pixel " << x << ", " << y;
        }
    EXPECT_GT(covered, 600);  // the box covers the middle of the 64 x 64 view
}
