// Brick streaming under a GPU memory budget (docs/design.md, "Streaming under a GPU memory budget"):
// a layer kept only as bricks whose bricks exceed the budget holds a third of them; the first frame
// draws stand-ins for the rest (not exact), the frames after it upload what it wanted, and the
// converged frame equals the unbudgeted one (every sample then reads the same brick texels; up to
// 2/255, as bricked vs dense, since a pool of another size rounds the filter's coordinate elsewhere)
// and the CPU reference (GlModesTest's tolerances), while the resident bytes stay within the budget; a camera moving along the
// bricks evicts the least recently used ones and stays exact; a budget below one brick is refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"
#include "VdbTestGrids.hpp"

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;
using bauvox::test::keepImage;

namespace {

constexpr std::uint64_t kBricksAlong = 12;

/// 384 x 32 x 32 samples 1 cm apart: a row of 12 bricks along x, each with a ball of its own height
/// (0.4 + 0.04 k - 0.08 per voxel from its centre, at least -0.5), so every brick is stored and no
/// two are alike.
std::shared_ptr<Volume> rowOfBalls() {
    const std::uint64_t nx = 32 * kBricksAlong, n = 32;
    auto v = test::constantVolume({nx, n, n}, 0.0f, 0.01, glm::dvec3(0.0));
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < n; ++z)
        for (std::uint64_t y = 0; y < n; ++y)
            for (std::uint64_t x = 0; x < nx; ++x) {
                const std::uint64_t k = x / 32;
                const glm::dvec3 c(32.0 * static_cast<double>(k) + 15.5, 15.5, 15.5);
                const double d = glm::length(glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) - c);
                values[v->linearIndex(x, y, z)] = static_cast<float>(std::max(-0.5, 0.4 + 0.04 * static_cast<double>(k) - 0.08 * d));
            }
    v->setName("balls");
    return v;
}

/// The row seen from the side (-y) at x = @p x through a 30 degree field of view, so a frame sees
/// about three of its twelve bricks; drawn from its bricks alone.
FrameSetup sideView(const VolumeLayer& layer, const std::shared_ptr<const Volume>& dense, const std::shared_ptr<const BrickedVolume>& bricks,
                    double x) {
    SceneData s = test::makeScene({layer}, {dense}, nullptr, {x, -0.8, 0.155}, {x, 0.155, 0.155}, 0.005, 96);
    s.scene.camera->fovYDegrees = 30.0;
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    FrameSetup f = prepareFrame(s);
    drawFromBricks(f, 0, bricks);
    return f;
}

VolumeLayer streamedLayer(RenderMode mode) {
    VolumeLayer layer = test::everyModeLayer("balls", mode);
    layer.cuts[1] = CutPlane{false, 0.0};
    return layer;
}

}  // namespace

class GlStreamingTest : public GlRendererTest {
protected:
    void TearDown() override {
        if (renderer_) renderer_->setGpuMemoryBudget(0);
    }
};

