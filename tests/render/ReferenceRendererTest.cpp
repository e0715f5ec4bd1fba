#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "RenderTestScenes.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;
using namespace bauvox::render;

namespace {
/// The ray through the centre of a 64 x 64 frame's middle pixel... the exact centre line.
glm::vec3 centralRay(const FrameSetup& f) { return f.rays.direction(0.5f * f.width, 0.5f * f.height); }
}  // namespace

TEST(ReferenceRenderer, AccumulationOfAConstantSlabIsDensityTimesThickness) {
    for (double step : {0.01, 0.03, 0.07, 0.25}) {
        const FrameSetup f = prepareFrame(test::slabScene(RenderMode::Accumulation, 2.0, step));
        const auto p = ReferenceRenderer::prepare(f);
        const auto r = ReferenceRenderer::integrateLayer(p, 0, centralRay(f), kNoHit);
        ASSERT_TRUE(r.contributes);
        EXPECT_NEAR(r.value, 0.5 * 2.0, 1e-4) << "step " << step;
    }
}

TEST(ReferenceRenderer, AccumulationScaleMultipliesTheIntegral) {
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.05);
    s.scene.volumes[0].accumulation.scale = 0.25;
    const FrameSetup f = prepareFrame(s);
    const auto r = ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(f), 0, centralRay(f), kNoHit);
    EXPECT_NEAR(r.value, 0.25 * 0.5 * 2.0, 1e-5);
    // Grayscale TF over [0, 2] with full opacity: the grey level reads back value / 2.
    EXPECT_NEAR(r.rgba.r, r.value / 2.0, 1e-3);
    EXPECT_EQ(r.rgba.a, 1.0f);
}

TEST(ReferenceRenderer, MaximumMinimumAndAverageOfKnownFields) {
    SceneData s = test::slabScene(RenderMode::Maximum, 10.0, 0.02);
    s.volumes[0] = test::plateauVolume();
    for (auto [mode, expected, tolerance] : {std::tuple{RenderMode::Maximum, 7.0, 1e-5},
                                             std::tuple{RenderMode::Minimum, 1.0, 1e-5},
                                             // Mean over the 2 m path: 0.4 m at 7, 0.2 m ramping 1..7, 1.4 m at 1.
                                             std::tuple{RenderMode::Average, (0.4 * 7 + 0.2 * 4 + 1.4 * 1) / 2.0, 1e-3}}) {
        s.scene.volumes[0].mode = mode;
        const FrameSetup f = prepareFrame(s);
        const auto r = ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(f), 0, centralRay(f), kNoHit);
        EXPECT_NEAR(r.value, expected, tolerance) << renderModeName(mode);
    }
}

TEST(ReferenceRenderer, MeshDistanceEndsTheRays) {
    // A wall in the middle of the slab: only the first metre accumulates.
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.01);
    s.mesh = test::wallAt(0.0f);
    s.scene.model = ModelSettings{"wall.obj", {}};
    const FrameSetup f = prepareFrame(s);
    const auto p = ReferenceRenderer::prepare(f);
    const auto hit = ReferenceRenderer::traceMesh(p, centralRay(f));
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance, 5.0 - 0.01, 1e-4);
    const auto r = ReferenceRenderer::integrateLayer(p, 0, centralRay(f), hit.distance);
    EXPECT_NEAR(r.value, 0.5 * (1.0 - 0.01), 1e-4);
}

TEST(ReferenceRenderer, TheMeshHitNamesThePartOfTheTriangleHit) {
    // 16 boxes in a 4 x 4 grid facing the eye, each its own part (the hierarchy reorders the
    // triangles; the part must follow each triangle). Part 5 is hidden: its ray meets nothing.
    MeshBuilder b;
    const auto lowCorner = [](int k) { return glm::vec2(-2.0f + static_cast<float>(k % 4), -2.0f + static_cast<float>(k / 4)); };
    for (int k = 0; k < 16; ++k) {
        b.beginPart("box " + std::to_string(k), {0.5f, 0.5f, 0.5f, 1.0f}, "IfcColumn");
        const glm::vec2 c = lowCorner(k);
        b.addBox({-0.1f, c.x, c.y}, {0.1f, c.x + 0.8f, c.y + 0.8f});
    }
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.05);
    s.mesh = std::make_shared<const Mesh>(b.build());
    s.scene.model = ModelSettings{"boxes.obj", {"box 5"}};
    const FrameSetup f = prepareFrame(s);
    const auto p = ReferenceRenderer::prepare(f);
    for (int k = 0; k < 16; ++k) {
        const glm::vec2 c = lowCorner(k) + glm::vec2(0.3f, 0.55f);  // off the faces' diagonals
        const auto hit = ReferenceRenderer::traceMesh(p, glm::normalize(glm::vec3(-0.1f, c.x, c.y) - f.rays.eye));
        if (k == 5) {
            EXPECT_FALSE(hit.hit);
            continue;
        }
        ASSERT_TRUE(hit.hit) << k;
        EXPECT_EQ(hit.part, static_cast<std::size_t>(k));
        EXPECT_NEAR(hit.distance, glm::length(glm::vec3(-0.1f, c.x, c.y) - f.rays.eye), 1e-4);
    }
}

