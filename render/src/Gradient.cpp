#include "bauvox/render/Gradient.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::render {

namespace {

/// The gradient at the voxel whose value is values[i] and whose grid coordinates are @p coord (in a
/// grid of @p sizes voxels); its neighbours along axis a are values[i -+ strides[a]]. The one
/// formula of computeGradient and computeBrickedGradient, so both give the same floats.
inline glm::vec3 gradientAt(const float* values, std::size_t i, const std::uint64_t (&coord)[3],
                            const std::uint64_t (&sizes)[3], const std::size_t (&strides)[3],
                            float scale) {
    const float centre = values[i];
    if (std::isnan(centre))
        return glm::vec3(0.0f);
    glm::vec3 g(0.0f);
    for (int a = 0; a < 3; ++a) {
        const bool hasLow = coord[a] > 0 && !std::isnan(values[i - strides[a]]);
        const bool hasHigh = coord[a] + 1 < sizes[a] && !std::isnan(values[i + strides[a]]);
        const float low = hasLow ? values[i - strides[a]] : centre;
        const float high = hasHigh ? values[i + strides[a]] : centre;
        const float span = static_cast<float>((hasLow ? 1 : 0) + (hasHigh ? 1 : 0));
        g[a] = span > 0.0f ? (high - low) / span * scale : 0.0f;
    }
    return g;
}

/// 1 / (max - min) of @p range, or 1 when it is empty or a single value (computeGradient's scale).
float gradientScale(const ValueRange& range) {
    return range.valid() && range.max > range.min
               ? static_cast<float>(1.0 / (range.max - range.min))
               : 1.0f;
}

/// Whether the bordered gradients of one brick are all equal (what keeps it out of the pool).
bool allEqual(const std::vector<glm::vec3>& b) {
    return std::all_of(b.begin(), b.end(), [&](const glm::vec3& g) { return g == b.front(); });
}

Dims3 brickGridOf(const Dims3& d) {
    return {(d[0] + kBrickSize - 1) / kBrickSize, (d[1] + kBrickSize - 1) / kBrickSize,
            (d[2] + kBrickSize - 1) / kBrickSize};
}

/// Bytes of the per-brick tables of a bricked gradient of @p bricks bricks.
std::uint64_t tableBytes(std::uint64_t bricks) {
    return bricks * (sizeof(std::int32_t) + sizeof(glm::vec3));
}

constexpr std::uint64_t kGradientBrickBytes = kStoredBrickVoxels * sizeof(glm::vec3);

}  // namespace

std::vector<glm::vec3> computeGradient(const Volume& volume, std::size_t step) {
    const Dims3& d = volume.dims();
    const std::size_t nx = d[0], ny = d[1], nz = d[2];
    std::vector<float> values(static_cast<std::size_t>(volume.voxelCount()));
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto src = volume.values<T>(step);
        for (std::size_t i = 0; i < values.size(); ++i)
            values[i] = static_cast<float>(src[i]);
    });
    const float scale = gradientScale(volume.valueRange(step));

    std::vector<glm::vec3> out(values.size(), glm::vec3(0.0f));
    const std::size_t strides[3] = {1, nx, nx * ny};
    const std::uint64_t sizes[3] = {nx, ny, nz};
    const auto slab = [&](std::size_t zBegin, std::size_t zEnd) {
        for (std::size_t z = zBegin; z < zEnd; ++z) {
            for (std::size_t y = 0; y < ny; ++y) {
                for (std::size_t x = 0; x < nx; ++x) {
                    const std::size_t i = x + nx * (y + ny * z);
                    const std::uint64_t coord[3] = {x, y, z};
                    out[i] = gradientAt(values.data(), i, coord, sizes, strides, scale);
                }
            }
        }
    };
    const std::size_t threads =
        std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), nz));
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
        pool.emplace_back(slab, nz * t / threads, nz * (t + 1) / threads);
    for (auto& th : pool)
        th.join();
    return out;
}

std::uint64_t BrickedGradient::bytes() const noexcept {
    return bricks.size() * kGradientBrickBytes + tableBytes(stored.size());
}

