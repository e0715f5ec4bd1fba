#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Volume.hpp"

using namespace bauvox;

TEST(Volume, IndexingRunsXFastest) {
    Volume v({4, 3, 2}, ScalarType::UInt16);
    EXPECT_EQ(v.voxelCount(), 24u);
    EXPECT_EQ(v.linearIndex(0, 0, 0), 0u);
    EXPECT_EQ(v.linearIndex(1, 0, 0), 1u);
    EXPECT_EQ(v.linearIndex(0, 1, 0), 4u);
    EXPECT_EQ(v.linearIndex(0, 0, 1), 12u);
    EXPECT_EQ(v.linearIndex(3, 2, 1), 23u);
    auto values = v.mutableValues<std::uint16_t>();
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<std::uint16_t>(i * 100);
    EXPECT_EQ(v.valueAt(3, 2, 1), 2300.0);
    EXPECT_EQ(v.valueAt(1, 1, 0), 500.0);
    EXPECT_EQ(v.bytes().size(), 48u);
}

TEST(Volume, StartsZeroFilledForEveryType) {
    for (ScalarType t : {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
                         ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64}) {
        Volume v({3, 3, 3}, t);
        EXPECT_EQ(v.bytes().size(), 27u * scalarSize(t)) << scalarTypeName(t);
        const ValueRange r = v.valueRange();
        EXPECT_EQ(r.min, 0.0);
        EXPECT_EQ(r.max, 0.0);
    }
}

TEST(Volume, ValueRangeOfSignedIntegers) {
    Volume v({2, 2, 1}, ScalarType::Int16);
    auto values = v.mutableValues<std::int16_t>();
    values[0] = -32768;
    values[1] = 5;
    values[2] = 32767;
    values[3] = -1;
    const ValueRange r = v.valueRange();
    EXPECT_EQ(r.min, -32768.0);
    EXPECT_EQ(r.max, 32767.0);
}

TEST(Volume, ValueRangeIgnoresNaNAndInfinity) {
    Volume v({5, 1, 1}, ScalarType::Float32);
    auto values = v.mutableValues<float>();
    values[0] = std::numeric_limits<float>::quiet_NaN();
    values[1] = 2.5f;
    values[2] = std::numeric_limits<float>::infinity();
    values[3] = -1.25f;
    values[4] = std::numeric_limits<float>::quiet_NaN();
    const ValueRange r = v.valueRange();
    ASSERT_TRUE(r.valid());
    EXPECT_EQ(r.min, -1.25);
    EXPECT_EQ(r.max, 2.5);
}

TEST(Volume, AllNaNHasNoValueRange) {
    Volume v({2, 2, 2}, ScalarType::Float64);
    for (double& x : v.mutableValues<double>()) x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(v.valueRange().valid());
}

TEST(Volume, ValueRangeSpansTimeSteps) {
    Volume v({2, 1, 1}, ScalarType::Float32, 3);
    EXPECT_EQ(v.timeStepCount(), 3u);
    v.mutableValues<float>(0)[0] = 1.0f;
    v.mutableValues<float>(2)[1] = -4.0f;
    v.mutableValues<float>(1)[1] = 9.0f;
    EXPECT_EQ(v.valueRange(0).max, 1.0);
    EXPECT_EQ(v.valueRange(2).min, -4.0);
    const ValueRange all = v.valueRange();
    EXPECT_EQ(all.min, -4.0);
    EXPECT_EQ(all.max, 9.0);
    EXPECT_THROW(v.setTimes({0.0, 1.0}), Error);
    v.setTimes({0.0, 0.5, 1.0});
    EXPECT_EQ(v.times().size(), 3u);
}

TEST(Volume, BoundsFollowSpacingOriginDirectionAndTransform) {
    Volume v({11, 21, 6}, ScalarType::UInt8);
    v.setSpacing({0.1, 0.05, 0.2});
    v.setOrigin({1.0, 2.0, 3.0});
    Box3 local = v.localBounds();
    EXPECT_NEAR(local.min.x, 1.0, 1e-12);
    EXPECT_NEAR(local.max.x, 2.0, 1e-12);
    EXPECT_NEAR(local.max.y, 3.0, 1e-12);
    EXPECT_NEAR(local.max.z, 4.0, 1e-12);

    // Rotate the i axis onto -y: the local box swings round the origin.
    glm::dmat3 direction(0.0);
    direction[0] = {0, -1, 0};
    direction[1] = {1, 0, 0};
    direction[2] = {0, 0, 1};
    v.setDirection(direction);
    local = v.localBounds();
    EXPECT_NEAR(local.min.y, 1.0, 1e-12);  // 2 - 10 * 0.1
    EXPECT_NEAR(local.max.x, 2.0, 1e-12);  // 1 + 20 * 0.05

    glm::dmat4 shift(1.0);
    shift[3] = {10.0, 0.0, 0.0, 1.0};
    v.setLocalToBuilding(shift);
    EXPECT_NEAR(v.buildingBounds().min.x, 11.0, 1e-12);
    const glm::dvec3 corner = glm::dvec3(v.indexToBuilding() * glm::dvec4(10, 0, 0, 1));
    EXPECT_NEAR(corner.x, 11.0, 1e-12);
    EXPECT_NEAR(corner.y, 1.0, 1e-12);
}

TEST(Volume, RejectsBadGeometry) {
    Volume v({2, 2, 2}, ScalarType::Float32);
    EXPECT_THROW(v.setSpacing({0.0, 1.0, 1.0}), Error);
    EXPECT_THROW(v.setSpacing({1.0, -1.0, 1.0}), Error);
    EXPECT_THROW(v.setSpacing({1.0, 1.0, std::nan("")}), Error);
    EXPECT_THROW(v.setOrigin({std::numeric_limits<double>::infinity(), 0, 0}), Error);
    EXPECT_THROW(v.setDirection(glm::dmat3(0.0)), Error);
    glm::dmat4 projective(1.0);
    projective[2][3] = 1.0;  // last row is not 0 0 0 1
    EXPECT_THROW(v.setLocalToBuilding(projective), Error);
    EXPECT_THROW(v.setLocalToBuilding(glm::dmat4(0.0)), Error);
}

TEST(Volume, RefusesZeroDimensionsAndZeroTimeSteps) {
    EXPECT_THROW(Volume({0, 4, 4}, ScalarType::UInt8), LimitError);
    EXPECT_THROW(Volume({4, 4, 4}, ScalarType::UInt8, 0), LimitError);
}

TEST(ScalarType, NamesRoundTrip) {
    for (ScalarType t : {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
                         ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64}) {
        EXPECT_EQ(scalarTypeFromName(scalarTypeName(t)), t);
    }
    EXPECT_EQ(scalarTypeName(ScalarType::Float32), "float32");
    EXPECT_FALSE(scalarTypeFromName("float").has_value());
}
