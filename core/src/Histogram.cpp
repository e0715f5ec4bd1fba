#include "bauvox/core/Histogram.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <utility>

#include "bauvox/core/Error.hpp"

namespace bauvox {

std::uint64_t Histogram::peak() const noexcept {
    return counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
}

namespace {

/// An empty histogram of @p bins over [min, max] that counts values into its bins, below, above
/// or no-data: the one binning rule for dense and bricked volumes.
class Binner {
public:
    Binner(double min, double max, std::size_t bins) {
        if (bins == 0) throw Error("histogram needs at least one bin");
        if (!std::isfinite(min) || !std::isfinite(max) || !(min < max)) {
            throw Error("histogram range [" + std::to_string(min) + ", " + std::to_string(max) + "] is empty or not finite");
        }
        h_.min = min;
        h_.max = max;
        h_.counts.assign(bins, 0);
        scale_ = static_cast<double>(bins) / (max - min);
        last_ = static_cast<std::int64_t>(bins) - 1;
    }

    /// Counts @p count voxels of value @p v.
    void add(double v, std::uint64_t count) noexcept {
        if (v != v) {
            h_.noData += count;
        } else if (v < h_.min) {
            h_.below += count;
        } else if (v > h_.max) {
            h_.above += count;
        } else {
            h_.counts[static_cast<std::size_t>(std::min(static_cast<std::int64_t>((v - h_.min) * scale_), last_))] += count;
        }
    }

    Histogram take() { return std::move(h_); }

private:
    Histogram h_;
    double scale_ = 1.0;
    std::int64_t last_ = 0;
};

}  // namespace

Histogram computeHistogram(const Volume& volume, std::size_t step, double min, double max, std::size_t bins) {
    Binner binner(min, max, bins);
    if (step >= volume.timeStepCount()) {
        throw Error("histogram of time step " + std::to_string(step) + " of a volume with " +
                    std::to_string(volume.timeStepCount()) + " steps");
    }
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        for (const T raw : volume.values<T>(step)) binner.add(static_cast<double>(raw), 1);
    });
    return binner.take();
}

Histogram computeHistogram(const BrickedVolume& bricks, double min, double max, std::size_t bins) {
    Binner binner(min, max, bins);
    const auto add = [&](double v, std::uint64_t count) { binner.add(v, count); };
    const Dims3& dims = bricks.dims();
    const Dims3& grid = bricks.brickGrid();
    const std::span<const std::uint32_t> table = bricks.pageTable();
    visitScalarType(bricks.scalarType(), [&]<class T>(T) {
        for (std::uint64_t bz = 0; bz < grid[2]; ++bz) {
            for (std::uint64_t by = 0; by < grid[1]; ++by) {
                for (std::uint64_t bx = 0; bx < grid[0]; ++bx) {
                    // The voxels the brick owns: fewer than kBrickSize in the last brick of an axis.
                    const std::uint64_t n[3] = {std::min(kBrickSize, dims[0] - bx * kBrickSize),
                                                std::min(kBrickSize, dims[1] - by * kBrickSize),
                                                std::min(kBrickSize, dims[2] - bz * kBrickSize)};
                    const std::uint32_t entry = table[bricks.brickIndex(bx, by, bz)];
                    if (!BrickedVolume::isStored(entry)) {
                        add(bricks.uniformValue(entry & ~BrickedVolume::kUniformBrick), n[0] * n[1] * n[2]);
                        continue;
                    }
                    const auto* values = reinterpret_cast<const T*>(bricks.storedBrick(entry).data());
                    for (std::uint64_t k = 0; k < n[2]; ++k) {
                        for (std::uint64_t j = 0; j < n[1]; ++j) {
                            // Stored voxel (i + border, ...) is the brick's own voxel i.
                            const T* row = values + kBrickBorder + kStoredBrickSize * ((j + kBrickBorder) + kStoredBrickSize * (k + kBrickBorder));
                            for (std::uint64_t i = 0; i < n[0]; ++i) add(static_cast<double>(row[i]), 1);
                        }
                    }
                }
            }
        }
    });
    return binner.take();
}

}  // namespace bauvox
