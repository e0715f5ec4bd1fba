#include "bauvox/core/BrickedVolume.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/matrix.hpp>

#include "VolumeGrid.hpp"
#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {

/// Stored bricks live in chunks of 1, 2, 4, ... kLargestChunk bricks, then kLargestChunk each: a
/// few bricks reserve little, growing never copies, and a large volume is not millions of
/// allocations (64 bricks: 2.5 MiB of uint8 to 20 MiB of float64).
constexpr std::size_t kLargestChunkLog2 = 6;
constexpr std::size_t kLargestChunk = std::size_t{1} << kLargestChunkLog2;
/// Bricks in the growing chunks 0 .. kLargestChunkLog2 - 1 together (1 + 2 + ... + 32).
constexpr std::size_t kGrowingChunkBricks = kLargestChunk - 1;

/// The chunk holding stored brick @p index and the brick's place in it.
struct ChunkPlace {
    std::size_t chunk;
    std::size_t offset;
};
ChunkPlace chunkPlace(std::size_t index) noexcept {
    if (index < kGrowingChunkBricks) {
        const std::size_t chunk = static_cast<std::size_t>(std::bit_width(index + 1)) - 1;
        return {chunk, index + 1 - (std::size_t{1} << chunk)};
    }
    return {kLargestChunkLog2 + (index - kGrowingChunkBricks) / kLargestChunk, (index - kGrowingChunkBricks) % kLargestChunk};
}
std::size_t chunkBricks(std::size_t chunk) noexcept { return std::size_t{1} << std::min(chunk, kLargestChunkLog2); }

/// The first voxel of brick b's stored block on an axis (its border voxel; may be -1).
std::int64_t storedStart(std::uint64_t b) noexcept {
    return static_cast<std::int64_t>(b * kBrickSize) - static_cast<std::int64_t>(kBrickBorder);
}

/// The volume voxel that stored position i of a block starting at @p start reads, clamped to [0, n - 1].
std::uint64_t clampedVoxel(std::int64_t start, std::uint64_t i, std::uint64_t n) noexcept {
    const std::int64_t v = start + static_cast<std::int64_t>(i);
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(v, 0, static_cast<std::int64_t>(n) - 1));
}

template <class T> ValueRange rangeOf(const T* values, std::size_t count) noexcept {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < count; ++i) {
        const auto v = static_cast<double>(values[i]);
        // Like Volume::valueRange: NaN and infinities are not data.
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    return lo <= hi ? ValueRange{lo, hi} : ValueRange{std::nan(""), std::nan("")};
}

/// The bit pattern of a value of @p size bytes, widened to 64 bits (the uniform values' key).
std::uint64_t valueBits(std::span<const std::byte> value) noexcept {
    std::uint64_t bits = 0;
    std::memcpy(&bits, value.data(), value.size());
    return bits;
}

}  // namespace

BrickedVolume::BrickedVolume(const Dims3& dims, ScalarType type) : dims_(dims), type_(type), brickGrid_{} {
    if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0) throw LimitError(describe() + ": every dimension must be at least 1");
    checkedVoxelCount(dims);
    for (std::size_t a = 0; a < 3; ++a) brickGrid_[a] = dims[a] / kBrickSize + (dims[a] % kBrickSize != 0 ? 1 : 0);
    const std::uint64_t bricks = checkedVoxelCount(brickGrid_);
    const std::uint64_t tableBytes = checkedMultiply(bricks, sizeof(std::uint32_t), describe() + " page table");
    checkAllocation(tableBytes, describe() + " page table of " + std::to_string(bricks) + " bricks");
    const std::vector<std::byte> zero(scalarSize(type), std::byte{0});
    const std::uint32_t zeroIndex = uniformIndex(zero);
    pageTable_.assign(static_cast<std::size_t>(bricks), kUniformBrick | zeroIndex);
}

std::string BrickedVolume::describe() const {
    return "bricked volume " + std::to_string(dims_[0]) + " x " + std::to_string(dims_[1]) + " x " + std::to_string(dims_[2]) +
           " of " + std::string(scalarTypeName(type_));
}

