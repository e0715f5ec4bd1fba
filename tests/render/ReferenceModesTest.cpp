// Closed-form checks of the bounded modes, the transparent and cloud modes, conditions and
// clipping in the CPU reference renderer (the GL renderer is compared against it separately).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/trigonometric.hpp>

#include "RenderTestScenes.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;
using RR = ReferenceRenderer;

namespace {
glm::vec3 rayThrough(const FrameSetup& f, float x, float y) { return f.rays.direction(x, y); }
glm::vec3 centralRay(const FrameSetup& f) { return rayThrough(f, 0.5f * f.width, 0.5f * f.height); }
}  // namespace

TEST(BoundaryMode, HitDepthAndNormalMatchTheAnalyticSphere) {
    SceneData s = test::makeScene({test::surfaceLayer("sphere", RenderMode::Boundary, 0.0)}, {test::sphereVolume()},
                                  nullptr, {-5, 0.3, 0.2}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    const auto p = RR::prepare(f);
    double refinedError = 0.0, unrefinedError = 0.0, worstAngle = 0.0;
    int rays = 0;
    for (float y = 2.5f; y < 64.0f; y += 4.0f) {
        for (float x = 2.5f; x < 64.0f; x += 4.0f) {
            const glm::vec3 d = rayThrough(f, x, y);
            const double expected = test::raySphere(glm::dvec3(f.rays.eye), glm::dvec3(d), 0.8);
            const auto hit = RR::boundedHit(p, 0, d, kNoHit);
            // Distance of the ray from the centre: grazing rays (within a voxel of tangency) may go either way.
            const double miss = glm::length(glm::cross(glm::dvec3(f.rays.eye), glm::dvec3(d)));
            if (miss > 0.85) {
                EXPECT_FALSE(hit.hit) << x << "," << y;
            }
            if (expected < 0.0 || miss > 0.75) continue;
            ASSERT_TRUE(hit.hit) << x << "," << y;
            const auto unrefined = RR::boundedHit(p, 0, d, kNoHit, false);
            refinedError += std::abs(hit.distance - expected);
            unrefinedError += std::abs(unrefined.distance - expected);
            const glm::dvec3 point = glm::dvec3(f.rays.eye) + expected * glm::dvec3(d);
            const double angle = std::acos(std::clamp(glm::dot(glm::normalize(point), glm::dvec3(hit.normal)), -1.0, 1.0));
            worstAngle = std::max(worstAngle, angle);
            ++rays;
        }
    }
    ASSERT_GT(rays, 50);
    refinedError /= rays;
    unrefinedError /= rays;
    EXPECT_LT(refinedError, 1e-3) << "mean hit-depth error with refinement (m)";
    EXPECT_LT(refinedError, 0.25 * unrefinedError) << "refinement beats the first sample above the threshold";
    EXPECT_LT(glm::degrees(worstAngle), 2.0) << "largest normal error (degrees)";
    std::printf("[ measured ] sphere r = 0.8, voxel 0.05 m, step 0.01 m: mean depth error %.2e m refined, %.2e m unrefined; worst normal %.2f deg\n",
                refinedError, unrefinedError, glm::degrees(worstAngle));
}

TEST(BoundaryMode, ASegmentStartingInsideIsCappedAtTheBox) {
    // The whole box is above the threshold: the ray hits the box face it enters through.
    SceneData s = test::makeScene({test::surfaceLayer("slab", RenderMode::Boundary, 0.1)},
                                  {test::constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0))}, nullptr,
                                  {-5, 0, 0}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    const auto hit = RR::boundedHit(RR::prepare(f), 0, centralRay(f), kNoHit);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance, 4.0, 1e-5);
}