glm::vec3 BrickedGradient::sampleIndex(glm::vec3 q) const noexcept {
    const glm::vec3 d(static_cast<float>(dims[0]), static_cast<float>(dims[1]),
                      static_cast<float>(dims[2]));
    const int nx = static_cast<int>(dims[0]), ny = static_cast<int>(dims[1]),
              nz = static_cast<int>(dims[2]);
    q = glm::clamp(q, glm::vec3(0.0f), d - 1.0f);
    const int x0 = std::min(static_cast<int>(q.x), std::max(nx - 2, 0));
    const int y0 = std::min(static_cast<int>(q.y), std::max(ny - 2, 0));
    const int z0 = std::min(static_cast<int>(q.z), std::max(nz - 2, 0));
    const int x1 = std::min(x0 + 1, nx - 1), y1 = std::min(y0 + 1, ny - 1),
              z1 = std::min(z0 + 1, nz - 1);
    const float fx = q.x - static_cast<float>(x0), fy = q.y - static_cast<float>(y0),
                fz = q.z - static_cast<float>(z0);
    // One brick serves all eight corners: the upper corner is at most its border voxel.
    const int k = static_cast<int>(kBrickSize), e = static_cast<int>(kStoredBrickSize);
    const int bx = x0 / k, by = y0 / k, bz = z0 / k;
    const auto b = static_cast<std::size_t>(bx) +
                   static_cast<std::size_t>(grid[0]) *
                       (static_cast<std::size_t>(by) +
                        static_cast<std::size_t>(grid[1]) * static_cast<std::size_t>(bz));
    const std::int32_t s = stored[b];
    const auto at = [&](int x, int y, int z) {
        if (s < 0)
            return uniform[b];
        return bricks[static_cast<std::size_t>(s)][static_cast<std::size_t>(
            (x - k * bx + 1) + e * ((y - k * by + 1) + e * (z - k * bz + 1)))];
    };
    const glm::vec3 c00 = at(x0, y0, z0) * (1 - fx) + at(x1, y0, z0) * fx;
    const glm::vec3 c10 = at(x0, y1, z0) * (1 - fx) + at(x1, y1, z0) * fx;
    const glm::vec3 c01 = at(x0, y0, z1) * (1 - fx) + at(x1, y0, z1) * fx;
    const glm::vec3 c11 = at(x0, y1, z1) * (1 - fx) + at(x1, y1, z1) * fx;
    return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
}

BrickedGradient brickGradient(const Volume& volume, const std::vector<glm::vec3>& gradient) {
    if (gradient.size() != volume.voxelCount()) {
        throw Error("volume " + quoteForMessage(volume.name()) +
                    ": its gradient does not match its grid");
    }
    const Dims3& d = volume.dims();
    BrickedGradient out;
    out.dims = d;
    out.grid = brickGridOf(d);
    const std::uint64_t count = out.grid[0] * out.grid[1] * out.grid[2];
    out.stored.assign(static_cast<std::size_t>(count), -1);
    out.uniform.assign(static_cast<std::size_t>(count), glm::vec3(0.0f));
    const auto edge = static_cast<std::int64_t>(kStoredBrickSize);
    std::vector<glm::vec3> brick(kStoredBrickVoxels);
    std::size_t b = 0;
    for (std::uint64_t bz = 0; bz < out.grid[2]; ++bz) {
        for (std::uint64_t by = 0; by < out.grid[1]; ++by) {
            for (std::uint64_t bx = 0; bx < out.grid[0]; ++bx, ++b) {
                std::size_t n = 0;
                for (std::int64_t k = 0; k < edge; ++k) {
                    const auto z = static_cast<std::uint64_t>(
                        std::clamp<std::int64_t>(static_cast<std::int64_t>(bz * kBrickSize) - 1 + k,
                                                 0, static_cast<std::int64_t>(d[2]) - 1));
                    for (std::int64_t j = 0; j < edge; ++j) {
                        const auto y = static_cast<std::uint64_t>(std::clamp<std::int64_t>(
                            static_cast<std::int64_t>(by * kBrickSize) - 1 + j, 0,
                            static_cast<std::int64_t>(d[1]) - 1));
                        const glm::vec3* row = gradient.data() + (z * d[1] + y) * d[0];
                        for (std::int64_t i = 0; i < edge; ++i) {
                            brick[n++] = row[std::clamp<std::int64_t>(
                                static_cast<std::int64_t>(bx * kBrickSize) - 1 + i, 0,
                                static_cast<std::int64_t>(d[0]) - 1)];
                        }
                    }
                }
                if (allEqual(brick)) {
                    out.uniform[b] = brick.front();
                } else {
                    out.stored[b] = static_cast<std::int32_t>(out.bricks.size());
                    out.bricks.push_back(brick);
                }
            }
        }
    }
    return out;
}