std::uint32_t BrickedVolume::uniformIndex(std::span<const std::byte> value) {
    const std::uint64_t bits = valueBits(value);
    if (const auto found = uniformLookup_.find(bits); found != uniformLookup_.end()) return found->second;
    // At most one value per brick, and the page table's count fits in 31 bits (checked on storing).
    const auto index = static_cast<std::uint32_t>(uniformValueCount());
    uniformValues_.insert(uniformValues_.end(), value.begin(), value.end());
    uniformLookup_.emplace(bits, index);
    return index;
}

double BrickedVolume::uniformValue(std::uint32_t index) const noexcept {
    const std::byte* p = uniformValues_.data() + static_cast<std::size_t>(index) * scalarSize(type_);
    return visitScalarType(type_, [&]<class T>(T) {
        T v;
        std::memcpy(&v, p, sizeof v);
        return static_cast<double>(v);
    });
}

std::span<const std::byte> BrickedVolume::uniformValueBytes(std::uint32_t index) const noexcept {
    return std::span<const std::byte>(uniformValues_).subspan(static_cast<std::size_t>(index) * scalarSize(type_), scalarSize(type_));
}

ValueRange BrickedVolume::valueRange() const noexcept {
    if (const auto cached = rangeCache_.find(0)) return *cached;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto extend = [&](const ValueRange& r) {
        if (!r.valid()) return;
        lo = std::min(lo, r.min);
        hi = std::max(hi, r.max);
    };
    for (const ValueRange& r : storedRanges_) extend(r);
    // Only the uniform values some brick uses (the constructor's 0 may have been replaced everywhere).
    std::vector<std::uint8_t> used(uniformValueCount(), 0);
    for (const std::uint32_t entry : pageTable_) {
        if (!isStored(entry)) used[entry & ~kUniformBrick] = 1;
    }
    for (std::uint32_t u = 0; u < used.size(); ++u) {
        const double v = uniformValue(u);
        if (used[u] && std::isfinite(v)) extend(ValueRange{v, v});
    }
    const ValueRange range = lo <= hi ? ValueRange{lo, hi} : ValueRange{std::nan(""), std::nan("")};
    rangeCache_.store(0, range);
    return range;
}

std::array<double, 3> BrickedVolume::largestLineSums() const {
    if (const auto cached = rangeCache_.findLineSums(0)) return *cached;
    std::array<double, 3> largest{0.0, 0.0, 0.0};
    // The sums of one column of bricks along axis a: one per line through its kBrickSize^2 cross-section.
    std::vector<double> lines(kBrickSize * kBrickSize);
    for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t u = (a + 1) % 3, v = (a + 2) % 3;
        for (std::uint64_t bv = 0; bv < brickGrid_[v]; ++bv) {
            for (std::uint64_t bu = 0; bu < brickGrid_[u]; ++bu) {
                const std::uint64_t widthU = std::min(kBrickSize, dims_[u] - bu * kBrickSize);
                const std::uint64_t widthV = std::min(kBrickSize, dims_[v] - bv * kBrickSize);
                std::fill(lines.begin(), lines.end(), 0.0);
                double everyLine = 0.0;  // what the column's uniform bricks add to each of its lines
                for (std::uint64_t ba = 0; ba < brickGrid_[a]; ++ba) {
                    std::array<std::uint64_t, 3> b{};
                    b[a] = ba;
                    b[u] = bu;
                    b[v] = bv;
                    const std::uint32_t entry = pageTable_[brickIndex(b[0], b[1], b[2])];
                    const std::uint64_t length = std::min(kBrickSize, dims_[a] - ba * kBrickSize);
                    if (!isStored(entry)) {
                        const double value = uniformValue(entry & ~kUniformBrick);
                        if (std::isfinite(value)) everyLine += value * static_cast<double>(length);
                        continue;
                    }
                    visitScalarType(type_, [&]<class T>(T) {
                        const T* data = reinterpret_cast<const T*>(brickData(entry));
                        std::array<std::uint64_t, 3> stride{1, kStoredBrickSize, kStoredBrickSize * kStoredBrickSize};
                        for (std::uint64_t j = 0; j < widthV; ++j) {
                            for (std::uint64_t i = 0; i < widthU; ++i) {
                                const T* line = data + (i + kBrickBorder) * stride[u] + (j + kBrickBorder) * stride[v] + kBrickBorder * stride[a];
                                double sum = 0.0;
                                for (std::uint64_t k = 0; k < length; ++k) {
                                    const auto value = static_cast<double>(line[k * stride[a]]);
                                    if (std::isfinite(value)) sum += value;
                                }
                                lines[j * kBrickSize + i] += sum;
                            }
                        }
                    });
                }
                for (std::uint64_t j = 0; j < widthV; ++j) {
                    for (std::uint64_t i = 0; i < widthU; ++i) largest[a] = std::max(largest[a], lines[j * kBrickSize + i] + everyLine);
                }
            }
        }
    }
    rangeCache_.storeLineSums(0, largest);
    return largest;
}

