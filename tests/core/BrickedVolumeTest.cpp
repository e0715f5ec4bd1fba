#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Volume.hpp"

using namespace bauvox;

namespace {

constexpr ScalarType kAllTypes[] = {ScalarType::UInt8, ScalarType::Int8,  ScalarType::UInt16,  ScalarType::Int16,
                                    ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64};

/// Odd dims, none a multiple of the brick size, with placement; values vary everywhere except in a
/// zero region (x < 40, so whole bricks there are uniform) and, for floating types, a NaN slab.
Volume patterned(ScalarType type, const Dims3& dims = {70, 37, 45}) {
    Volume v(dims, type);
    visitScalarType(type, [&]<class T>(T) {
        auto values = v.mutableValues<T>();
        for (std::uint64_t z = 0; z < dims[2]; ++z) {
            for (std::uint64_t y = 0; y < dims[1]; ++y) {
                for (std::uint64_t x = 0; x < dims[0]; ++x) {
                    T value = x < 40 ? T(0) : static_cast<T>((x * 7 + y * 13 + z * 29) % 101);
                    if constexpr (std::is_floating_point_v<T>) {
                        if (z >= 20 && z < 30 && x >= 50) value = std::numeric_limits<T>::quiet_NaN();
                        if (x >= 40) value += T(0.25);
                    }
                    values[v.linearIndex(x, y, z)] = value;
                }
            }
        }
    });
    v.setSpacing({0.02, 0.05, 0.1});
    v.setOrigin({1.5, -2.0, 0.25});
    glm::dmat3 direction(1.0);
    direction[0] = {0.8, 0.6, 0.0};
    direction[1] = {-0.6, 0.8, 0.0};
    v.setDirection(direction);
    glm::dmat4 placement(1.0);
    placement[3] = {10.0, 20.0, 3.0, 1.0};
    v.setLocalToBuilding(placement);
    v.setName("air speed");
    v.setUnit("m/s");
    return v;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

}  // namespace

TEST(BrickedVolume, RoundTripIsBitExactForEveryScalarType) {
    for (ScalarType type : kAllTypes) {
        const Volume dense = patterned(type);
        const BrickedVolume bricked = BrickedVolume::fromVolume(dense);
        EXPECT_EQ(bricked.brickGrid(), (Dims3{3, 2, 2})) << scalarTypeName(type);
        const Volume back = bricked.toVolume();
        ASSERT_EQ(back.dims(), dense.dims());
        EXPECT_EQ(back.scalarType(), type);
        EXPECT_EQ(std::memcmp(back.bytes().data(), dense.bytes().data(), dense.bytes().size()), 0) << scalarTypeName(type);
        EXPECT_EQ(back.spacing(), dense.spacing());
        EXPECT_EQ(back.origin(), dense.origin());
        EXPECT_EQ(back.direction(), dense.direction());
        EXPECT_EQ(back.localToBuilding(), dense.localToBuilding());
        EXPECT_EQ(back.name(), "air speed");
        EXPECT_EQ(back.unit(), "m/s");
        for (std::uint64_t z = 0; z < dense.dims()[2]; z += 3) {
            for (std::uint64_t y = 0; y < dense.dims()[1]; ++y) {
                for (std::uint64_t x = 0; x < dense.dims()[0]; ++x) {
                    ASSERT_TRUE(sameBits(bricked.valueAt(x, y, z), dense.valueAt(x, y, z))) << x << " " << y << " " << z;
                }
            }
        }
    }
}

TEST(BrickedVolume, DropsUniformBricksAndKeepsTheirValue) {
    const Volume dense = patterned(ScalarType::Float32);
    const BrickedVolume bricked = BrickedVolume::fromVolume(dense);
    // x < 40 is zero: the bricks bx = 0 (voxels 0..31, border to 32) are all zero; bx = 1 holds
    // x = 40.. data; bx = 2 (x >= 64) has data or NaN.
    for (std::uint64_t bz = 0; bz < 2; ++bz) {
        for (std::uint64_t by = 0; by < 2; ++by) {
            const std::uint32_t entry = bricked.pageTable()[bricked.brickIndex(0, by, bz)];
            ASSERT_FALSE(BrickedVolume::isStored(entry));
            EXPECT_EQ(bricked.uniformValue(entry & ~BrickedVolume::kUniformBrick), 0.0);
            EXPECT_EQ(bricked.brickRange(0, by, bz).min, 0.0);
            EXPECT_TRUE(BrickedVolume::isStored(bricked.pageTable()[bricked.brickIndex(1, by, bz)]));
        }
    }
    EXPECT_EQ(bricked.storedBrickCount(), 8u);
    EXPECT_EQ(bricked.storedBrickBytes(), 34u * 34u * 34u * 4u);
    EXPECT_GE(bricked.storedBytes(), 8u * bricked.storedBrickBytes());
    // Chunks of 1, 2, 4 and 8 bricks hold the 8: what is allocated is what is counted.
    EXPECT_EQ(bricked.storedBytes() / bricked.storedBrickBytes(), 15u);

    // A brick of only NaN is uniform too, and its range is empty.
    Volume nan({64, 40, 33}, ScalarType::Float64);
    auto values = nan.mutableValues<double>();
    std::fill(values.begin(), values.end(), std::numeric_limits<double>::quiet_NaN());
    for (std::uint64_t z = 0; z < 33; ++z) {
        for (std::uint64_t y = 0; y < 40; ++y) values[nan.linearIndex(63, y, z)] = 2.5;
    }
    const BrickedVolume sparse = BrickedVolume::fromVolume(nan);
    // bx = 0's border reaches x = 32 only: NaN. bx = 1 holds x = 63.
    EXPECT_FALSE(BrickedVolume::isStored(sparse.pageTable()[sparse.brickIndex(0, 0, 0)]));
    EXPECT_TRUE(std::isnan(sparse.valueAt(10, 10, 10)));
    EXPECT_FALSE(sparse.brickRange(0, 0, 0).valid());
    EXPECT_EQ(sparse.storedBrickCount(), 4u);
    EXPECT_EQ(sparse.brickRange(1, 1, 1).min, 2.5);
    EXPECT_EQ(sparse.brickRange(1, 1, 1).max, 2.5);
    EXPECT_EQ(sparse.uniformValueCount(), 2u);  // the constructor's 0, and NaN
}

TEST(BrickedVolume, BorderRepeatsTheNeighbourAndTheEdge) {
    const Volume dense = patterned(ScalarType::Int32);
    const BrickedVolume bricked = BrickedVolume::fromVolume(dense);
    const std::uint32_t entry = bricked.pageTable()[bricked.brickIndex(1, 1, 1)];
    ASSERT_TRUE(BrickedVolume::isStored(entry));
    const auto* v = reinterpret_cast<const std::int32_t*>(bricked.storedBrick(entry).data());
    const auto at = [&](std::uint64_t i, std::uint64_t j, std::uint64_t k) { return v[(k * kStoredBrickSize + j) * kStoredBrickSize + i]; };
    // Stored (0, 1, 1) is voxel (31, 32, 32): the left neighbour's voxel.
    EXPECT_EQ(at(0, 1, 1), dense.valueAt(31, 32, 32));
    // Stored (33, 1, 1) is voxel (64, 32, 32).
    EXPECT_EQ(at(33, 1, 1), dense.valueAt(64, 32, 32));
    // y: the volume has 37 voxels, brick 1 holds 32..36; stored j = 6 is voxel 37, clamped to 36.
    EXPECT_EQ(at(5, 6, 1), dense.valueAt(36, 36, 32));
    EXPECT_EQ(at(5, 33, 1), dense.valueAt(36, 36, 32));
    // The range covers the border.
    const ValueRange r = bricked.storedBrickRange(entry);
    EXPECT_LE(r.min, static_cast<double>(at(0, 1, 1)));
    EXPECT_GE(r.max, static_cast<double>(at(33, 1, 1)));
}

TEST(BrickedVolume, SamplesExactlyLikeTheDenseVolume) {
    std::mt19937 random(14);
    for (ScalarType type : kAllTypes) {
        const Volume dense = patterned(type);
        const BrickedVolume bricked = BrickedVolume::fromVolume(dense);
        const Dims3& d = dense.dims();
        std::vector<glm::dvec3> points;
        std::uniform_real_distribution<double> u(-0.5, 1.5);
        for (int i = 0; i < 3000; ++i) {
            points.push_back({u(random) * static_cast<double>(d[0] - 1), u(random) * static_cast<double>(d[1] - 1),
                              u(random) * static_cast<double>(d[2] - 1)});
        }
        // Brick borders (31, 32, 33 and just around them), box faces and the corners exactly.
        for (double x : {0.0, 31.0, 31.5, 31.999999, 32.0, 32.000001, 63.5, 64.0, 69.0, 68.999}) {
            for (double y : {0.0, 31.25, 32.0, 35.5, 36.0, 40.0}) {
                for (double z : {-3.0, 0.0, 19.5, 20.0, 31.0, 32.0, 43.75, 44.0}) points.push_back({x, y, z});
            }
        }
        for (const glm::dvec3& q : points) {
            const double expected = sampleTrilinear(dense, q);
            ASSERT_TRUE(sameBits(bricked.sampleIndex(q), expected))
                << scalarTypeName(type) << " at " << q.x << " " << q.y << " " << q.z << ": " << bricked.sampleIndex(q) << " vs " << expected;
            const glm::dvec3 local(dense.indexToLocal() * glm::dvec4(q, 1.0));
            ASSERT_TRUE(sameBits(bricked.sampleLocal(local), sampleLocal(dense, local)));
        }
    }
}

TEST(BrickedVolume, DenseSamplerFollowsTheGridRules) {
    Volume v({3, 2, 2}, ScalarType::Float32);
    auto values = v.mutableValues<float>();
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i);
    EXPECT_EQ(sampleTrilinear(v, {0.5, 0.0, 0.0}), 0.5);
    EXPECT_EQ(sampleTrilinear(v, {2.0, 1.0, 1.0}), 11.0);   // the upper face: the last cell, weight 1
    EXPECT_EQ(sampleTrilinear(v, {9.0, -4.0, 0.5}), 5.0);   // clamped to (2, 0, 0.5): (2 + 8) / 2
    EXPECT_EQ(sampleTrilinear(v, {1.5, 0.5, 0.5}), 6.0);
    values[v.linearIndex(1, 0, 0)] = std::numeric_limits<float>::quiet_NaN();
    // A NaN corner makes the sample NaN even at weight 0, as the GPU's filtering does.
    EXPECT_TRUE(std::isnan(sampleTrilinear(v, {0.0, 0.0, 0.0})));
    // On the upper face the cell is the last one, so its lower corner (x = 1) is read too.
    EXPECT_TRUE(std::isnan(sampleTrilinear(v, {2.0, 0.0, 0.0})));
    values[v.linearIndex(1, 0, 0)] = 1.0f;
    // Local points go through the geometry.
    v.setSpacing({0.5, 1.0, 1.0});
    v.setOrigin({10.0, 0.0, 0.0});
    EXPECT_EQ(sampleLocal(v, {11.0, 1.0, 1.0}), 11.0);
}