TEST(TransparentBoundaryMode, MeetsAHollowShellExactlyTwicePerCentralRay) {
    auto shell = test::fieldVolume([](const glm::dvec3& p) { return glm::length(p); });
    VolumeLayer layer = test::surfaceLayer("shell", RenderMode::TransparentBoundary, 0.6, 0.5);
    const SceneData s = test::makeScene({layer}, {shell}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    const auto p = RR::prepare(f);
    const auto r = RR::integrateLayer(p, 0, centralRay(f), kNoHit);
    EXPECT_EQ(r.hits, 2);
    EXPECT_NEAR(r.rgba.a, 1.0 - 0.5 * 0.5, 1e-6);
    // A ray that misses the shell meets nothing; max_hits caps the count.
    EXPECT_EQ(RR::integrateLayer(p, 0, rayThrough(f, 0.5f, 0.5f), kNoHit).hits, 0);
    SceneData capped = s;
    capped.scene.volumes[0].maxHits = 1;
    const FrameSetup fc = prepareFrame(capped);
    EXPECT_EQ(RR::integrateLayer(RR::prepare(fc), 0, centralRay(fc), kNoHit).hits, 1);
}

TEST(TransparentOpaqueBoundaryMode, OpaqueSurfaceEndsTheRayBehindTheTransparentOne) {
    auto field = test::fieldVolume([](const glm::dvec3& p) { return 1.0 - glm::length(p); });
    VolumeLayer layer = test::surfaceLayer("both", RenderMode::TransparentOpaqueBoundary, 0.2, 0.4);  // r = 0.8
    layer.opaqueSurface.threshold = 0.6;                                                            // r = 0.4
    const SceneData s = test::makeScene({layer}, {field}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    const auto p = RR::prepare(f);
    const auto opaque = RR::boundedHit(p, 0, centralRay(f), kNoHit);
    ASSERT_TRUE(opaque.hit);
    EXPECT_NEAR(opaque.distance, 5.0 - 0.4, 2e-3);
    const auto transparent = RR::integrateLayer(p, 0, centralRay(f), opaque.distance);
    EXPECT_EQ(transparent.hits, 1) << "only the outer surface lies in front of the opaque one";
    EXPECT_NEAR(transparent.rgba.a, 0.4, 1e-6);
    EXPECT_NEAR(RR::tracePixel(p, 32.0f, 32.0f).distance, opaque.distance, 1e-6);
}

TEST(CrossSectionMode, ShowsTheExactValueOnThePlane) {
    // Trilinear interpolation reproduces a linear field exactly, so the plane's value is analytic.
    const auto f = [](const glm::dvec3& q) { return 2.0 * q.x + 3.0 * q.y - q.z + 1.0; };
    VolumeLayer layer = test::probeLayer("linear", RenderMode::CrossSection, -5.0, 7.0);
    layer.cuts[0] = CutPlane{true, 0.3};
    layer.cuts[2] = CutPlane{false, 0.0};
    const SceneData s = test::makeScene({layer}, {test::fieldVolume(f)}, nullptr, {-4, -1.0, 0.8}, {0, 0, 0}, 0.01);
    const FrameSetup frame = prepareFrame(s);
    const auto p = RR::prepare(frame);
    int checked = 0;
    for (float y = 1.5f; y < 64.0f; y += 5.0f) {
        for (float x = 1.5f; x < 64.0f; x += 5.0f) {
            const glm::vec3 d = rayThrough(frame, x, y);
            const double t = (0.3 - frame.rays.eye.x) / d.x;
            const glm::dvec3 point = glm::dvec3(frame.rays.eye) + t * glm::dvec3(d);
            const bool inside = std::abs(point.y) <= 1.0 && std::abs(point.z) <= 1.0;
            const auto hit = RR::boundedHit(p, 0, d, kNoHit);
            if (!inside) {
                EXPECT_FALSE(hit.hit && std::abs(hit.distance - t) < 1e-3);
                continue;
            }
            ASSERT_TRUE(hit.hit);
            EXPECT_NEAR(hit.distance, t, 1e-4);
            EXPECT_NEAR(hit.value, f(point), 2e-4);
            EXPECT_NEAR(hit.colour.r, (f(point) + 5.0) / 12.0, 1.0 / 255.0);
            ++checked;
        }
    }
    EXPECT_GT(checked, 40);
}

TEST(CrossSectionMode, TheNearestEnabledPlaneWins) {
    VolumeLayer layer = test::probeLayer("x", RenderMode::CrossSection, -1.0, 1.0);
    layer.cuts[0] = CutPlane{true, 0.5};
    layer.cuts[1] = CutPlane{true, std::nullopt};  // the middle: y = 0
    const SceneData s = test::makeScene({layer}, {test::fieldVolume([](const glm::dvec3& q) { return q.x; })}, nullptr,
                                        {-5, -5, 0}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    const auto hit = RR::boundedHit(RR::prepare(f), 0, centralRay(f), kNoHit);
    ASSERT_TRUE(hit.hit);
    // Along the diagonal the y = 0 plane is met at (0, 0, 0), before x = 0.5.
    EXPECT_NEAR(hit.distance, std::sqrt(50.0), 1e-4);
    EXPECT_NEAR(hit.value, 0.0, 1e-5);
}

TEST(Conditions, HideExactlyTheSamplesOutsideTheRange) {
    auto a = test::constantVolume({41, 41, 41}, 1.0f, 0.05, glm::dvec3(-1.0));
    auto b = test::fieldVolume([](const glm::dvec3& q) { return q.x; }, "ramp");
    VolumeLayer la = test::probeLayer("a", RenderMode::Accumulation, 0.0, 2.0);
    la.conditions = {LayerCondition{"b", 0.2, 0.6, false}};
    VolumeLayer lb = test::probeLayer("b", RenderMode::Maximum, -1.0, 1.0);
    lb.visible = false;
    const SceneData s = test::makeScene({la, lb}, {a, b}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.001);
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.layers.size(), 2u);
    EXPECT_FALSE(f.layers[1].drawn) << "the condition's source is carried along, not drawn";
    const auto r = RR::integrateLayer(RR::prepare(f), 0, centralRay(f), kNoHit);
    EXPECT_NEAR(r.value, 0.4, 2e-3) << "only 0.2 <= x <= 0.6 accumulates";
}

TEST(Conditions, OutsideTheOtherLayersBoxIsAChoice) {
    auto a = test::constantVolume({41, 41, 41}, 1.0f, 0.05, glm::dvec3(-1.0));
    auto b = test::constantVolume({11, 11, 11}, 5.0f, 0.1, glm::dvec3(-0.5));  // covers [-0.5, 0.5]^3
    VolumeLayer la = test::probeLayer("a", RenderMode::Accumulation, 0.0, 2.0);
    VolumeLayer lb = test::probeLayer("b", RenderMode::Maximum, 0.0, 10.0);
    lb.visible = false;
    for (bool passOutside : {false, true}) {
        la.conditions = {LayerCondition{"b", 4.0, 6.0, passOutside}};
        const SceneData s = test::makeScene({la, lb}, {a, b}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.001);
        const FrameSetup f = prepareFrame(s);
        const auto r = RR::integrateLayer(RR::prepare(f), 0, centralRay(f), kNoHit);
        EXPECT_NEAR(r.value, passOutside ? 2.0 : 1.0, 3e-3) << "passOutside " << passOutside;
    }
}

TEST(Clipping, ClippedRegionsContributeNothing) {
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.001);  // 0.5 over 2 m
    const auto valueWith = [&](const Clipping& clipping, std::optional<SubsetBox> subset = std::nullopt) {
        SceneData c = s;
        c.scene.clipping = clipping;
        c.scene.volumes[0].subset = subset;
        const FrameSetup f = prepareFrame(c);
        return RR::integrateLayer(RR::prepare(f), 0, centralRay(f), kNoHit).value;
    };
    EXPECT_NEAR(valueWith({}), 1.0, 1e-4);
    // A plane through the middle removing x > 0 from every layer: half the integral.
    EXPECT_NEAR(valueWith({{ClipPlane{true, {0, 0, 0}, {1, 0, 0}, false, {"*"}}}, std::nullopt}), 0.5, 1e-3);
    // The same plane for the model only, or disabled, leaves the layer alone.
    EXPECT_NEAR(valueWith({{ClipPlane{true, {0, 0, 0}, {1, 0, 0}, true, {}}}, std::nullopt}), 1.0, 1e-4);
    EXPECT_NEAR(valueWith({{ClipPlane{false, {0, 0, 0}, {1, 0, 0}, false, {"slab"}}}, std::nullopt}), 1.0, 1e-4);
    // A box removing [-0.25, 0.25]^3 takes 0.5 m out; keeping only its inside leaves that 0.5 m.
    EXPECT_NEAR(valueWith({{}, ClipBox{true, glm::dvec3(-0.25), glm::dvec3(0.25), true, false, {"slab"}}}), 0.75, 1e-3);
    EXPECT_NEAR(valueWith({{}, ClipBox{true, glm::dvec3(-0.25), glm::dvec3(0.25), false, false, {"slab"}}}), 0.25, 1e-3);
    // The Min/Max subset is exact: x in [-1, 0.5].
    EXPECT_NEAR(valueWith({}, SubsetBox{glm::dvec3(-1.0), {0.5, 1.0, 1.0}}), 0.75, 1e-5);
}

TEST(Clipping, AClippedWallNoLongerEndsTheRays) {
    SceneData s = test::slabScene(RenderMode::Accumulation, 2.0, 0.01);
    s.mesh = test::wallAt(-2.0f);
    s.scene.model = ModelSettings{"wall.obj", {}};
    const FrameSetup closed = prepareFrame(s);
    EXPECT_TRUE(RR::traceMesh(RR::prepare(closed), centralRay(closed)).hit);
    s.scene.clipping.planes = {ClipPlane{true, {-1.5, 0, 0}, {-1, 0, 0}, true, {}}};  // removes x < -1.5
    const FrameSetup open = prepareFrame(s);
    const auto p = RR::prepare(open);
    EXPECT_FALSE(RR::traceMesh(p, centralRay(open)).hit);
    EXPECT_NEAR(RR::integrateLayer(p, 0, centralRay(open), kNoHit).value, 1.0, 1e-4);
}

TEST(CloudMode, OpacityDoesNotChangeWhenTheStepHalves) {
    // Constant TF opacity 0.1 per 0.1 m over 2 m: 1 - 0.9^20.
    VolumeLayer layer = test::probeLayer("cloud", RenderMode::Cloud, 0.0, 1.0);
    layer.transferFunction = TransferFunction({{0.0, {1, 0.5, 0.2}}}, {{0.0, 0.1}});
    layer.cloud = CloudSettings{false, 0.1};
    const double expected = 1.0 - std::pow(0.9, 20.0);
    for (double step : {0.04, 0.02, 0.01, 0.005, 0.0025}) {
        SceneData s = test::makeScene({layer}, {test::constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0))}, nullptr,
                                      {-5, 0, 0}, {0, 0, 0}, step);
        const FrameSetup f = prepareFrame(s);
        const auto r = RR::integrateLayer(RR::prepare(f), 0, centralRay(f), kNoHit);
        EXPECT_NEAR(r.rgba.a, expected, 1e-4) << "step " << step;
        EXPECT_NEAR(r.rgba.r, 1.0, 1e-5);
    }
}

