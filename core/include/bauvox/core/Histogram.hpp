#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// How the values of one time step of a volume distribute over a value range: what the
/// transfer-function editor draws behind its curves.
struct Histogram {
    /// The binned range; bin b covers [min + b w, min + (b + 1) w) with w = (max - min) / bins,
    /// the last bin including max.
    double min = 0.0;
    double max = 1.0;
    std::vector<std::uint64_t> counts;
    /// Finite values below min / above max, and NaN ("no data") voxels: counted, not binned.
    std::uint64_t below = 0;
    std::uint64_t above = 0;
    std::uint64_t noData = 0;

    /// The largest bin count (0 for an empty histogram).
    std::uint64_t peak() const noexcept;
};

/// Bins the voxels of time step @p step of @p volume into @p bins equal bins over [min, max].
/// O(voxels). @throws Error unless bins > 0, min < max (both finite) and step < timeStepCount().
Histogram computeHistogram(const Volume& volume, std::size_t step, double min, double max, std::size_t bins);

/// computeHistogram of the dense volume @p bricks stand for (BrickedVolume::toVolume), without
/// densifying it: each stored brick's own voxels (not its border) are binned, and each uniform brick
/// adds its voxel count to its value's bin. O(stored voxels + bricks). @throws Error as above.
Histogram computeHistogram(const BrickedVolume& bricks, double min, double max, std::size_t bins);

}  // namespace bauvox