TEST(BrickedVolume, RefusesAbsurdSizesBeforeAllocating) {
    // A page table that overflows, one that exceeds the cap, and a zero dimension.
    const std::uint64_t huge = std::uint64_t{1} << 40;
    EXPECT_THROW(BrickedVolume({huge, huge, huge}, ScalarType::Float32), LimitError);
    setVolumeMemoryLimit(std::uint64_t{64} << 20);
    try {
        BrickedVolume({std::uint64_t{1} << 20, std::uint64_t{1} << 20, 32}, ScalarType::Float32);
        ADD_FAILURE() << "a 4 GiB page table was allowed";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("page table"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    }
    // Stored bricks count against the cap as they are added: 64 MiB holds about 400 float bricks.
    Volume noise({256, 256, 64}, ScalarType::Float32);
    auto values = noise.mutableValues<float>();
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i % 17);
    EXPECT_NO_THROW(BrickedVolume::fromVolume(noise));  // 128 bricks, 20 MiB
    setVolumeMemoryLimit(std::uint64_t{16} << 20);
    EXPECT_THROW(BrickedVolume::fromVolume(noise), LimitError);
    setVolumeMemoryLimit(0);
    EXPECT_THROW(BrickedVolume({0, 4, 4}, ScalarType::UInt8), LimitError);
}