TEST(CloudMode, StopsEarlyOnceOpaque) {
    VolumeLayer layer = test::probeLayer("cloud", RenderMode::Cloud, 0.0, 1.0);
    layer.transferFunction = TransferFunction({{0.0, {1, 1, 1}}}, {{0.0, 1.0}});
    layer.cloud = CloudSettings{false, 0.1};
    SceneData s = test::makeScene({layer}, {test::constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0))}, nullptr,
                                  {-5, 0, 0}, {0, 0, 0}, 0.01);
    const FrameSetup f = prepareFrame(s);
    EXPECT_GE(RR::integrateLayer(RR::prepare(f), 0, centralRay(f), kNoHit).rgba.a, 0.995);
}

TEST(SeveralLayers, BoundedHitsOccludeEachOtherByDepth) {
    auto near = test::fieldVolume([](const glm::dvec3& q) { return 0.3 - glm::length(q - glm::dvec3(-0.5, 0, 0)); });
    auto far = test::fieldVolume([](const glm::dvec3& q) { return 0.3 - glm::length(q - glm::dvec3(0.5, 0, 0)); });
    VolumeLayer a = test::surfaceLayer("near", RenderMode::Boundary, 0.0);
    a.surface.material.colour = {1, 0, 0};
    VolumeLayer b = test::surfaceLayer("far", RenderMode::Boundary, 0.0);
    b.surface.material.colour = {0, 0, 1};
    for (bool swapped : {false, true}) {
        SceneData s = test::makeScene(swapped ? std::vector{b, a} : std::vector{a, b},
                                      swapped ? std::vector<std::shared_ptr<const Volume>>{far, near}
                                              : std::vector<std::shared_ptr<const Volume>>{near, far},
                                      nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01);
        s.scene.light.headlight = true;
        const auto px = RR::tracePixel(RR::prepare(prepareFrame(s)), 32.0f, 32.0f);
        EXPECT_NEAR(px.distance, 5.0 - 0.5 - 0.3, 2e-3);
        EXPECT_GT(px.colour.r, 0.2f);
        EXPECT_EQ(px.colour.b, 0.0f);
    }
}

