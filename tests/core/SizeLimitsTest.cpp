#include <gtest/gtest.h>

#include <limits>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/core/Volume.hpp"

using namespace bauvox;

namespace {
/// Restores the default memory cap when a test ends.
struct MemoryLimitOverride {
    explicit MemoryLimitOverride(std::uint64_t bytes) { setVolumeMemoryLimit(bytes); }
    ~MemoryLimitOverride() { setVolumeMemoryLimit(0); }
};
}  // namespace

TEST(SizeLimits, MultiplyDetectsOverflow) {
    EXPECT_EQ(checkedMultiply(1u << 20, 1u << 20, "x"), std::uint64_t{1} << 40);
    EXPECT_THROW(checkedMultiply(std::uint64_t{1} << 40, std::uint64_t{1} << 30, "x"), LimitError);
}

TEST(SizeLimits, VoxelCountOverflowNamesTheDimensions) {
    const std::uint64_t big = std::uint64_t{1} << 22;
    try {
        checkedVoxelCount({big, big, big});
        FAIL() << "expected LimitError";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("4194304 x 4194304 x 4194304"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("overflows"), std::string::npos) << e.what();
    }
}

TEST(SizeLimits, ByteCountIncludesTypeAndTimeSteps) {
    EXPECT_EQ(checkedByteCount({10, 10, 10}, ScalarType::Float64, 3), 24000u);
    // 2^61 voxels fit in 64 bits, but not 8 bytes each.
    EXPECT_THROW(checkedByteCount({std::uint64_t{1} << 21, std::uint64_t{1} << 20, std::uint64_t{1} << 20},
                                  ScalarType::Float64),
                 LimitError);
}

TEST(SizeLimits, AbsurdHeaderIsRefusedBeforeAllocating) {
    // 100000^3 float32 would be 4 PB: refused with a message, not a bad_alloc or a crash.
    try {
        Volume v({100000, 100000, 100000}, ScalarType::Float32);
        FAIL() << "expected LimitError";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    }
}

TEST(SizeLimits, MemoryCapIsConfigurable) {
    MemoryLimitOverride cap(1 << 20);  // 1 MiB
    EXPECT_EQ(volumeMemoryLimit(), 1u << 20);
    EXPECT_NO_THROW(Volume({64, 64, 64}, ScalarType::UInt8));  // 256 KiB
    try {
        Volume v({128, 128, 128}, ScalarType::UInt8);  // 2 MiB
        FAIL() << "expected LimitError";
    } catch (const LimitError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("128 x 128 x 128 of uint8"), std::string::npos) << message;
        EXPECT_NE(message.find("2 MiB"), std::string::npos) << message;
        EXPECT_NE(message.find("1 MiB"), std::string::npos) << message;
    }
}

TEST(SizeLimits, DefaultCapIsAFractionOfPhysicalMemory) {
    const std::uint64_t limit = volumeMemoryLimit();
    EXPECT_GE(limit, std::uint64_t{256} << 20);
    EXPECT_LT(limit, std::uint64_t{1} << 50);
}
