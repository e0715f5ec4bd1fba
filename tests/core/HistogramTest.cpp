#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Histogram.hpp"

using namespace bauvox;

TEST(Histogram, CountsEachValueInItsBinAndTheRestAside) {
    Volume v({4, 2, 1}, ScalarType::Float32);
    auto values = v.mutableValues<float>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // 0 and 0.24 in bin 0, 0.25 in bin 1, 0.99 and 1.0 (the top edge) in bin 3; -1 below, 2 above.
    const float data[8] = {0.0f, 0.24f, 0.25f, 0.99f, 1.0f, -1.0f, 2.0f, nan};
    std::copy(std::begin(data), std::end(data), values.begin());
    const Histogram h = computeHistogram(v, 0, 0.0, 1.0, 4);
    EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{2, 1, 0, 2}));
    EXPECT_EQ(h.below, 1u);
    EXPECT_EQ(h.above, 1u);
    EXPECT_EQ(h.noData, 1u);
    EXPECT_EQ(h.peak(), 2u);
}

TEST(Histogram, IntegerVolumesAndTimeSteps) {
    Volume v({3, 1, 1}, ScalarType::UInt16, 2);
    auto step1 = v.mutableValues<std::uint16_t>(1);
    step1[0] = 100;
    step1[1] = 200;
    step1[2] = 65535;
    const Histogram h = computeHistogram(v, 1, 0.0, 65535.0, 2);
    EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{2, 1}));
    EXPECT_EQ(computeHistogram(v, 0, 0.0, 65535.0, 2).counts, (std::vector<std::uint64_t>{3, 0})) << "step 0 is zeros";
}

TEST(Histogram, RefusesEmptyRangesNoBinsAndMissingSteps) {
    Volume v({2, 2, 2}, ScalarType::Float32);
    EXPECT_THROW(computeHistogram(v, 0, 1.0, 1.0, 8), Error);
    EXPECT_THROW(computeHistogram(v, 0, 0.0, std::nan(""), 8), Error);
    EXPECT_THROW(computeHistogram(v, 0, 0.0, 1.0, 0), Error);
    EXPECT_THROW(computeHistogram(v, 1, 0.0, 1.0, 8), Error);
}

TEST(Histogram, OfBricksEqualsTheDenseGridsWithoutDensifying) {
    // 70 x 40 x 33: partial bricks on every axis; a NaN, values outside the range, a stored region and
    // uniform bricks (zero, and a constant block of 2) around it.
    Volume v({70, 40, 33}, ScalarType::Float32);
    auto values = v.mutableValues<float>();
    const auto at = [&](std::size_t x, std::size_t y, std::size_t z) -> float& { return values[x + 70 * (y + 40 * z)]; };
    for (std::size_t z = 0; z < 10; ++z)
        for (std::size_t y = 0; y < 10; ++y)
            for (std::size_t x = 0; x < 10; ++x) at(x + 30, y + 5, z + 20) = static_cast<float>(x + y + z) / 27.0f;
    for (std::size_t z = 0; z < 33; ++z)
        for (std::size_t y = 32; y < 40; ++y)
            for (std::size_t x = 64; x < 70; ++x) at(x, y, z) = 2.0f;
    at(3, 3, 3) = std::numeric_limits<float>::quiet_NaN();
    at(69, 0, 32) = -1.0f;
    const BrickedVolume bricks = BrickedVolume::fromVolume(v);
    ASSERT_LT(bricks.storedBrickCount(), bricks.pageTable().size()) << "some bricks are uniform";
    for (const auto& [lo, hi] : {std::pair{0.0, 1.0}, std::pair{-2.0, 3.0}}) {
        const Histogram dense = computeHistogram(v, 0, lo, hi, 16);
        const Histogram fromBricks = computeHistogram(bricks, lo, hi, 16);
        EXPECT_EQ(fromBricks.counts, dense.counts);
        EXPECT_EQ(fromBricks.below, dense.below);
        EXPECT_EQ(fromBricks.above, dense.above);
        EXPECT_EQ(fromBricks.noData, dense.noData);
    }
    EXPECT_THROW(computeHistogram(bricks, 1.0, 1.0, 8), Error);
    EXPECT_THROW(computeHistogram(bricks, 0.0, 1.0, 0), Error);
}
