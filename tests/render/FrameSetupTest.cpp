#include <gtest/gtest.h>

#include <glm/trigonometric.hpp>

#include "RenderTestScenes.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/FrameSetup.hpp"

using namespace bauvox;
using namespace bauvox::render;

TEST(FrameSetup, PixelRaysPassThroughTheTargetAndSpanTheFieldOfView) {
    const FrameSetup f = prepareFrame(test::slabScene(RenderMode::Maximum, 1.0, 0.01));
    const glm::vec3 centre = f.rays.direction(32.0f, 32.0f);
    EXPECT_NEAR(centre.x, 1.0f, 1e-6f);
    // The top edge of the image is half the vertical field of view (30 degrees) above the axis.
    const glm::vec3 top = f.rays.direction(32.0f, 64.0f);
    EXPECT_NEAR(std::acos(glm::dot(top, centre)), glm::radians(15.0f), 1e-5f);
    EXPECT_GT(top.z, 0.0f);
}

TEST(FrameSetup, RaysAgreeWithTheRasterisationMatrix) {
    const FrameSetup f = prepareFrame(test::slabScene(RenderMode::Maximum, 1.0, 0.01), 80, 40);
    for (auto [x, y] : {std::pair{0.5f, 0.5f}, std::pair{79.5f, 20.5f}, std::pair{10.5f, 39.5f}}) {
        const glm::vec3 p = f.rays.eye + 3.0f * f.rays.direction(x, y);
        const glm::vec4 clip = f.viewProjection * glm::vec4(p, 1.0f);
        EXPECT_NEAR((clip.x / clip.w * 0.5f + 0.5f) * 80.0f, x, 1e-3f);
        EXPECT_NEAR((clip.y / clip.w * 0.5f + 0.5f) * 40.0f, y, 1e-3f);
    }
}

TEST(FrameSetup, AutomaticStepIsHalfTheSmallestSpacing) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.0);
    EXPECT_NEAR(prepareFrame(s).stepSize, 0.05f, 1e-7f);
    // A scaled layer transform scales the spacing in building units.
    s.scene.volumes[0].transform = glm::dmat4(0.5);
    s.scene.volumes[0].transform[3][3] = 1.0;
    EXPECT_NEAR(prepareFrame(s).stepSize, 0.025f, 1e-7f);
}

TEST(FrameSetup, TinyStepIsWidenedToTheSampleLimit) {
    const FrameSetup f = prepareFrame(test::slabScene(RenderMode::Maximum, 1.0, 1e-7));
    EXPECT_GE(f.stepSize * (kMaxSamplesPerRay - 1), std::sqrt(3.0f) * 2.0f * 0.999f);
}

TEST(FrameSetup, HiddenAndInvisibleThingsAreLeftOut) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.01);
    s.mesh = test::wallAt(0.0f);
    s.scene.model = ModelSettings{"wall.obj", {"IfcWall"}};
    s.scene.volumes[0].visible = false;
    const FrameSetup f = prepareFrame(s);
    EXPECT_TRUE(f.layers.empty());
    ASSERT_EQ(f.partVisible.size(), 1u);
    EXPECT_EQ(f.partVisible[0], 0);
}

TEST(FrameSetup, ValueRangeDefaultsToTheVolumes) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.01);
    s.volumes[0] = test::plateauVolume();
    s.scene.volumes[0].valueRange.reset();
    const FrameSetup f = prepareFrame(s);
    EXPECT_EQ(f.layers[0].rangeMin, 1.0f);
    EXPECT_EQ(f.layers[0].rangeMax, 7.0f);
}

TEST(FrameSetup, RefusesTooManyLayersAndPreparesEveryMode) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.01);
    for (int i = 1; i <= kMaxLayers; ++i) {
        s.scene.volumes.push_back(test::probeLayer("layer " + std::to_string(i), RenderMode::Maximum, 0, 1));
        s.volumes.push_back(s.volumes[0]);
    }
    EXPECT_THROW(prepareFrame(s), Error);
    s.scene.volumes.resize(1);
    s.volumes.resize(1);
    for (RenderMode mode : allRenderModes()) {
        s.scene.volumes[0].mode = mode;
        const FrameSetup frame = prepareFrame(s);
        ASSERT_EQ(frame.layers.size(), 1u) << renderModeName(mode);
        EXPECT_EQ(frame.layers[0].needsGradient, traits(mode).gradient != GradientUse::Never) << renderModeName(mode);
    }
}

TEST(FrameSetup, AnInteractiveFrameIsTheFrameOfALongerStepThroughACoarserLevel) {
    // A cloud (opacity tables corrected for the step) beside a maximum layer (no correction).
    SceneData scene = test::makeScene({test::everyModeLayer("cloud", RenderMode::Cloud), test::probeLayer("max", RenderMode::Maximum, 0.0, 1.0)},
                                      {test::sphereVolume(), test::sphereVolume()}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.02);
    FrameSetup coarse = prepareFrame(scene);
    coarsenForInteraction(coarse, 4);
    scene.scene.render.stepSize = 0.08;
    const FrameSetup longer = prepareFrame(scene);
    EXPECT_FLOAT_EQ(coarse.stepSize, longer.stepSize);
    EXPECT_EQ(coarse.detailLevel, 2.0f);  // log2(4)
    EXPECT_EQ(longer.detailLevel, 0.0f);
    ASSERT_EQ(coarse.layers.size(), longer.layers.size());
    double largest = 0.0, cloudAlpha = 0.0;
    for (std::size_t l = 0; l < coarse.layers.size(); ++l) {
        ASSERT_EQ(coarse.layers[l].transferTable.size(), longer.layers[l].transferTable.size());
        for (std::size_t k = 0; k < coarse.layers[l].transferTable.size(); ++k) {
            const glm::vec4 a = coarse.layers[l].transferTable[k], b = longer.layers[l].transferTable[k];
            for (int c = 0; c < 4; ++c) largest = std::max(largest, static_cast<double>(std::abs(a[c] - b[c])));
            if (l == 0) cloudAlpha = std::max(cloudAlpha, static_cast<double>(b.a));
        }
    }
    EXPECT_LE(largest, 2e-6);
    EXPECT_GT(cloudAlpha, 0.1);  // the cloud's table is not trivially transparent

    FrameSetup same = prepareFrame(scene);
    coarsenForInteraction(same, 1);  // factor 1: the frame as it is
    EXPECT_EQ(same.stepSize, longer.stepSize);
    EXPECT_EQ(same.detailLevel, 0.0f);
    EXPECT_THROW(coarsenForInteraction(same, 0), Error);
}
