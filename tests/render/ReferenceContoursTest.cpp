// Contours in the CPU reference: the closed form of a linear field's iso-lines on a cut plane that
// faces the camera (where each line lies, how wide it is, nothing between), contours of another
// layer on a boundary surface, no line where the source has no data, and what prepareFrame carries.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/trigonometric.hpp>

#include "RenderTestScenes.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;
using RR = ReferenceRenderer;

namespace {

constexpr double kFovY = 30.0;  // makeScene's camera
constexpr int kSize = 64;

/// v = y on [-1, 1]^3 cut at x = 0, seen along +x from 5 m: the plane faces the camera, so the
/// pixel column's centre x + 0.5 sees y = -5 tan(15 deg) nx (the camera's right is -y) and one
/// pixel is 10 tan(15 deg) / 64 m wide everywhere on it.
SceneData rampCut(std::optional<ContourSettings> contours) {
    VolumeLayer layer = test::probeLayer("ramp", RenderMode::CrossSection, -1.0, 1.0);
    layer.cuts[0] = CutPlane{true, 0.0};
    layer.contours = contours;
    return test::makeScene({layer}, {test::fieldVolume([](const glm::dvec3& p) { return p.y; }, "ramp")}, nullptr, {-5, 0, 0},
                           {0, 0, 0}, 0.01, kSize);
}

double columnY(double fragX) {
    const double nx = fragX / kSize * 2.0 - 1.0;
    return -5.0 * std::tan(glm::radians(0.5 * kFovY)) * nx;
}

double pixelMetres() { return 10.0 * std::tan(glm::radians(0.5 * kFovY)) / kSize; }

/// The closed-form share of the pixel the line covers at value v: distance to the nearest level in
/// pixels against half the width, with the one-pixel smooth edge.
double expectedCover(double v, const ContourSettings& c) {
    const double level = c.base + std::floor((v - c.base) / c.step + 0.5) * c.step;
    const double distancePx = std::abs(v - level) / pixelMetres();  // |grad v| = 1 along the plane
    return std::clamp(0.5 * c.widthPx + 0.5 - distancePx, 0.0, 1.0);
}

}  // namespace

TEST(Contours, ALinearFieldsLinesLieAtTheLevelsWithTheirWidth) {
    for (const double width : {1.0, 2.0, 4.5}) {
        const ContourSettings c{"", 0.5, 0.1, width, {1.0, 0.0, 0.0, 1.0}};  // 12 pixels apart
        const FrameSetup with = prepareFrame(rampCut(c));
        const FrameSetup without = prepareFrame(rampCut(std::nullopt));
        ASSERT_TRUE(with.layers[0].contours.enabled());
        const auto pWith = RR::prepare(with), pWithout = RR::prepare(without);
        int full = 0, partial = 0, clear = 0;
        std::vector<int> fullColumns;
        for (const float fy : {10.5f, 32.5f, 50.5f}) {
            for (int x = 0; x < kSize; ++x) {
                const float fx = static_cast<float>(x) + 0.5f;
                const double y = columnY(fx);
                if (std::abs(y) > 0.98) continue;  // the box's edge
                const glm::vec3 d = with.rays.direction(fx, fy);
                const auto lined = RR::boundedHit(pWith, 0, d, kNoHit);
                const auto plain = RR::boundedHit(pWithout, 0, d, kNoHit);
                ASSERT_TRUE(lined.hit && plain.hit);
                const double cover = expectedCover(y, c);
                // Red over the layer's grey: green and blue fall with the cover, red rises.
                EXPECT_NEAR(lined.colour.g, plain.colour.g * (1.0 - cover), 2e-3) << "width " << width << " column " << x << " y " << y;
                EXPECT_NEAR(lined.colour.r, plain.colour.r + (1.0 - plain.colour.r) * cover, 2e-3) << "width " << width << " column " << x;
                if (cover == 0.0) {
                    EXPECT_EQ(lined.colour, plain.colour) << "between the lines the section is untouched (column " << x << ")";
                    ++clear;
                } else if (cover == 1.0) {
                    ++full;
                    if (fy == 32.5f) fullColumns.push_back(x);
                } else {
                    ++partial;
                }
            }
        }
        EXPECT_GT(clear, 0);
        if (width <= 2.0) {
            EXPECT_GT(clear, full + partial) << "the lines are thin";
        }
        EXPECT_GT(partial, 0) << "the edge is smooth";
        if (width >= 2.0) {
            // Every level inside the box has a fully covered column, at the column the camera puts it.
            int levelsSeen = 0;
            for (double level = -0.9; level < 0.98; level += 0.5) {
                const double column = (1.0 - level / (5.0 * std::tan(glm::radians(0.5 * kFovY)))) * 0.5 * kSize - 0.5;
                const bool found = std::any_of(fullColumns.begin(), fullColumns.end(), [&](int x) { return std::abs(x - column) <= 0.5 * width; });
                EXPECT_TRUE(found) << "level " << level << " at column " << column;
                ++levelsSeen;
            }
            EXPECT_EQ(levelsSeen, 4);
        }
    }
}