TEST_F(GlStreamingTest, ABudgetOfAThirdOfTheBricksConvergesToTheUnbudgetedFrameInMaximumCloudAndBoundary) {
    const auto dense = rowOfBalls();
    const auto bricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(*dense));
    ASSERT_EQ(bricks->storedBrickCount(), kBricksAlong);
    GlRenderer unlimited;
    unlimited.setGpuMemoryBudget(0);
    for (RenderMode mode : {RenderMode::Maximum, RenderMode::Cloud, RenderMode::Boundary}) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        const VolumeLayer layer = streamedLayer(mode);
        // Bricks 0-3 are loaded first; this view needs bricks 4-7.
        const FrameSetup f = sideView(layer, dense, bricks, 1.9);
        unlimited.render(f);
        const Image full = unlimited.readImage();
        EXPECT_EQ(unlimited.lastStreaming().layers, 0u);
        const std::uint64_t allBytes = unlimited.residentVolumeBytes();
        const std::uint64_t budget = allBytes / 3;
        renderer_->setGpuMemoryBudget(budget);

        renderer_->render(f);
        const BrickStreaming first = renderer_->lastStreaming();
        const Image standIns = renderer_->readImage();
        EXPECT_EQ(first.layers, 1u);
        EXPECT_FALSE(first.exact) << "the first frame draws stand-ins";
        EXPECT_GT(first.wanted, 0u);
        EXPECT_EQ(first.uploaded, first.wanted) << "a third of the row holds this view's bricks";
        EXPECT_EQ(first.bricks, kBricksAlong);
        EXPECT_EQ(first.slotCount, 3u);  // (a third of the bytes, the page table and the pool's spare cells in them)
        EXPECT_GT(test::compareImages(standIns, full).meanAbs, 0.0) << "stand-ins are not the bricks";
        EXPECT_LE(renderer_->residentVolumeBytes(), budget);

        const int draws = renderer_->renderExact(f);
        const Image converged = renderer_->readImage();
        EXPECT_GE(draws, 1);
        EXPECT_TRUE(renderer_->lastStreaming().exact);
        EXPECT_EQ(renderer_->lastStreaming().uploaded, 0u);
        const test::ImageDifference d = test::compareImages(converged, full);
        EXPECT_LE(d.maxAbs, 2) << "converged vs unbudgeted (a pool of another size rounds the filter's coordinate elsewhere)";
        test::expectModeMatchesReference(converged, f, mode, "streamed");
        EXPECT_LE(renderer_->residentVolumeBytes(), budget);
        EXPECT_GT(test::distinctColours(converged), 20u);
        std::printf("[ measured ] %s: budget %llu of %llu bytes, %zu slots of %zu bricks; first frame wanted %zu (mean %.2f/255 off), "
                    "exact after %d more draws, then %d/255 from the unbudgeted frame\n",
                    std::string(renderModeName(mode)).c_str(), static_cast<unsigned long long>(budget), static_cast<unsigned long long>(allBytes),
                    first.slotCount, first.bricks, first.wanted, test::compareImages(standIns, full).meanAbs, draws, d.maxAbs);
        keepImage(standIns, "streaming-stand-ins-" + std::string(renderModeName(mode)));
        keepImage(converged, "streaming-converged-" + std::string(renderModeName(mode)));
        renderer_->setGpuMemoryBudget(0);
    }
}

TEST_F(GlStreamingTest, ACameraMovingAlongTheBricksEvictsTheLeastRecentlyUsedAndStaysExact) {
    const auto dense = rowOfBalls();
    const auto bricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(*dense));
    GlRenderer unlimited;
    unlimited.setGpuMemoryBudget(0);
    const VolumeLayer layer = streamedLayer(RenderMode::Boundary);  // lit: the gradient pool streams too
    unlimited.render(sideView(layer, dense, bricks, 0.5));
    const std::uint64_t budget = unlimited.residentVolumeBytes() / 3;
    renderer_->setGpuMemoryBudget(budget);
    std::size_t evicted = 0, uploaded = 0;
    int worst = 0;
    for (double x = 0.5; x < 3.6; x += 0.5) {
        SCOPED_TRACE("camera at x = " + std::to_string(x));
        const FrameSetup f = sideView(layer, dense, bricks, x);
        renderer_->render(f);
        evicted += renderer_->lastStreaming().evicted;
        uploaded += renderer_->lastStreaming().uploaded;
        const int draws = renderer_->renderExact(f);
        EXPECT_LE(draws, 3);
        const Image streamed = renderer_->readImage();
        unlimited.render(f);
        const test::ImageDifference d = test::compareImages(streamed, unlimited.readImage());
        EXPECT_LE(d.maxAbs, 2) << "streamed vs unbudgeted (a pool of another size rounds the filter's coordinate elsewhere)";
        worst = std::max(worst, d.maxAbs);
        EXPECT_LE(renderer_->residentVolumeBytes(), budget);
    }
    EXPECT_GT(uploaded, 8u) << "the row's far bricks were streamed in";
    EXPECT_GT(evicted, 4u) << "bricks the camera left behind made room";
    std::printf("[ measured ] orbit of 7 views along the row: %zu bricks uploaded, %zu evicted; streamed vs unbudgeted at most %d/255\n",
                uploaded, evicted, worst);
}