TEST(SeveralLayers, InterleavedCloudsOccludeInDepthOrderMergeIsOrderFree) {
    // Two overlapping clouds along the ray: red in front (x < 0.2), blue behind (x > -0.2).
    auto front = test::constantVolume({13, 21, 21}, 0.5f, 0.1, {-1.0, -1.0, -1.0});
    auto back = test::constantVolume({13, 21, 21}, 0.5f, 0.1, {-0.2, -1.0, -1.0});
    VolumeLayer red = test::probeLayer("red", RenderMode::Cloud, 0.0, 1.0);
    red.transferFunction = TransferFunction({{0.0, {1, 0, 0}}}, {{0.0, 0.3}});
    red.cloud = CloudSettings{false, 0.1};
    VolumeLayer blue = red;
    blue.name = "blue";
    blue.transferFunction = TransferFunction({{0.0, {0, 0, 1}}}, {{0.0, 0.3}});
    SceneData s = test::makeScene({red, blue}, {front, back}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01);
    const glm::vec3 merged = RR::tracePixel(RR::prepare(prepareFrame(s)), 32.0f, 32.0f).colour;
    EXPECT_NEAR(merged.r, merged.b, 1e-4) << "merge: equal clouds weigh equally whatever their depth";
    s.scene.render.compositing = Compositing::Interleaved;
    const glm::vec3 interleaved = RR::tracePixel(RR::prepare(prepareFrame(s)), 32.0f, 32.0f).colour;
    EXPECT_GT(interleaved.r, 2.0f * interleaved.b) << "interleaved: the front cloud hides most of the back one";
}
