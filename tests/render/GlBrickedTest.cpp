// Bricked layers on the GPU (docs/design.md, "Bricked volumes"): a layer drawn from a brick pool
// through its page table gives the dense texture's picture per pixel, and both the CPU reference's,
// in every mode (one step, two blended steps, derived layers over bricked operands); a volume longer
// than the GPU's 3D texture size renders bricked and matches the reference; skipping by brick
// ranges changes nothing (the boundary modes' leap over bricks below the threshold included); a layer
// kept only as bricks draws every mode, lit ones with the gradient computed from its bricks, as the
// same grid read densely does.
//
// Bricked vs dense tolerance: the two differ only in where the hardware filter's texture coordinate
// is rounded (pool vs whole texture), so along-ray modes and cross-sections agree to 2/255 per
// channel; surfaces and clouds, whose threshold crossings that rounding can move by one sample,
// to a mean of 0.3/255 with at most 0.5% of pixels off by more than 8/255.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "GlTestFixture.hpp"
#include "RenderTestScenes.hpp"
#include "VdbTestGrids.hpp"
#include <openvdb/openvdb.h>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/Gradient.hpp"

using namespace bauvox;
using namespace bauvox::render;
using bauvox::test::GlRendererTest;
using bauvox::test::keepImage;
namespace fs = std::filesystem;

namespace {

/// 96^3 samples 0.02 m apart over [-0.95, 0.95]^3: a blob 0.6 - 1.5 |p - c| about c = (-0.45, -0.4,
/// -0.35), clamped below at -0.5, so the bricks far from it (more than half of the 27) are uniform.
std::shared_ptr<Volume> blobVolume(glm::dvec3 centre = {-0.45, -0.4, -0.35}) {
    const std::uint64_t n = 96;
    auto v = test::constantVolume({n, n, n}, 0.0f, 0.02, glm::dvec3(-0.95));
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < n; ++z)
        for (std::uint64_t y = 0; y < n; ++y)
            for (std::uint64_t x = 0; x < n; ++x) {
                const glm::dvec3 p = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * 0.02 - 0.95;
                values[v->linearIndex(x, y, z)] = static_cast<float>(std::max(-0.5, 0.6 - 1.5 * glm::length(p - centre)));
            }
    v->setName("blob");
    return v;
}

SceneData blobScene(const VolumeLayer& layer, std::shared_ptr<const Volume> volume, int size = 96) {
    SceneData s = test::makeScene({layer}, {std::move(volume)}, test::wallAt(1.2f), {-4, -2.5, 1.5}, {0, 0, 0}, 0.01, size);
    s.scene.light.direction = {-0.3, -0.6, 0.7};
    return s;
}

/// Checks bricked @p bricked against dense @p dense with the file header's tolerance for @p mode.
void expectBrickedMatchesDense(const Image& bricked, const Image& dense, RenderMode mode, const std::string& what) {
    const test::ImageDifference d = test::compareImages(bricked, dense);
    if (test::comparedTightly(mode)) {
        EXPECT_LE(d.maxAbs, 2) << "bricked vs dense, largest channel difference";
    } else {
        EXPECT_LE(d.meanAbs, 0.3) << "bricked vs dense, mean";
        EXPECT_LE(d.fractionOver8, 0.005) << "bricked vs dense, share of pixels off by more than 8/255";
    }
    std::printf("[ measured ] %s, %s: bricked vs dense mean %.3f/255, max %d/255, %.2f%% over 8/255\n", what.c_str(),
                std::string(renderModeName(mode)).c_str(), d.meanAbs, d.maxAbs, 100.0 * d.fractionOver8);
}

}  // namespace

/// Renders @p f dense (as by default for a small volume) and bricked, checks both layers went the way
/// asked, and returns {dense, bricked}.
class GlBrickedTest : public GlRendererTest {
protected:
    static std::pair<Image, Image> renderBoth(const FrameSetup& f) {
        renderer_->setBricking(Bricking::WhereNeeded);
        Image dense = renderGl(f);
        for (bool b : renderer_->lastBricked()) EXPECT_FALSE(b) << "a small volume stays one texture";
        renderer_->setBricking(Bricking::Always);
        Image bricked = renderGl(f);
        for (bool b : renderer_->lastBricked()) EXPECT_TRUE(b);
        renderer_->setBricking(Bricking::WhereNeeded);
        return {std::move(dense), std::move(bricked)};
    }
};