namespace {

/// The bordered gradients of brick @p b of @p bricks (values of type T): its voxels' neighbourhood
/// (two voxels around the brick, clamped into the grid) gathered through the page table into
/// @p around, then gradientAt at each bordered voxel.
template <class T>
void brickGradientFromBricks(const BrickedVolume& bricks, const std::uint64_t (&b)[3], float scale,
                             std::vector<float>& around, std::vector<glm::vec3>& out) {
    const Dims3& d = bricks.dims();
    const Dims3& grid = bricks.brickGrid();
    const std::span<const std::uint32_t> page = bricks.pageTable();
    std::uint64_t lo[3], len[3];
    // Per axis and neighbourhood coordinate: the brick owning it and its index in that brick's
    // stored voxels.
    std::uint64_t owner[3][kStoredBrickSize + 2], inBrick[3][kStoredBrickSize + 2];
    for (int a = 0; a < 3; ++a) {
        const std::uint64_t base = b[a] * kBrickSize;
        lo[a] = base >= 2 ? base - 2 : 0;
        const std::uint64_t hi = std::min(d[a] - 1, base + kBrickSize + 1);
        len[a] = hi - lo[a] + 1;
        for (std::uint64_t c = 0; c < len[a]; ++c) {
            owner[a][c] = (lo[a] + c) / kBrickSize;
            inBrick[a][c] = lo[a] + c - owner[a][c] * kBrickSize + kBrickBorder;
        }
    }
    around.resize(static_cast<std::size_t>(len[0] * len[1] * len[2]));
    std::size_t n = 0;
    for (std::uint64_t z = 0; z < len[2]; ++z) {
        for (std::uint64_t y = 0; y < len[1]; ++y) {
            const std::uint64_t rowBricks = grid[0] * (owner[1][y] + grid[1] * owner[2][z]);
            const std::uint64_t rowOffset =
                kStoredBrickSize * (inBrick[1][y] + kStoredBrickSize * inBrick[2][z]);
            std::uint64_t lastBrick = ~std::uint64_t{0};
            const T* data = nullptr;
            float constant = 0.0f;
            for (std::uint64_t x = 0; x < len[0]; ++x) {
                const std::uint64_t brick = rowBricks + owner[0][x];
                if (brick != lastBrick) {
                    lastBrick = brick;
                    const std::uint32_t entry = page[brick];
                    if (BrickedVolume::isStored(entry)) {
                        data = reinterpret_cast<const T*>(bricks.storedBrick(entry).data()) +
                               rowOffset;
                    } else {
                        data = nullptr;
                        T v;
                        std::memcpy(
                            &v,
                            bricks.uniformValueBytes(entry & ~BrickedVolume::kUniformBrick).data(),
                            sizeof v);
                        constant = static_cast<float>(v);
                    }
                }
                around[n++] = data ? static_cast<float>(data[inBrick[0][x]]) : constant;
            }
        }
    }
    const std::size_t strides[3] = {1, static_cast<std::size_t>(len[0]),
                                    static_cast<std::size_t>(len[0] * len[1])};
    const std::uint64_t sizes[3] = {d[0], d[1], d[2]};
    out.resize(kStoredBrickVoxels);
    std::size_t m = 0;
    const auto clamped = [&](int a, std::uint64_t i) {
        const std::int64_t c =
            static_cast<std::int64_t>(b[a] * kBrickSize) - 1 + static_cast<std::int64_t>(i);
        return static_cast<std::uint64_t>(
            std::clamp<std::int64_t>(c, 0, static_cast<std::int64_t>(d[a]) - 1));
    };
    for (std::uint64_t k = 0; k < kStoredBrickSize; ++k) {
        const std::uint64_t z = clamped(2, k);
        for (std::uint64_t j = 0; j < kStoredBrickSize; ++j) {
            const std::uint64_t y = clamped(1, j);
            for (std::uint64_t i = 0; i < kStoredBrickSize; ++i) {
                const std::uint64_t coord[3] = {clamped(0, i), y, z};
                const std::size_t at = static_cast<std::size_t>(
                    (coord[0] - lo[0]) + len[0] * ((y - lo[1]) + len[1] * (z - lo[2])));
                out[m++] = gradientAt(around.data(), at, coord, sizes, strides, scale);
            }
        }
    }
}

}  // namespace

