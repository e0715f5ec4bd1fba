// The RGBA operators between layers on the GPU: every operator against the CPU reference per pixel
// with GlModesTest's tolerances (along-ray: mean <= 0.5/255, max <= 3/255; clouds and surfaces:
// mean <= 1/255, at most 2% of pixels off by more than 8/255). The closed forms are checked on the
// CPU (ReferenceRgbaOperatorsTest).

#include <gtest/gtest.h>

#include <cstdio>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;

namespace {

/// Two overlapping Gaussian blobs seen obliquely (so every pixel mixes different opacities),
/// the first layer combined with the second by @p op.
SceneData blobs(RenderMode mode, RgbaOperator op, Compositing compositing = Compositing::Merge) {
    auto front = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-4.0 * glm::dot(q + glm::dvec3(0.3, 0.2, 0), q + glm::dvec3(0.3, 0.2, 0))); });
    auto back = test::fieldVolume([](const glm::dvec3& q) { return std::exp(-4.0 * glm::dot(q - glm::dvec3(0.3, 0.2, 0), q - glm::dvec3(0.3, 0.2, 0))); });
    VolumeLayer red = test::probeLayer("red", mode, 0.0, 1.0);
    red.transferFunction = TransferFunction({{0.0, {1, 0.2, 0}}}, {{0.0, 0.0}, {1.0, 0.7}});
    red.cloud = CloudSettings{false, 0.05};
    red.rgbaOperator = op;
    VolumeLayer blue = red;
    blue.name = "blue";
    blue.rgbaOperator = RgbaOperator::Merge;
    blue.transferFunction = TransferFunction({{0.0, {0, 0.3, 1}}}, {{0.0, 0.0}, {1.0, 0.6}});
    SceneData s = test::makeScene({red, blue}, {front, back}, nullptr, {-4, -1.5, 1.0}, {0, 0, 0}, 0.01, 96);
    s.scene.render.background = {0.3, 0.6, 0.3};
    s.scene.render.compositing = compositing;
    return s;
}

}  // namespace

TEST_F(GlRendererTest, EveryRgbaOperatorMatchesTheReference) {
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        for (RenderMode mode : {RenderMode::Maximum, RenderMode::Cloud}) {
            const FrameSetup f = prepareFrame(blobs(mode, t.op));
            test::expectModeMatchesReference(renderGl(f), f, mode, std::string(t.name));
        }
        const FrameSetup interleaved = prepareFrame(blobs(RenderMode::Cloud, t.op, Compositing::Interleaved));
        test::expectModeMatchesReference(renderGl(interleaved), interleaved, RenderMode::Cloud, std::string(t.name) + " interleaved");
    }
}

TEST_F(GlRendererTest, RgbaOperatorsWithATransparentSurfaceMatchTheReference) {
    // A transparent-boundary sphere (depth-ordered, per segment) atop a maximum projection (whole ray).
    VolumeLayer shell = test::surfaceLayer("sphere", RenderMode::TransparentBoundary, 0.0);
    shell.surface.material = Material{{0.9, 0.6, 0.3}, 0.5, 0.3, 0.8, 0.5, 24.0};
    shell.rgbaOperator = RgbaOperator::Atop;
    VolumeLayer maximum = test::probeLayer("max", RenderMode::Maximum, -0.8, 0.8);
    maximum.transferFunction = TransferFunction({{0.0, {0, 0.3, 1}}}, {{0.0, 0.0}, {1.0, 0.8}});
    SceneData s = test::makeScene({shell, maximum}, {test::sphereVolume(), test::sphereVolume()}, nullptr, {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, 96);
    const FrameSetup f = prepareFrame(s);
    test::expectModeMatchesReference(renderGl(f), f, RenderMode::TransparentBoundary, "atop over a projection");
}