TEST_F(GlBrickedTest, BrickedEqualsDenseAndTheReferenceInEveryMode) {
    const auto volume = blobVolume();
    const BrickedVolume bricks = BrickedVolume::fromVolume(*volume);
    ASSERT_EQ(bricks.brickGrid()[0], 3u);
    EXPECT_GE(27 - bricks.storedBrickCount(), 10u) << "uniform bricks are tested too";
    EXPECT_GT(bricks.storedBrickCount(), 4u);
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        const FrameSetup f = prepareFrame(blobScene(test::everyModeLayer("blob", mode), volume));
        const auto [dense, bricked] = renderBoth(f);
        expectBrickedMatchesDense(bricked, dense, mode, "one step");
        test::expectModeMatchesReference(bricked, f, mode, "bricked");
        test::expectModeMatchesReference(dense, f, mode, "dense");
        EXPECT_GT(test::distinctColours(bricked), 20u);
        keepImage(bricked, "bricked-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlBrickedTest, BrickedTimeBlendEqualsDenseInEveryMode) {
    // Two steps with their blobs apart: their uniform bricks differ, so each step has its own entries.
    const auto series = test::timeSeries({blobVolume(), blobVolume({0.3, 0.35, 0.2})});
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        SceneData s = blobScene(test::everyModeLayer("series", mode), series);
        s.scene.time = SceneTime{0.3, TimeInterpolation::Linear};
        const FrameSetup f = prepareFrame(s);
        ASSERT_TRUE(f.layers[0].blended());
        const auto [dense, bricked] = renderBoth(f);
        expectBrickedMatchesDense(bricked, dense, mode, "time blend");
        test::expectModeMatchesReference(bricked, f, mode, "bricked time blend");
        keepImage(bricked, "bricked-blend-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlBrickedTest, DerivedLayerOverBrickedOperandsEqualsDenseInEveryMode) {
    const auto b = test::shiftedFieldVolume([](const glm::dvec3& p) { return 0.3 * p.x + 0.1 * p.z; });
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("d", mode);
        layer.expression = "a - b + grad(a) * 0.1";
        SceneData s = test::derivedScene(layer, blobVolume(), b, {-4, -2.5, 1.5}, {0, 0, 0}, 96, test::wallAt(1.2f));
        s.scene.light.direction = {-0.3, -0.6, 0.7};
        const FrameSetup f = prepareFrame(s);
        ASSERT_EQ(f.layers.size(), 3u);
        const auto [dense, bricked] = renderBoth(f);
        expectBrickedMatchesDense(bricked, dense, mode, "derived");
        test::expectModeMatchesReference(bricked, f, mode, "bricked operands");
        EXPECT_GT(test::distinctColours(bricked), 20u);
    }
}

TEST_F(GlBrickedTest, SkippingByBrickRangesChangesNothing) {
    // A big enough volume for maximum and minimum to skip (2 Mi voxels), and a cloud whose TF hides
    // the background: bricks of only background are left out. Minimum sees the blob negated (a dip).
    const std::uint64_t n = 130;
    auto high = test::constantVolume({n, n, n}, 0.0f, 0.015, glm::dvec3(-0.97));
    auto low = test::constantVolume({n, n, n}, 0.0f, 0.015, glm::dvec3(-0.97));
    for (std::uint64_t z = 0; z < n; ++z)
        for (std::uint64_t y = 0; y < n; ++y)
            for (std::uint64_t x = 0; x < n; ++x) {
                const glm::dvec3 p = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * 0.015 - 0.97;
                const auto value = static_cast<float>(std::max(-0.5, 0.6 - 2.0 * glm::length(p - glm::dvec3(0.2, 0.1, -0.1))));
                high->mutableValues<float>()[high->linearIndex(x, y, z)] = value;
                low->mutableValues<float>()[low->linearIndex(x, y, z)] = -value;
            }
    renderer_->setBricking(Bricking::Always);
    // The boundary modes leap the bricks whose largest value is below the threshold (the surface at 0
    // and the opaque one at 0.2: every brick of only background, -0.5).
    for (RenderMode mode : {RenderMode::Maximum, RenderMode::Minimum, RenderMode::Cloud, RenderMode::Boundary, RenderMode::TransparentBoundary,
                            RenderMode::TransparentOpaqueBoundary}) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("v", mode);
        if (mode == RenderMode::Cloud) layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.3, 0.0}, {0.6, 0.3}, {1.0, 0.8}});
        const FrameSetup f = prepareFrame(blobScene(layer, mode == RenderMode::Minimum ? low : high, 64));
        const Image skipped = renderGl(f);
        ASSERT_TRUE(renderer_->lastBricked().at(0));
        EXPECT_TRUE(renderer_->lastEmptySpaceSkipping().at(0)) << "the bricked layer skipped";
        const Image all = renderGlWithoutSkipping(f);
        // (The surface searches skip exactly: the same samples decide every crossing.)
        const bool surfaces = traits(mode).bounded != BoundedKernel::None || traits(mode).unbounded == UnboundedKernel::TransparentSurfaces;
        const int tolerance = surfaces ? 0 : 1;
        EXPECT_LE(test::compareImages(skipped, all).maxAbs, tolerance) << "skipping changes nothing";
        test::expectModeMatchesReference(skipped, f, mode, "bricked, skipping");
        EXPECT_GT(test::distinctColours(skipped), 10u);
        keepImage(skipped, "skipping-" + std::string(renderModeName(mode)));
    }
    renderer_->setBricking(Bricking::WhereNeeded);
}