Box3 BrickedVolume::localBounds() const noexcept {
    Box3 box;
    box.extend(glm::dvec3(0.0));
    box.extend(glm::dvec3(static_cast<double>(dims_[0] - 1), static_cast<double>(dims_[1] - 1), static_cast<double>(dims_[2] - 1)));
    return box.transformed(indexToLocal());
}

std::byte* BrickedVolume::brickData(std::uint32_t index) noexcept {
    const ChunkPlace place = chunkPlace(index);
    return chunks_[place.chunk].get() + place.offset * storedBrickBytes();
}

const std::byte* BrickedVolume::brickData(std::uint32_t index) const noexcept {
    const ChunkPlace place = chunkPlace(index);
    return chunks_[place.chunk].get() + place.offset * storedBrickBytes();
}

std::span<const std::byte> BrickedVolume::storedBrick(std::uint32_t index) const noexcept {
    return {brickData(index), storedBrickBytes()};
}

ValueRange BrickedVolume::brickRange(std::uint64_t bx, std::uint64_t by, std::uint64_t bz) const noexcept {
    const std::uint32_t entry = pageTable_[brickIndex(bx, by, bz)];
    if (isStored(entry)) return storedRanges_[entry];
    const double v = uniformValue(entry & ~kUniformBrick);
    return std::isfinite(v) ? ValueRange{v, v} : ValueRange{std::nan(""), std::nan("")};
}

std::uint64_t BrickedVolume::storedBytes() const noexcept {
    std::uint64_t chunkBytes = 0;
    for (std::size_t c = 0; c < chunks_.size(); ++c) chunkBytes += chunkBricks(c) * storedBrickBytes();
    return chunkBytes +
           pageTable_.size() * sizeof(std::uint32_t) + storedRanges_.capacity() * sizeof(ValueRange) + uniformValues_.size() +
           uniformLookup_.size() * (sizeof(std::uint64_t) + sizeof(std::uint32_t));
}

bool BrickedVolume::setBrick(std::uint64_t bx, std::uint64_t by, std::uint64_t bz, std::span<const std::byte> bordered) {
    assert(bordered.size() == storedBrickBytes());
    std::uint32_t& entry = pageTable_[brickIndex(bx, by, bz)];
    assert(!isStored(entry));
    rangeCache_.forget();
    const std::size_t valueBytes = scalarSize(type_);
    bool uniform = true;
    for (std::size_t offset = valueBytes; offset < bordered.size() && uniform; offset += valueBytes) {
        uniform = std::memcmp(bordered.data(), bordered.data() + offset, valueBytes) == 0;
    }
    if (uniform) {
        entry = kUniformBrick | uniformIndex(bordered.first(valueBytes));
        return false;
    }
    const std::size_t index = storedBrickCount();
    if (index >= kUniformBrick) throw LimitError(describe() + ": more than 2^31 stored bricks");
    if (chunkPlace(index).chunk == chunks_.size()) {
        const std::size_t bricks = chunkBricks(chunks_.size());
        const std::uint64_t chunkBytes = bricks * storedBrickBytes();
        checkAllocation(storedBytes() + chunkBytes + bricks * sizeof(ValueRange),
                        describe() + " with " + std::to_string(index + bricks) + " stored bricks");
        chunks_.push_back(std::make_unique_for_overwrite<std::byte[]>(static_cast<std::size_t>(chunkBytes)));
        storedRanges_.reserve(index + bricks);
    }
    std::memcpy(brickData(static_cast<std::uint32_t>(index)), bordered.data(), bordered.size());
    storedRanges_.push_back(visitScalarType(type_, [&]<class T>(T) {
        return rangeOf(reinterpret_cast<const T*>(bordered.data()), kStoredBrickVoxels);
    }));
    entry = static_cast<std::uint32_t>(index);
    return true;
}

