#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/PointCloud.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// How the points near a voxel are combined (docs/resampling.md).
enum class ResampleKernel {
    /// Inverse-distance weighting (Shepard 1968): sum(w_i v_i) / sum(w_i), w_i = 1 / d_i^p; a point
    /// closer than 1e-9 of the radius gives its value exactly.
    Shepard,
    /// Normalised Gaussian weighting (Nadaraya-Watson): w_i = exp(-d_i^2 / (2 sigma^2)), cut at the radius.
    Gaussian,
};

/// "shepard", "gaussian".
std::string_view resampleKernelName(ResampleKernel kernel) noexcept;
std::optional<ResampleKernel> resampleKernelFromName(std::string_view name) noexcept;

/// The pseudo-field resampled when a cloud has no scalar field (or when asked for): points per
/// cubic unit within the search radius.
inline constexpr std::string_view kDensityField = "density";

/// Options of resamplePointCloud.
struct ResampleOptions {
    /// The field to resample; empty: the cloud's first field, or kDensityField when it has none.
    std::string field;
    /// Grid spacing in the cloud's units; 0: the median nearest-neighbour distance, widened if
    /// needed so the grid has at most maxAutoVoxels voxels.
    double voxelSize = 0.0;
    /// Search radius; 0: max(2 x median nearest-neighbour distance, voxel size).
    double radius = 0.0;
    ResampleKernel kernel = ResampleKernel::Shepard;
    /// Shepard exponent p (> 0).
    double shepardPower = 2.0;
    /// Gaussian sigma; 0: radius / 2.
    double gaussianSigma = 0.0;
    /// Cap on the voxel count when the voxel size is chosen automatically.
    std::uint64_t maxAutoVoxels = std::uint64_t{1} << 24;
    /// The box the grid covers, in the cloud's coordinates (a room of the building model, when
    /// the scan is in building coordinates); nullopt: the cloud's bounds. Points outside it
    /// still count for the voxels within the radius of them.
    std::optional<Box3> box{};
    /// Worker threads; 0: all hardware threads.
    unsigned threads = 0;
    /// Called from the calling thread, about every 0.1 s; returning false cancels.
    ProgressCallback progress;
};

/// The resampled volume and what it covers.
struct ResampleResult {
    std::shared_ptr<Volume> volume;
    /// The field that was resampled.
    std::string field;
    double voxelSize = 0.0;
    double radius = 0.0;
    /// Median distance from a point to its nearest neighbour (over a sample of up to 20000 points).
    double medianSpacing = 0.0;
    std::uint64_t filledVoxels = 0;
    /// filledVoxels / voxel count: the fraction of voxels with at least one point within the radius.
    double coverage = 0.0;
};

/// Resamples @p cloud into a regular float32 volume with PCL's kd-tree (FLANN), multithreaded.
///
/// The grid's first sample sits at the cloud's (or the box's) minimum corner and the last at or
/// just beyond its maximum; the volume's origin keeps the full double-precision position, and the points are made
/// local (minus the origin) before they go to PCL's single-precision coordinates, so georeferenced
/// offsets of 10^6 m keep sub-millimetre positions. Each voxel takes the kernel-weighted value of
/// the points within the radius of its sample position; a voxel with no point within the radius
/// is empty: NaN (rendered transparent), never 0.
///
/// @throws Error for an empty cloud, an unknown field, non-positive sizes, or coincident points
///         when a size must be derived; LimitError when the grid is too large; Cancelled.
ResampleResult resamplePointCloud(const PointCloud& cloud, const ResampleOptions& options);

/// resamplePointCloud for @p steps values per point (time steps, hours of a year): @p values is
/// point-major (point i's step s at i * steps + s), the volume has one time step per column, all
/// on one grid from one kd-tree and one neighbour search per voxel (options.field is ignored; the
/// volume is called @p name). An automatic voxel size is also widened until every step fits the
/// memory cap.
/// @throws as resamplePointCloud; Error when values.size() != cloud.size() x steps.
ResampleResult resamplePointSteps(const PointCloud& cloud, std::span<const float> values, std::size_t steps,
                                  std::string name, const ResampleOptions& options);

}  // namespace bauvox::importers