TEST_F(GlStreamingTest, AFrameNeedingMoreBricksThanTheBudgetHoldsIsRefusedClearly) {
    const auto dense = rowOfBalls();
    const auto bricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(*dense));
    const VolumeLayer layer = streamedLayer(RenderMode::Maximum);
    // From far away every brick is in view: four slots cannot hold them.
    SceneData s = test::makeScene({layer}, {dense}, nullptr, {1.92, -6.0, 0.155}, {1.92, 0.155, 0.155}, 0.005, 64);
    FrameSetup f = prepareFrame(s);
    drawFromBricks(f, 0, bricks);
    GlRenderer unlimited;
    unlimited.setGpuMemoryBudget(0);
    unlimited.render(f);
    renderer_->setGpuMemoryBudget(unlimited.residentVolumeBytes() / 3);
    try {
        renderer_->renderExact(f);
        FAIL() << "expected the shortfall to be reported";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("the frame needs at least 12 bricks of volume \"balls\" at once"), std::string::npos) << what;
        EXPECT_NE(what.find("holds 3"), std::string::npos) << what;  // (a third of the bytes, the page table in them)
    }
}

TEST_F(GlStreamingTest, ABudgetBelowOneBrickIsRefusedNamingTheVolume) {
    const auto dense = rowOfBalls();
    const auto bricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(*dense));
    const FrameSetup f = sideView(streamedLayer(RenderMode::Maximum), dense, bricks, 1.9);
    renderer_->setGpuMemoryBudget(100 * 1024);  // one float brick is 154 KiB
    try {
        renderer_->render(f);
        FAIL() << "expected a budget below one brick to be refused";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("volume \"balls\": the GPU memory budget of 0.1 MiB cannot hold one brick"), std::string::npos) << what;
    }
}

TEST_F(GlStreamingTest, RenderAndBenchStreamASceneUnderGpuMemoryAndSayWhenAViewNeedsMore) {
    // Two balls 200 voxels apart, kept only as bricks under a 24 MiB cap (12 stored bricks), the far
    // ball seen alone: 2 MiB holds them all, 1 MiB 6 slots, fewer than the far ball's view needs.
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    const auto scene = dir.path() / "scene.json";
    std::ofstream(scene) << R"({"bauvox_scene": 1, "camera": {"position": [290, 160, 270], "target": [220, 220, 220]},
        "render": {"size": [64, 64], "step": 1.0, "background": [0, 0, 0], "gpu_memory_mb": 1},
        "volumes": [{"name": "balls", "file": "balls.vdb", "mode": "maximum", "value_range": [0, 1]}]})";
    ::setenv("BAUVOX_MEMORY_LIMIT_MB", "24", 1);
    const auto fits = test::runBauvox({"render", scene.string(), "-o", (dir.path() / "fits.png").string(), "--gpu-memory", "2"});
    const auto unlimited = test::runBauvox({"render", scene.string(), "-o", (dir.path() / "all.png").string(), "--gpu-memory", "16777216"});
    const auto short1 = test::runBauvox({"render", scene.string(), "-o", (dir.path() / "short.png").string()});
    const auto bench = test::runBauvox({"bench", scene.string(), "--frames", "2", "--warmup", "1"});
    ::unsetenv("BAUVOX_MEMORY_LIMIT_MB");
    ASSERT_EQ(fits.exitCode, 0) << fits.err;
    ASSERT_EQ(unlimited.exitCode, 0) << unlimited.err;
    EXPECT_EQ(test::compareImages(readPng(dir.path() / "fits.png"), readPng(dir.path() / "all.png")).maxAbs, 0);
    // The scene's 1 MiB: the frame needs more bricks than fit, and render says so instead of writing an inexact picture.
    EXPECT_EQ(short1.exitCode, 1);
    EXPECT_NE(short1.err.find("bricks of volume \"balls\" at once, the GPU memory budget of 1.0 MiB holds 6"), std::string::npos) << short1.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "short.png"));
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    const nlohmann::json line = nlohmann::json::parse(bench.out);
    ASSERT_TRUE(line.contains("streaming")) << bench.out;
    const nlohmann::json& s = line["streaming"];
    EXPECT_EQ(s["budget_bytes"], 1024 * 1024);
    EXPECT_EQ(s["slots"], 6);
    EXPECT_EQ(s["bricks"], 12);
    EXPECT_TRUE(s["frames_until_exact"].is_null());
    EXPECT_NE(s["shortfall"].get<std::string>().find("holds 6"), std::string::npos);
    EXPECT_EQ(s["inexact_frames"], 2);
    EXPECT_LE(line["gpu_volume_bytes"].get<std::uint64_t>(), 1024u * 1024u);
}