TEST_F(GlBrickedTest, CorridorLongerThanTheTextureLimitRendersBrickedAndMatchesTheReference) {
    // A few voxels thick, 40 longer than GL_MAX_3D_TEXTURE_SIZE: one dense texture cannot hold it.
    const int limit = renderer_->max3dTextureSize();
    ASSERT_GT(limit, 0);
    const std::uint64_t length = static_cast<std::uint64_t>(limit) + 40;
    auto v = test::constantVolume({length, 4, 5}, 0.0f);
    const double dx = 8.0 / static_cast<double>(length - 1);
    v->setSpacing({dx, 0.4, 0.3});
    v->setOrigin({-4.0, -0.6, -0.6});
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 5; ++z)
        for (std::uint64_t y = 0; y < 4; ++y)
            for (std::uint64_t x = 0; x < length; ++x) {
                const double px = -4.0 + dx * static_cast<double>(x);
                values[v->linearIndex(x, y, z)] = static_cast<float>(0.6 * std::sin(2.0 * px) * (1.0 - 0.3 * static_cast<double>(y)) + 0.1 * static_cast<double>(z) - 0.2);
            }
    v->setName("corridor");
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        SceneData s = test::makeScene({test::everyModeLayer("corridor", mode)}, {v}, nullptr, {0.5, -9.0, 2.0}, {0, 0, 0}, 0.01, 128);
        s.scene.light.direction = {-0.3, -0.6, 0.7};
        s.scene.render.height = 48;
        const FrameSetup f = prepareFrame(s);
        const Image gl = renderGl(f);
        ASSERT_TRUE(renderer_->lastBricked().at(0)) << "too long for one texture: bricked";
        test::expectModeMatchesReference(gl, f, mode, "corridor");
        EXPECT_GT(test::distinctColours(gl), 8u);
        keepImage(gl, "corridor-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlBrickedTest, GpuBytesOfABrickedLayerAreItsStoredBricks) {
    // A slab in a 256 x 64 x 64 box of background: 4 of the 32 bricks stored.
    auto v = test::constantVolume({256, 64, 64}, -0.5f, 0.02, glm::dvec3(-2.5, -0.6, -0.6));
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 64; ++z)
        for (std::uint64_t y = 0; y < 64; ++y)
            for (std::uint64_t x = 0; x < 20; ++x) values[v->linearIndex(x + 100, y, z)] = 0.4f;
    const BrickedVolume bricks = BrickedVolume::fromVolume(*v);
    renderer_->setBricking(Bricking::Always);
    const FrameSetup f = prepareFrame(test::makeScene({test::probeLayer("v", RenderMode::Maximum, -0.5, 0.5)}, {v}, nullptr, {0, -6, 0}, {0, 0, 0}, 0.02, 64));
    const Image gl = renderGl(f);
    const std::uint64_t pool = bricks.storedBrickCount() * kStoredBrickVoxels * sizeof(float);
    const std::uint64_t pageTable = 8 * 2 * 2 * 16;  // one RGBA32F texel per brick (one unlit step)
    EXPECT_EQ(renderer_->residentVolumeBytes(), pool + pageTable) << bricks.storedBrickCount() << " stored bricks";
    EXPECT_LT(renderer_->residentVolumeBytes(), v->bytes(0).size() / 2) << "less than the dense texture";
    test::expectMatchesReference(gl, f, 0.5, 3);
    renderer_->setBricking(Bricking::WhereNeeded);
}