void BrickedVolume::setUniformBrick(std::uint64_t bx, std::uint64_t by, std::uint64_t bz, std::span<const std::byte> value) {
    assert(value.size() == scalarSize(type_));
    std::uint32_t& entry = pageTable_[brickIndex(bx, by, bz)];
    assert(!isStored(entry));
    rangeCache_.forget();
    entry = kUniformBrick | uniformIndex(value);
}

BrickedVolume BrickedVolume::fromVolume(const Volume& volume, std::size_t step) {
    BrickedVolume out(volume.dims(), volume.scalarType());
    out.setSpacing(volume.spacing());
    out.setOrigin(volume.origin());
    out.setDirection(volume.direction());
    out.setLocalToBuilding(volume.localToBuilding());
    out.setName(volume.name());
    out.setUnit(volume.unit());
    const Dims3& d = volume.dims();
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto values = volume.values<T>(step);
        std::vector<T> block(kStoredBrickVoxels);
        for (std::uint64_t bz = 0; bz < out.brickGrid_[2]; ++bz) {
            for (std::uint64_t by = 0; by < out.brickGrid_[1]; ++by) {
                for (std::uint64_t bx = 0; bx < out.brickGrid_[0]; ++bx) {
                    std::size_t i = 0;
                    for (std::uint64_t k = 0; k < kStoredBrickSize; ++k) {
                        const std::uint64_t z = clampedVoxel(storedStart(bz), k, d[2]);
                        for (std::uint64_t j = 0; j < kStoredBrickSize; ++j) {
                            const std::uint64_t y = clampedVoxel(storedStart(by), j, d[1]);
                            const T* row = values.data() + (z * d[1] + y) * d[0];
                            for (std::uint64_t x = 0; x < kStoredBrickSize; ++x) block[i++] = row[clampedVoxel(storedStart(bx), x, d[0])];
                        }
                    }
                    out.setBrick(bx, by, bz, std::as_bytes(std::span<const T>(block)));
                }
            }
        }
    });
    return out;
}

Volume BrickedVolume::toVolume() const {
    Volume out(dims_, type_);
    out.setSpacing(spacing_);
    out.setOrigin(origin_);
    out.setDirection(direction_);
    out.setLocalToBuilding(localToBuilding_);
    out.setName(name_);
    out.setUnit(unit_);
    visitScalarType(type_, [&]<class T>(T) {
        const auto values = out.mutableValues<T>();
        for (std::uint64_t bz = 0; bz < brickGrid_[2]; ++bz) {
            for (std::uint64_t by = 0; by < brickGrid_[1]; ++by) {
                for (std::uint64_t bx = 0; bx < brickGrid_[0]; ++bx) {
                    const std::uint32_t entry = pageTable_[brickIndex(bx, by, bz)];
                    const T* stored = isStored(entry) ? reinterpret_cast<const T*>(brickData(entry)) : nullptr;
                    T uniform{};
                    if (!stored) {
                        std::memcpy(&uniform, uniformValues_.data() + static_cast<std::size_t>(entry & ~kUniformBrick) * sizeof(T), sizeof(T));
                    }
                    const std::uint64_t x0 = bx * kBrickSize, y0 = by * kBrickSize, z0 = bz * kBrickSize;
                    const std::uint64_t x1 = std::min(dims_[0], x0 + kBrickSize), y1 = std::min(dims_[1], y0 + kBrickSize),
                                        z1 = std::min(dims_[2], z0 + kBrickSize);
                    for (std::uint64_t z = z0; z < z1; ++z) {
                        for (std::uint64_t y = y0; y < y1; ++y) {
                            T* row = values.data() + (z * dims_[1] + y) * dims_[0];
                            if (!stored) {
                                std::fill(row + x0, row + x1, uniform);
                                continue;
                            }
                            const T* src = stored + ((z - z0 + kBrickBorder) * kStoredBrickSize + (y - y0 + kBrickBorder)) * kStoredBrickSize +
                                           kBrickBorder;
                            std::copy(src, src + (x1 - x0), row + x0);
                        }
                    }
                }
            }
        }
    });
    return out;
}