TEST(ReferenceRenderer, AWallInFrontHidesTheVolume) {
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.01);
    s.mesh = test::wallAt(-2.0f);
    s.scene.model = ModelSettings{"wall.obj", {}};
    s.scene.light.headlight = true;  // lit head-on: the wall shows ambient + diffuse = its albedo
    const FrameSetup f = prepareFrame(s);
    const auto p = ReferenceRenderer::prepare(f);
    EXPECT_FALSE(ReferenceRenderer::integrateLayer(p, 0, centralRay(f), ReferenceRenderer::traceMesh(p, centralRay(f)).distance).contributes);
    const Image image = ReferenceRenderer().render(f);
    EXPECT_NEAR(test::greyAt(image, 32, 32), 0.5, 1.0 / 255.0);
    // Hiding the wall lets the volume through.
    s.scene.model->hiddenParts = {"wall"};
    const Image open = ReferenceRenderer().render(prepareFrame(s));
    EXPECT_NEAR(test::greyAt(open, 32, 32), 0.5, 1.0 / 255.0);  // 1.0 of 2.0 over a black background
    EXPECT_NEAR(test::greyAt(open, 1, 1), 0.0, 1e-9);           // the slab does not reach the corner
}

TEST(ReferenceRenderer, MergeOperatorCombinesLayersOrderFree) {
    // Two slabs with constant opacity 0.5 (red) and 0.25 (blue) over a black background:
    // A = 1 - 0.5 * 0.75 = 0.625, C = (0.5 red + 0.25 blue) / 0.75, pixel = C * A.
    auto v = test::constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0));
    VolumeLayer red = test::probeLayer("red", RenderMode::Maximum, 0.0, 1.0);
    red.transferFunction = TransferFunction({{0.0, {1, 0, 0}}}, {{0.0, 0.5}});
    VolumeLayer blue = test::probeLayer("blue", RenderMode::Maximum, 0.0, 1.0);
    blue.transferFunction = TransferFunction({{0.0, {0, 0, 1}}}, {{0.0, 0.25}});
    for (bool swapped : {false, true}) {
        SceneData s = test::makeScene(swapped ? std::vector{blue, red} : std::vector{red, blue}, {v, v}, nullptr,
                                      {-5, 0, 0}, {0, 0, 0}, 0.05);
        const auto p = ReferenceRenderer::prepare(prepareFrame(s));
        const glm::vec3 c = ReferenceRenderer::shadePixel(p, 32.0f, 32.0f);
        EXPECT_NEAR(c.r, 0.625 * 0.5 / 0.75, 1e-5);
        EXPECT_NEAR(c.g, 0.0, 1e-6);
        EXPECT_NEAR(c.b, 0.625 * 0.25 / 0.75, 1e-5);
    }
}

TEST(ReferenceRenderer, NaNVoxelsCarryNoData) {
    SceneData s = test::slabScene(RenderMode::Average, 1.0, 0.01);
    auto v = test::constantVolume({21, 21, 21}, std::nanf(""), 0.1, glm::dvec3(-1.0));
    s.volumes[0] = v;
    const FrameSetup f = prepareFrame(s);
    EXPECT_FALSE(ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(f), 0, centralRay(f), kNoHit).contributes);
}

TEST(ReferenceRenderer, SampleSceneShowsRoomPersonAndAirFlow) {
    test::TempDir dir;
    const SceneData data = [&] {
        SceneData d;
        d.scene = samples::ventilated_room::scene(dir.path());
        d.mesh = std::make_shared<const Mesh>(samples::ventilated_room::buildMesh());
        d.volumes = {std::make_shared<const Volume>(samples::ventilated_room::airVelocity()),
                     std::make_shared<const Volume>(samples::ventilated_room::temperature())};
        return d;
    }();
    const Image image = ReferenceRenderer().render(prepareFrame(data, 96, 72));
    EXPECT_GT(test::distinctColours(image), 500u);
    // Somewhere the jet colours (saturated red/yellow from "jet") show over the grey walls.
    int saturated = 0;
    for (std::size_t p = 0; p < image.rgba.size(); p += 4) {
        const int r = image.rgba[p], g = image.rgba[p + 1], b = image.rgba[p + 2];
        saturated += (std::max({r, g, b}) - std::min({r, g, b})) > 120 ? 1 : 0;
    }
    EXPECT_GT(saturated, 100);
}

TEST(ReferenceRenderer, LinearTimeBlendOfTwoConstantStepsIsTheBlendedConstant) {
    // Steps 0.2 and 0.6 at times 10 s and 20 s; at 13 s the blend is 0.7 : 0.3, i.e. 0.32: the
    // accumulation along the central ray's 2 m is 0.64.
    SceneData data = test::slabScene(RenderMode::Accumulation, 1.0, 0.01);
    auto series = std::make_shared<Volume>(Dims3{21, 21, 21}, ScalarType::Float32, 2);
    series->setSpacing(glm::dvec3(0.1));
    series->setOrigin(glm::dvec3(-1.0));
    for (std::size_t s = 0; s < 2; ++s) {
        for (float& v : series->mutableValues<float>(s)) v = s == 0 ? 0.2f : 0.6f;
    }
    series->setTimes({10.0, 20.0});
    data.volumes[0] = series;
    data.scene.time = SceneTime{13.0, TimeInterpolation::Linear};
    const FrameSetup f = prepareFrame(data);
    ASSERT_TRUE(f.layers[0].blended());
    const auto r = ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(f), 0, centralRay(f), kNoHit);
    ASSERT_TRUE(r.contributes);
    EXPECT_NEAR(r.value, 0.32 * 2.0, 1e-4);
    data.scene.time.interpolation = TimeInterpolation::Nearest;
    const FrameSetup nearest = prepareFrame(data);
    EXPECT_NEAR(ReferenceRenderer::integrateLayer(ReferenceRenderer::prepare(nearest), 0, centralRay(nearest), kNoHit).value, 0.2 * 2.0, 1e-4)
        << "nearest: the 10 s step";
}