TEST_F(GlBrickedTest, SparseVdbOfTwoFarBallsInA4096BoxRendersWithinTheMemoryCap) {
    // Two balls 4055 voxels apart: the box is 4088^3 (254 GiB as dense float32); under a 256 MiB cap
    // the bricks load (readVdbBricked) and the GPU holds their pool and a page table, nothing of the box.
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "far.vdb");
    test::ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    importers::VdbReadOptions options;
    options.grid = "balls";
    const std::shared_ptr<const BrickedVolume> bricks = importers::readVdbBricked(dir.path() / "far.vdb", options);
    ASSERT_EQ(bricks->dims(), (Dims3{4088, 4088, 4088}));
    // The layer's settings come from a scene over a stand-in volume; drawFromBricks swaps in the grid.
    struct View {
        RenderMode mode;
        glm::dvec3 eye, target;
    };
    const glm::dvec3 near(20.0), far(4075.0);
    for (const View& view : {View{RenderMode::Maximum, near + glm::dvec3(-60, -45, 35), near}, View{RenderMode::Maximum, far + glm::dvec3(60, 45, -35), far},
                             View{RenderMode::Cloud, near + glm::dvec3(-60, -45, 35), near}}) {
        SCOPED_TRACE(std::string(renderModeName(view.mode)) + (view.target == near ? " near" : " far"));
        VolumeLayer layer = test::probeLayer("balls", view.mode, 0.0, 1.0);
        layer.cloud = CloudSettings{false, 2.0};
        if (view.mode == RenderMode::Cloud) layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.1, 0.0}, {1.0, 0.5}});
        SceneData s = test::makeScene({layer}, {test::constantVolume({2, 2, 2}, 0.0f)}, nullptr, view.eye, view.target, 0.5, 64);
        FrameSetup f = prepareFrame(s);
        drawFromBricks(f, 0, bricks);
        const Image gl = renderGl(f);
        ASSERT_TRUE(renderer_->lastBricked().at(0));
        EXPECT_EQ(renderer_->residentVolumeBytes(), bricks->storedBrickCount() * kStoredBrickVoxels * sizeof(float) + 128u * 128u * 128u * 16u)
            << "the pool of the " << bricks->storedBrickCount() << " stored bricks and one page-table texel per brick";
        test::expectModeMatchesReference(gl, f, view.mode, "sparse 4088^3");
        EXPECT_GT(test::distinctColours(gl), 8u) << "the ball shows";
        keepImage(gl, std::string("sparse-") + std::string(renderModeName(view.mode)) + (view.target == near ? "-near" : "-far"));
    }
    // Lit: the boundary of the near ball, shaded with the gradient computed from the bricks; the GPU
    // holds besides the gradient bricks that are not uniform (a few around each ball) and two more
    // page-table texels per brick.
    SceneData litScene = test::makeScene({test::surfaceLayer("balls", RenderMode::Boundary, 0.5)}, {test::constantVolume({2, 2, 2}, 0.0f)}, nullptr,
                                         near + glm::dvec3(-60, -45, 35), near, 0.5, 64);
    litScene.scene.light.direction = {-0.3, -0.6, 0.7};
    FrameSetup lit = prepareFrame(litScene);
    drawFromBricks(lit, 0, bricks);
    const Image gl = renderGl(lit);
    const std::size_t gradientBricks = computeBrickedGradient(*bricks).bricks.size();
    ASSERT_LE(gradientBricks, 60u) << "one row of slots: the pool's bytes are exact";
    EXPECT_EQ(renderer_->residentVolumeBytes(), bricks->storedBrickCount() * kStoredBrickVoxels * sizeof(float) + 128u * 128u * 128u * 3u * 16u +
                                                    gradientBricks * kStoredBrickVoxels * 8u)
        << gradientBricks << " gradient bricks (RGBA16F) and three page-table texels per brick";
    test::expectModeMatchesReference(gl, lit, RenderMode::Boundary, "sparse 4088^3");
    EXPECT_GT(test::distinctColours(gl), 20u) << "the ball's surface shows lit";
    keepImage(gl, "sparse-boundary-near");
}

