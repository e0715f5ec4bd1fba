#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bauvox/core/ScalarType.hpp"

namespace bauvox {

/// Grid dimensions [nx, ny, nz]; x varies fastest in memory.
using Dims3 = std::array<std::uint64_t, 3>;

/// a * b, or LimitError naming @p what if the product does not fit in 64 bits.
std::uint64_t checkedMultiply(std::uint64_t a, std::uint64_t b, std::string_view what);

/// nx * ny * nz with overflow checks; LimitError if the product overflows.
/// Zero dimensions are allowed here (the result is 0); callers that need data reject them.
std::uint64_t checkedVoxelCount(const Dims3& dims);

/// Bytes needed for @p timeSteps steps of @p dims voxels of @p type, checked for overflow.
std::uint64_t checkedByteCount(const Dims3& dims, ScalarType type, std::uint64_t timeSteps = 1);

/// The most bytes one volume may occupy. Default: half of physical memory (at least 256 MiB),
/// overridable with the environment variable BAUVOX_MEMORY_LIMIT_MB or setVolumeMemoryLimit().
std::uint64_t volumeMemoryLimit() noexcept;

/// Overrides the memory cap for this process (tests, the --memory-limit option). 0 restores the default.
void setVolumeMemoryLimit(std::uint64_t bytes) noexcept;

/// Throws LimitError if @p bytes exceeds volumeMemoryLimit(). @p what names the thing being
/// allocated ("volume 512 x 512 x 99999 of float32"), so the message says what was refused and why.
void checkAllocation(std::uint64_t bytes, std::string_view what);

}  // namespace bauvox
