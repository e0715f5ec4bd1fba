// The gradient of a layer kept only as bricks, computed from its bricks (computeBrickedGradient,
// docs/design.md "Layers kept only as bricks"): equal, value for value, to the dense grid's
// gradient bricked as the GPU's gradient pool holds it (brickGradient of computeGradient); the CPU
// reference lights such a layer exactly as it lights the dense one.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "RenderTestScenes.hpp"
#include "TestSupport.hpp"
#include "VdbTestGrids.hpp"
#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/Gradient.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;

namespace {

/// Bit-for-bit equality of two gradients (so -0 and NaN payloads count).
bool sameBits(const glm::vec3& a, const glm::vec3& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Expects @p fromBricks to be @p fromDense: the same grid, the same bricks stored in the same
/// order, every stored gradient and every uniform one bit for bit.
void expectSameBrickedGradient(const BrickedGradient& fromBricks,
                               const BrickedGradient& fromDense) {
    ASSERT_EQ(fromBricks.dims, fromDense.dims);
    ASSERT_EQ(fromBricks.grid, fromDense.grid);
    ASSERT_EQ(fromBricks.stored, fromDense.stored) << "the same bricks stored, in the same slots";
    ASSERT_EQ(fromBricks.bricks.size(), fromDense.bricks.size());
    std::size_t differing = 0;
    for (std::size_t b = 0; b < fromDense.uniform.size(); ++b)
        differing += sameBits(fromBricks.uniform[b], fromDense.uniform[b]) ? 0 : 1;
    EXPECT_EQ(differing, 0u) << "uniform bricks' gradients";
    differing = 0;
    for (std::size_t k = 0; k < fromDense.bricks.size(); ++k) {
        ASSERT_EQ(fromBricks.bricks[k].size(), kStoredBrickVoxels);
        for (std::size_t v = 0; v < kStoredBrickVoxels; ++v)
            differing += sameBits(fromBricks.bricks[k][v], fromDense.bricks[k][v]) ? 0 : 1;
    }
    EXPECT_EQ(differing, 0u) << "stored gradients";
}

}  // namespace

TEST(BrickedGradient, FromTheBricksOfATwoBallVdbEqualsTheDenseGridsValueForValue) {
    // Balls 80 voxels apart: a 113^3 box of 4^3 bricks, stored around each ball, uniform between
    // (and uniform bricks beside a ball have border gradients: stored too).
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "balls.vdb", 100);
    importers::VdbReadOptions options;
    options.grid = "balls";
    const auto bricks = importers::readVdbBricked(dir.path() / "balls.vdb", options);
    const std::shared_ptr<const Volume> dense =
        importers::readVdb(dir.path() / "balls.vdb", options);
    ASSERT_EQ(bricks->dims(), dense->dims());
    const BrickedGradient fromBricks = computeBrickedGradient(*bricks);
    const BrickedGradient fromDense = brickGradient(*dense, computeGradient(*dense, 0));
    expectSameBrickedGradient(fromBricks, fromDense);
    std::size_t storedValueBricks = 0;
    for (std::uint32_t e : bricks->pageTable())
        storedValueBricks += BrickedVolume::isStored(e) ? 1 : 0;
    EXPECT_GE(fromBricks.bricks.size(), storedValueBricks)
        << "every stored brick of a ball has a gradient";
    EXPECT_LT(fromBricks.bricks.size(), bricks->pageTable().size()) << "the empty middle has none";
    EXPECT_EQ(fromBricks.bytes(),
              fromBricks.bricks.size() * kStoredBrickVoxels * sizeof(glm::vec3) +
                  bricks->pageTable().size() * (sizeof(std::int32_t) + sizeof(glm::vec3)));
}

TEST(BrickedGradient, EqualsTheDenseGridsForEveryTypeOddDimsNaNAndInfinity) {
    // Odd dims (partial last bricks), one-voxel-thin axes, a NaN region, an infinite uniform
    // region, noise in one corner and constants elsewhere, in every scalar type.
    std::mt19937 random(14);
    for (const Dims3& dims : {Dims3{71, 40, 35}, Dims3{33, 1, 65}, Dims3{2, 97, 3}}) {
        for (ScalarType type : {ScalarType::UInt8, ScalarType::Int16, ScalarType::UInt16,
                                ScalarType::Int32, ScalarType::Float32, ScalarType::Float64}) {
            SCOPED_TRACE(std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                         std::to_string(dims[2]) + " " + std::string(scalarTypeName(type)));
            Volume v(dims, type);
            v.setName("mixed");
            visitScalarType(type, [&]<class T>(T) {
                auto values = v.mutableValues<T>();
                std::uniform_int_distribution<int> noise(0, 100);
                for (std::uint64_t z = 0; z < dims[2]; ++z)
                    for (std::uint64_t y = 0; y < dims[1]; ++y)
                        for (std::uint64_t x = 0; x < dims[0]; ++x) {
                            T value = static_cast<T>(x < 20 && y < 20 && z < 20 ? noise(random)
                                                                                : (x > 50 ? 7 : 3));
                            if constexpr (std::is_floating_point_v<T>) {
                                if (z > 40 && x < 30)
                                    value = std::numeric_limits<T>::quiet_NaN();
                                if (z > 40 && x >= 30)
                                    value = std::numeric_limits<T>::infinity();
                            }
                            values[v.linearIndex(x, y, z)] = value;
                        }
            });
            const BrickedVolume bricks = BrickedVolume::fromVolume(v);
            expectSameBrickedGradient(computeBrickedGradient(bricks),
                                      brickGradient(v, computeGradient(v, 0)));
        }
    }
}