double BrickedVolume::valueAt(std::uint64_t x, std::uint64_t y, std::uint64_t z) const noexcept {
    assert(x < dims_[0] && y < dims_[1] && z < dims_[2]);
    const std::uint64_t bx = x / kBrickSize, by = y / kBrickSize, bz = z / kBrickSize;
    const std::uint32_t entry = pageTable_[brickIndex(bx, by, bz)];
    if (!isStored(entry)) return uniformValue(entry & ~kUniformBrick);
    const std::size_t i = static_cast<std::size_t>(
        ((z - bz * kBrickSize + kBrickBorder) * kStoredBrickSize + (y - by * kBrickSize + kBrickBorder)) * kStoredBrickSize +
        (x - bx * kBrickSize + kBrickBorder));
    const std::byte* brick = brickData(entry);
    return visitScalarType(type_, [&]<class T>(T) { return static_cast<double>(reinterpret_cast<const T*>(brick)[i]); });
}

double BrickedVolume::sampleIndex(const glm::dvec3& q) const noexcept {
    const detail::TrilinearCell cell = detail::trilinearCell(dims_, q);
    // The upper corner is at most one voxel past the lower one, inside the lower corner's brick's
    // border: one page-table lookup serves all eight corners.
    const std::uint64_t bx = cell.lower[0] / kBrickSize, by = cell.lower[1] / kBrickSize, bz = cell.lower[2] / kBrickSize;
    const std::uint32_t entry = pageTable_[brickIndex(bx, by, bz)];
    std::array<double, 8> corners;
    if (!isStored(entry)) {
        corners.fill(uniformValue(entry & ~kUniformBrick));
        return detail::interpolateCell(cell, corners);
    }
    const std::byte* brick = brickData(entry);
    const std::array<std::uint64_t, 3> start{bx * kBrickSize, by * kBrickSize, bz * kBrickSize};
    visitScalarType(type_, [&]<class T>(T) {
        const T* v = reinterpret_cast<const T*>(brick);
        for (int c = 0; c < 8; ++c) {
            const std::uint64_t x = ((c & 1) ? cell.upper[0] : cell.lower[0]) - start[0] + kBrickBorder;
            const std::uint64_t y = ((c & 2) ? cell.upper[1] : cell.lower[1]) - start[1] + kBrickBorder;
            const std::uint64_t z = ((c & 4) ? cell.upper[2] : cell.lower[2]) - start[2] + kBrickBorder;
            corners[static_cast<std::size_t>(c)] = static_cast<double>(v[(z * kStoredBrickSize + y) * kStoredBrickSize + x]);
        }
    });
    return detail::interpolateCell(cell, corners);
}

double BrickedVolume::sampleLocal(const glm::dvec3& p) const noexcept {
    return sampleIndex(glm::dvec3(glm::inverse(indexToLocal()) * glm::dvec4(p, 1.0)));
}

void BrickedVolume::setSpacing(const glm::dvec3& spacing) {
    detail::checkSpacing(spacing);
    spacing_ = spacing;
}

void BrickedVolume::setOrigin(const glm::dvec3& origin) {
    detail::checkOrigin(origin);
    origin_ = origin;
}

void BrickedVolume::setDirection(const glm::dmat3& direction) {
    detail::checkDirection(direction);
    direction_ = direction;
}

void BrickedVolume::setLocalToBuilding(const glm::dmat4& m) {
    detail::checkLocalToBuilding(m);
    localToBuilding_ = m;
}

glm::dmat4 BrickedVolume::indexToLocal() const noexcept { return detail::indexToLocalMatrix(spacing_, origin_, direction_); }

double sampleTrilinear(const Volume& volume, const glm::dvec3& q, std::size_t step) noexcept {
    const detail::TrilinearCell cell = detail::trilinearCell(volume.dims(), q);
    std::array<double, 8> corners;
    for (int c = 0; c < 8; ++c) {
        corners[static_cast<std::size_t>(c)] = volume.valueAt((c & 1) ? cell.upper[0] : cell.lower[0], (c & 2) ? cell.upper[1] : cell.lower[1],
                                                              (c & 4) ? cell.upper[2] : cell.lower[2], step);
    }
    return detail::interpolateCell(cell, corners);
}

double sampleLocal(const Volume& volume, const glm::dvec3& p, std::size_t step) noexcept {
    return sampleTrilinear(volume, glm::dvec3(glm::inverse(volume.indexToLocal()) * glm::dvec4(p, 1.0)), step);
}

}  // namespace bauvox