TEST(BrickedVolume, RangeLineSumsAndBoundsAreTheDenseVolumes) {
    for (ScalarType type : kAllTypes) {
        SCOPED_TRACE(std::string(scalarTypeName(type)));
        const Volume dense = patterned(type);
        const BrickedVolume bricked = BrickedVolume::fromVolume(dense);
        const ValueRange d = dense.valueRange(0), b = bricked.valueRange();
        EXPECT_EQ(b.min, d.min);
        EXPECT_EQ(b.max, d.max);
        // Summed in another order (uniform bricks at once): equal up to rounding.
        const auto denseSums = dense.largestLineSums(0), brickedSums = bricked.largestLineSums();
        for (int a = 0; a < 3; ++a) {
            EXPECT_GT(denseSums[static_cast<std::size_t>(a)], 0.0);
            EXPECT_NEAR(brickedSums[static_cast<std::size_t>(a)], denseSums[static_cast<std::size_t>(a)], 1e-9 * denseSums[static_cast<std::size_t>(a)]) << "axis " << a;
        }
        EXPECT_EQ(bricked.localBounds().min, dense.localBounds().min);
        EXPECT_EQ(bricked.localBounds().max, dense.localBounds().max);
    }
    // A uniform brick's constant counts (a volume of one value has no stored brick), a NaN-only volume has no range.
    Volume constant({40, 33, 65}, ScalarType::Float32);
    for (float& v : constant.mutableValues<float>()) v = 2.5f;
    const BrickedVolume uniform = BrickedVolume::fromVolume(constant);
    EXPECT_EQ(uniform.storedBrickCount(), 0u);
    EXPECT_EQ(uniform.valueRange().min, 2.5);
    EXPECT_EQ(uniform.valueRange().max, 2.5);
    const auto sums = uniform.largestLineSums();
    EXPECT_EQ(sums[0], 2.5 * 40);
    EXPECT_EQ(sums[1], 2.5 * 33);
    EXPECT_EQ(sums[2], 2.5 * 65);
    for (float& v : constant.mutableValues<float>()) v = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(BrickedVolume::fromVolume(constant).valueRange().valid());
    EXPECT_EQ(BrickedVolume::fromVolume(constant).largestLineSums()[0], 0.0);
}

