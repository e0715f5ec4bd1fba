#include "bauvox/core/SizeLimits.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {

std::atomic<std::uint64_t> gOverride{0};

std::uint64_t defaultLimit() {
    if (const char* env = std::getenv("BAUVOX_MEMORY_LIMIT_MB")) {
        std::uint64_t mb = 0;
        const char* end = env + std::char_traits<char>::length(env);
        auto [ptr, ec] = std::from_chars(env, end, mb);
        if (ec == std::errc{} && ptr == end && mb > 0 && mb < (std::uint64_t{1} << 44)) {
            return mb << 20;
        }
    }
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long pageSize = sysconf(_SC_PAGE_SIZE);
    std::uint64_t physical = (pages > 0 && pageSize > 0)
                                 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize)
                                 : (std::uint64_t{4} << 30);
    return std::max<std::uint64_t>(physical / 2, std::uint64_t{256} << 20);
}

std::string formatBytes(std::uint64_t bytes) {
    if (bytes < (std::uint64_t{1} << 20)) return std::to_string(bytes) + " bytes";
    const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
    std::string s = std::to_string(static_cast<std::uint64_t>(mib + 0.5));
    return s + " MiB";
}

}  // namespace

std::uint64_t checkedMultiply(std::uint64_t a, std::uint64_t b, std::string_view what) {
    std::uint64_t result = 0;
    if (__builtin_mul_overflow(a, b, &result)) {
        throw LimitError(std::string(what) + ": size overflows 64 bits (" + std::to_string(a) +
                         " x " + std::to_string(b) + ")");
    }
    return result;
}

std::uint64_t checkedVoxelCount(const Dims3& dims) {
    const std::string what = "dimensions " + std::to_string(dims[0]) + " x " +
                             std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
    return checkedMultiply(checkedMultiply(dims[0], dims[1], what), dims[2], what);
}

std::uint64_t checkedByteCount(const Dims3& dims, ScalarType type, std::uint64_t timeSteps) {
    const std::string what = "dimensions " + std::to_string(dims[0]) + " x " +
                             std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " of " +
                             std::string(scalarTypeName(type));
    const std::uint64_t perStep = checkedMultiply(checkedVoxelCount(dims), scalarSize(type), what);
    return checkedMultiply(perStep, timeSteps, what + " x " + std::to_string(timeSteps) + " time steps");
}

std::uint64_t volumeMemoryLimit() noexcept {
    const std::uint64_t o = gOverride.load();
    if (o != 0) return o;
    static const std::uint64_t limit = defaultLimit();
    return limit;
}

void setVolumeMemoryLimit(std::uint64_t bytes) noexcept { gOverride.store(bytes); }

void checkAllocation(std::uint64_t bytes, std::string_view what) {
    const std::uint64_t limit = volumeMemoryLimit();
    if (bytes > limit) {
        throw LimitError(std::string(what) + " needs " + formatBytes(bytes) +
                         ", more than the memory limit of " + formatBytes(limit) +
                         " (set BAUVOX_MEMORY_LIMIT_MB to change it)");
    }
}

}  // namespace bauvox