TEST(Contours, TheLinesAlphaBlendsOverTheSection) {
    const ContourSettings c{"", 0.25, 0.1, 3.0, {0.0, 0.0, 1.0, 0.5}};
    const auto p = RR::prepare(prepareFrame(rampCut(c)));
    const auto plain = RR::prepare(prepareFrame(rampCut(std::nullopt)));
    // Column on the level y = 0.1: nx = -0.1 / (5 tan 15) -> fragX.
    const float fx = static_cast<float>((1.0 - 0.1 / (5.0 * std::tan(glm::radians(0.5 * kFovY)))) * 0.5 * kSize);
    const glm::vec3 d = p.frame.rays.direction(fx, 32.5f);
    const auto lined = RR::boundedHit(p, 0, d, kNoHit);
    const auto base = RR::boundedHit(plain, 0, d, kNoHit);
    EXPECT_NEAR(lined.colour.r, 0.5 * base.colour.r, 1e-4);
    EXPECT_NEAR(lined.colour.b, 0.5 * base.colour.b + 0.5, 1e-4);
}

TEST(Contours, OfAnotherLayerOnABoundaryAndNoneWhereItHasNoData) {
    // A sphere's surface, contoured by a ramp z whose box covers only its upper half ([-1, 1]^2 x [0, 1]).
    auto ramp = test::constantVolume({21, 21, 11}, 0.0f, 0.1, glm::dvec3(-1.0, -1.0, 0.0));
    for (std::uint64_t z = 0; z < 11; ++z)
        for (std::uint64_t y = 0; y < 21; ++y)
            for (std::uint64_t x = 0; x < 21; ++x) ramp->mutableValues<float>()[ramp->linearIndex(x, y, z)] = 0.1f * static_cast<float>(z);
    VolumeLayer sphere = test::surfaceLayer("sphere", RenderMode::Boundary, 0.0);
    sphere.contours = ContourSettings{"height", 0.2, 0.0, 2.0, {1.0, 0.0, 0.0, 1.0}};
    VolumeLayer height = test::probeLayer("height", RenderMode::Maximum, 0.0, 1.0);
    height.visible = false;
    const SceneData s = test::makeScene({sphere, height}, {test::sphereVolume(0.8), ramp}, nullptr, {-4, 0, 0}, {0, 0, 0}, 0.005, 96);
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.layers.size(), 2u);
    EXPECT_FALSE(f.layers[1].drawn) << "the contour source is carried along, not drawn";
    EXPECT_EQ(f.layers[0].contours.source, 1);
    EXPECT_NEAR(f.layers[0].contours.spacing, 0.1f, 1e-6f) << "central differences one source voxel wide";
    const auto p = RR::prepare(f);
    int red = 0, redBelow = 0, farFromLevel = 0;
    for (int y = 0; y < 96; ++y) {
        for (int x = 0; x < 96; ++x) {
            const glm::vec3 d = f.rays.direction(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
            const auto hit = RR::boundedHit(p, 0, d, kNoHit);
            if (!hit.hit || hit.colour.r <= hit.colour.g + 0.5f) continue;  // not (mostly) line
            ++red;
            const glm::vec3 point = f.rays.eye + hit.distance * d;
            if (point.z < -0.02f) ++redBelow;
            // On the line the height is near a level: within a few pixels' worth of height.
            const float level = 0.2f * std::round(point.z / 0.2f);
            if (std::abs(point.z - level) > 0.06f) ++farFromLevel;
        }
    }
    EXPECT_GT(red, 50);
    EXPECT_EQ(redBelow, 0) << "no line where the height layer has no data";
    EXPECT_EQ(farFromLevel, 0);
}

TEST(Contours, ADerivedLayerIsASource) {
    VolumeLayer cut = test::probeLayer("cut", RenderMode::CrossSection, -1.0, 1.0);
    cut.cuts[0] = CutPlane{true, 0.0};
    cut.contours = ContourSettings{"double", 0.5, 0.1, 2.0, {1.0, 0.0, 0.0, 1.0}};
    VolumeLayer twice = test::probeLayer("double", RenderMode::Maximum, -2.0, 2.0);
    twice.expression = "ramp * 2";
    twice.visible = false;
    VolumeLayer ramp = test::probeLayer("ramp", RenderMode::Maximum, -1.0, 1.0);
    ramp.visible = false;
    const auto field = test::fieldVolume([](const glm::dvec3& p) { return p.y; }, "ramp");
    SceneData s = test::makeScene({cut, twice, ramp}, {field, nullptr, field}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.01, kSize);
    evaluateDerivedLayers(s);
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.layers.size(), 3u);
    ASSERT_TRUE(f.layers[1].derived());
    EXPECT_EQ(f.layers[0].contours.source, 1);
    // 2y at levels 0.1 + 0.5 k is y at 0.05 + 0.25 k, with twice the gradient: the same lines as
    // a step of 0.25 from 0.05 on y itself.
    const auto p = RR::prepare(f);
    const ContourSettings same{"", 0.25, 0.05, 2.0, {1.0, 0.0, 0.0, 1.0}};
    const auto plain = RR::prepare(prepareFrame(rampCut(std::nullopt)));
    for (int x = 4; x < kSize - 4; ++x) {
        const float fx = static_cast<float>(x) + 0.5f;
        if (std::abs(columnY(fx)) > 0.98) continue;
        const glm::vec3 d = f.rays.direction(fx, 32.5f);
        const auto lined = RR::boundedHit(p, 0, d, kNoHit);
        const auto base = RR::boundedHit(plain, 0, d, kNoHit);
        ASSERT_TRUE(lined.hit && base.hit);
        EXPECT_NEAR(lined.colour.g, base.colour.g * (1.0 - expectedCover(columnY(fx), same)), 2e-3) << "column " << x;
    }
}