BrickedGradient computeBrickedGradient(const BrickedVolume& bricks) {
    BrickedGradient out;
    out.dims = bricks.dims();
    out.grid = bricks.brickGrid();
    const Dims3& grid = out.grid;
    const std::uint64_t count = grid[0] * grid[1] * grid[2];
    const std::string what = "the gradient of volume " + quoteForMessage(bricks.name());
    checkAllocation(tableBytes(count), what + "'s page table");
    out.stored.assign(static_cast<std::size_t>(count), -1);
    out.uniform.assign(static_cast<std::size_t>(count), glm::vec3(0.0f));
    const float scale = gradientScale(bricks.valueRange());
    const std::span<const std::uint32_t> page = bricks.pageTable();

    // A uniform brick among the same uniform brick on every side (26 neighbours in the grid) has
    // the gradient computeGradient gives a constant: 0 * scale on each axis with two voxels or
    // more, 0 at NaN. Only for a finite value and scale (inf - inf and 0 * inf are NaN: computed
    // instead).
    const auto quietUniform = [&](std::uint64_t bx, std::uint64_t by, std::uint64_t bz,
                                  glm::vec3& g) {
        const std::uint32_t entry = page[bricks.brickIndex(bx, by, bz)];
        if (BrickedVolume::isStored(entry) || !std::isfinite(scale))
            return false;
        const double v = bricks.uniformValue(entry & ~BrickedVolume::kUniformBrick);
        if (std::isinf(v))
            return false;
        const std::uint64_t b[3] = {bx, by, bz};
        std::uint64_t first[3], last[3];
        for (int a = 0; a < 3; ++a) {
            first[a] = b[a] > 0 ? b[a] - 1 : 0;
            last[a] = std::min(grid[a] - 1, b[a] + 1);
        }
        for (std::uint64_t z = first[2]; z <= last[2]; ++z) {
            for (std::uint64_t y = first[1]; y <= last[1]; ++y) {
                for (std::uint64_t x = first[0]; x <= last[0]; ++x) {
                    if (page[bricks.brickIndex(x, y, z)] != entry)
                        return false;
                }
            }
        }
        g = glm::vec3(0.0f);
        if (!std::isnan(static_cast<float>(v))) {
            for (int a = 0; a < 3; ++a)
                g[a] = out.dims[a] > 1 ? 0.0f * scale : 0.0f;
        }
        return true;
    };

    // Threads take contiguous runs of bricks, so each thread's stored bricks are in brick order
    // and the runs concatenate into the order brickGradient gives.
    const std::size_t threads = static_cast<std::size_t>(std::max<std::uint64_t>(
        1, std::min<std::uint64_t>(std::thread::hardware_concurrency(), count)));
    std::vector<std::vector<std::vector<glm::vec3>>> storedPerThread(threads);
    std::atomic<std::uint64_t> storedCount{0};
    std::mutex failureLock;
    std::exception_ptr failure;
    std::atomic<bool> failed{false};
    const auto run = [&](std::size_t t) {
        try {
            std::vector<float> around;
            std::vector<glm::vec3> brick;
            const std::uint64_t begin = count * t / threads, end = count * (t + 1) / threads;
            for (std::uint64_t index = begin; index < end && !failed; ++index) {
                const std::uint64_t b[3] = {index % grid[0], index / grid[0] % grid[1],
                                            index / (grid[0] * grid[1])};
                glm::vec3 g;
                if (quietUniform(b[0], b[1], b[2], g)) {
                    out.uniform[index] = g;
                    continue;
                }
                visitScalarType(bricks.scalarType(), [&]<class T>(T) {
                    brickGradientFromBricks<T>(bricks, b, scale, around, brick);
                });
                if (allEqual(brick)) {
                    out.uniform[index] = brick.front();
                    continue;
                }
                const std::uint64_t n = ++storedCount;
                checkAllocation(n * kGradientBrickBytes + tableBytes(count),
                                what + " (" + std::to_string(n) + " bricks of " +
                                    std::to_string(kStoredBrickSize) + "^3 gradients)");
                out.stored[index] = static_cast<std::int32_t>(storedPerThread[t].size());
                storedPerThread[t].push_back(brick);
            }
        } catch (...) {
            const std::lock_guard lock(failureLock);
            if (!failure)
                failure = std::current_exception();
            failed = true;
        }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
        pool.emplace_back(run, t);
    for (auto& th : pool)
        th.join();
    if (failure)
        std::rethrow_exception(failure);

    out.bricks.reserve(static_cast<std::size_t>(storedCount.load()));
    for (std::size_t t = 0; t < threads; ++t) {
        const auto offset = static_cast<std::int32_t>(out.bricks.size());
        const std::uint64_t begin = count * t / threads, end = count * (t + 1) / threads;
        for (std::uint64_t index = begin; index < end; ++index) {
            if (out.stored[index] >= 0)
                out.stored[index] += offset;
        }
        for (auto& brick : storedPerThread[t])
            out.bricks.push_back(std::move(brick));
    }
    return out;
}

}  // namespace bauvox::render