TEST(BrickedGradient, AUniformBrickNextToAStepTwoVoxelsAwayHasItsBorderGradientStored) {
    // 64 x 32 x 32: x < 33 is 1, x >= 33 is 5. Brick 0's bordered voxels (x up to 32) are all 1, so
    // it is uniform, but the gradient at its border voxel x = 32 reaches x = 33: (5 - 1) / 2 / 4.
    auto v = test::constantVolume({64, 32, 32}, 1.0f);
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 32; ++z)
        for (std::uint64_t y = 0; y < 32; ++y)
            for (std::uint64_t x = 33; x < 64; ++x)
                values[v->linearIndex(x, y, z)] = 5.0f;
    const BrickedVolume bricks = BrickedVolume::fromVolume(*v);
    ASSERT_FALSE(BrickedVolume::isStored(bricks.pageTable()[0])) << "brick 0's values are uniform";
    const BrickedGradient g = computeBrickedGradient(bricks);
    expectSameBrickedGradient(g, brickGradient(*v, computeGradient(*v, 0)));
    ASSERT_GE(g.stored[0], 0) << "its gradients are not";
    EXPECT_EQ(g.bricks[static_cast<std::size_t>(g.stored[0])][33].x, 0.5f)
        << "border voxel x = 32 of row 0";
    EXPECT_EQ(g.bricks[static_cast<std::size_t>(g.stored[0])][32].x, 0.0f) << "x = 31";
}

TEST(BrickedGradient, StoredGradientBricksCountAgainstTheMemoryCap) {
    // 3^3 bricks of noise: 27 stored gradient bricks of 461 KiB each, over a 4 MiB cap.
    auto v = test::constantVolume({96, 96, 96}, 0.0f);
    v->setName("noise");
    std::mt19937 random(3);
    for (float& x : v->mutableValues<float>())
        x = std::uniform_real_distribution<float>(0.0f, 1.0f)(random);
    const BrickedVolume bricks = BrickedVolume::fromVolume(*v);
    test::ScopedMemoryLimit cap(std::uint64_t{4} << 20);
    try {
        (void)computeBrickedGradient(bricks);
        ADD_FAILURE() << "27 gradient bricks accepted under a 4 MiB cap";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("the gradient of volume \"noise\""), std::string::npos)
            << e.what();
    }
}

TEST(BrickedGradient, TheReferenceLightsALayerKeptOnlyAsBricksAsTheDenseOne) {
    // The boundary, the transparent boundary and a lit cloud of the two-ball grid, dense and from
    // its bricks alone: the same pixels, and the balls show lit.
    test::TempDir dir;
    test::writeTwoFarBalls(dir.path() / "balls.vdb", 60);
    importers::VdbReadOptions options;
    options.grid = "balls";
    const std::shared_ptr<const BrickedVolume> bricks =
        importers::readVdbBricked(dir.path() / "balls.vdb", options);
    const std::shared_ptr<const Volume> dense =
        importers::readVdb(dir.path() / "balls.vdb", options);
    for (RenderMode mode :
         {RenderMode::Boundary, RenderMode::TransparentBoundary, RenderMode::Cloud}) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        VolumeLayer layer = test::surfaceLayer("balls", mode, 0.5, 0.5);
        layer.valueRange = std::array<double, 2>{0.0, 1.0};
        layer.cloud.lighting = true;
        if (mode == RenderMode::Cloud)
            layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.3, 0.0}, {1.0, 0.6}});
        SceneData s =
            test::makeScene({layer}, {dense}, nullptr, {-30, -25, 45}, {20, 20, 20}, 0.5, 48);
        s.scene.light.direction = {-0.3, -0.6, 0.7};
        const FrameSetup denseFrame = prepareFrame(s);
        ASSERT_TRUE(denseFrame.layers.at(0).needsGradient);
        FrameSetup brickFrame = denseFrame;
        drawFromBricks(brickFrame, 0, bricks);
        const Image fromDense = ReferenceRenderer().render(denseFrame);
        const Image fromBricks = ReferenceRenderer().render(brickFrame);
        const test::ImageDifference d = test::compareImages(fromBricks, fromDense);
        EXPECT_EQ(d.maxAbs, 0) << "the same gradient, the same pixels";
        EXPECT_GT(test::distinctColours(fromBricks), 20u) << "a lit ball, not a flat disc";
        if (const char* keep = std::getenv("BAUVOX_TEST_IMAGES"))
            writePng(fromBricks,
                     std::filesystem::path(keep) /
                         ("reference-bricks-" + std::string(renderModeName(mode)) + ".png"));
    }
}