TEST(BrickedVolume, UniformValueBytesAreWhatSetUniformBrickTook) {
    BrickedVolume bricks({70, 40, 40}, ScalarType::Int16);
    const std::int16_t value = -1234;
    bricks.setUniformBrick(1, 0, 1, std::as_bytes(std::span(&value, 1)));
    const std::uint32_t entry = bricks.pageTable()[bricks.brickIndex(1, 0, 1)];
    ASSERT_FALSE(BrickedVolume::isStored(entry));
    const auto bytes = bricks.uniformValueBytes(entry & ~BrickedVolume::kUniformBrick);
    ASSERT_EQ(bytes.size(), sizeof value);
    std::int16_t back = 0;
    std::memcpy(&back, bytes.data(), sizeof back);
    EXPECT_EQ(back, value);
    EXPECT_EQ(bricks.valueRange().min, -1234.0);
    EXPECT_EQ(bricks.valueRange().max, 0.0);
}

TEST(BrickedVolume, TheCachedRangeAndLineSumsFollowTheBricksSetAfterwards) {
    BrickedVolume bricks({40, 32, 32}, ScalarType::Float32);
    EXPECT_EQ(bricks.valueRange().max, 0.0);
    EXPECT_EQ(bricks.largestLineSums()[0], 0.0);
    // A stored brick (not all one value) and a uniform one, set after both were asked for once.
    std::vector<float> bordered(kStoredBrickVoxels, 1.0f);
    bordered[5 + kStoredBrickSize * (5 + kStoredBrickSize * 5)] = 7.0f;  // inside, not on the border
    EXPECT_TRUE(bricks.setBrick(0, 0, 0, std::as_bytes(std::span<const float>(bordered))));
    EXPECT_EQ(bricks.valueRange().max, 7.0);
    EXPECT_EQ(bricks.largestLineSums()[0], 31.0 + 7.0);
    const float minusThree = -3.0f;
    bricks.setUniformBrick(1, 0, 0, std::as_bytes(std::span(&minusThree, 1)));
    EXPECT_EQ(bricks.valueRange().min, -3.0);
    EXPECT_EQ(bricks.valueRange().max, 7.0);
    // A moved-to volume starts with an empty cache and gives the same answers.
    const std::array<double, 3> sums = bricks.largestLineSums();
    const BrickedVolume moved = std::move(bricks);
    EXPECT_EQ(moved.valueRange().min, -3.0);
    EXPECT_EQ(moved.largestLineSums(), sums);
}