TEST_F(GlBrickedTest, LitModesOfALayerKeptOnlyAsBricksEqualTheDenseLayerAndTheReference) {
    // Two balls 40 voxels apart (a 73^3 box of 3^3 bricks): every mode drawn from the bricks alone
    // (drawFromBricks: gradient from the bricks) against the same grid read densely, and the reference.
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "balls.vdb", 60);
    importers::VdbReadOptions options;
    options.grid = "balls";
    const std::shared_ptr<const BrickedVolume> bricks = importers::readVdbBricked(dir.path() / "balls.vdb", options);
    const std::shared_ptr<const Volume> dense = importers::readVdb(dir.path() / "balls.vdb", options);
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::everyModeLayer("balls", mode);
        layer.valueRange = std::array<double, 2>{0.0, 1.0};
        layer.surface.threshold = 0.5;
        layer.opaqueSurface.threshold = 0.7;
        layer.cuts[1] = CutPlane{mode == RenderMode::CrossSection, 20.0};  // through the near ball
        layer.cloud = CloudSettings{true, 1.0};
        SceneData s = test::makeScene({layer}, {dense}, nullptr, {-30, -25, 45}, {40, 40, 40}, 0.5, 80);
        s.scene.light.direction = {-0.3, -0.6, 0.7};
        const FrameSetup denseFrame = prepareFrame(s);
        FrameSetup brickFrame = denseFrame;
        drawFromBricks(brickFrame, 0, bricks);
        renderer_->setBricking(Bricking::WhereNeeded);
        const Image fromDense = renderGl(denseFrame);
        ASSERT_FALSE(renderer_->lastBricked().at(0));
        const Image fromBricks = renderGl(brickFrame);
        ASSERT_TRUE(renderer_->lastBricked().at(0));
        expectBrickedMatchesDense(fromBricks, fromDense, mode, "kept only as bricks");
        test::expectModeMatchesReference(fromBricks, brickFrame, mode, "kept only as bricks");
        // (Every ray's minimum is the background's 0: one colour.)
        if (mode != RenderMode::Minimum) {
            EXPECT_GT(test::distinctColours(fromBricks), 20u);
        }
        keepImage(fromBricks, "bricks-only-" + std::string(renderModeName(mode)));
    }
}

TEST_F(GlBrickedTest, SceneWithASparse4096GridRendersFromItsBricksNeverDensified) {
    // The same two balls in a 4088^3 box, now named by a scene file: loadSceneData keeps the grid as
    // bricks (the sparse-grid rule: 254 GiB dense is over the cap), prepareFrame draws it from them,
    // and `bauvox render` does the same under the cap given through the environment.
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "far.vdb");
    const fs::path scene = dir.path() / "scene.json";
    {
        std::ofstream out(scene);
        out << R"({"bauvox_scene": 1, "camera": {"position": [-40, -25, 55], "target": [20, 20, 20]},
                   "render": {"size": [64, 64], "step": 0.5, "background": [0, 0, 0]},
                   "volumes": [{"name": "balls", "file": "far.vdb", "mode": "maximum", "value_range": [0, 1]}]})";
    }
    test::ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    const SceneData data = importers::loadSceneFile(scene);
    ASSERT_EQ(data.volumes.at(0), nullptr) << "never densified";
    ASSERT_NE(layerBricks(data, 0), nullptr);
    const FrameSetup f = prepareFrame(data);
    ASSERT_EQ(f.layers.size(), 1u);
    ASSERT_EQ(f.layers[0].bricks.get(), layerBricks(data, 0));
    EXPECT_EQ(f.layers[0].dims, glm::vec3(4088.0f));
    EXPECT_EQ(f.layers[0].rangeMax, 1.0f);
    const Image gl = renderGl(f);
    ASSERT_TRUE(renderer_->lastBricked().at(0));
    EXPECT_EQ(renderer_->residentVolumeBytes(), layerBricks(data, 0)->storedBrickCount() * kStoredBrickVoxels * sizeof(float) + 128u * 128u * 128u * 16u);
    test::expectModeMatchesReference(gl, f, RenderMode::Maximum, "sparse 4088^3 scene");
    EXPECT_GT(test::distinctColours(gl), 8u) << "the ball shows";
    keepImage(gl, "sparse-scene-maximum");

    ::setenv("BAUVOX_MEMORY_LIMIT_MB", "256", 1);
    const auto run = test::runBauvox({"render", scene.string(), "-o", (dir.path() / "cli.png").string()});
    ::unsetenv("BAUVOX_MEMORY_LIMIT_MB");
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const test::ImageDifference d = test::compareImages(readPng(dir.path() / "cli.png"), gl);
    EXPECT_LE(d.maxAbs, 2) << "bauvox render draws what this process drew";
}
