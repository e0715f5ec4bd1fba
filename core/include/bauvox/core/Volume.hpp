#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/ScalarType.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox {

/// Smallest and largest finite value of a set of voxels. Both are NaN when the set holds no finite
/// value (all NaN, or empty).
struct ValueRange {
    double min;
    double max;
    /// True when at least one finite value was seen.
    bool valid() const noexcept { return min == min && max == max; }
};

/// The value range and line sums of each time step of a grid once computed (Volume, BrickedVolume).
/// A copy starts empty (the mutex is not copyable, and the copy may be changed independently).
class StepRangeCache {
public:
    StepRangeCache() = default;
    StepRangeCache(const StepRangeCache&) noexcept {}
    StepRangeCache& operator=(const StepRangeCache&) noexcept {
        forget();
        return *this;
    }
    std::optional<ValueRange> find(std::size_t step) const noexcept;
    void store(std::size_t step, const ValueRange& range) const noexcept;
    std::optional<std::array<double, 3>> findLineSums(std::size_t step) const noexcept;
    void storeLineSums(std::size_t step, const std::array<double, 3>& sums) const noexcept;
    /// Forgets @p step (every step when omitted).
    void forget(std::optional<std::size_t> step = std::nullopt) noexcept;

private:
    struct Entry {
        std::optional<ValueRange> range;
        std::optional<std::array<double, 3>> lineSums;
    };
    mutable std::mutex mutex_;
    mutable std::vector<Entry> entries_;
};

/// A regular 3D grid of scalar samples with its geometry: the measured or simulated data of one
/// volume layer.
///
/// Samples sit on the grid points: sample (i, j, k) is at local position
/// origin + direction * (spacing * (i, j, k)), so the volume's extent runs from the first to the last
/// sample (the VTK/NRRD "node" convention). A `local -> building` affine places the local frame in
/// building coordinates (metres, Z up); registration produces it.
///
/// Data is stored as `timeStepCount()` buffers of dims[0]*dims[1]*dims[2] values, x fastest.
/// Values of floating-point volumes may be NaN, meaning "no data" (rendered transparent).
class Volume {
public:
    /// Allocates zero-filled storage for @p timeSteps steps of @p dims voxels of @p type.
    /// @throws LimitError if a dimension is 0, the byte count overflows, or it exceeds
    ///         volumeMemoryLimit(). Nothing is allocated in that case.
    Volume(const Dims3& dims, ScalarType type, std::size_t timeSteps = 1);

    const Dims3& dims() const noexcept { return dims_; }
    ScalarType scalarType() const noexcept { return type_; }
    /// dims[0] * dims[1] * dims[2].
    std::uint64_t voxelCount() const noexcept { return voxelCount_; }
    std::size_t timeStepCount() const noexcept { return steps_.size(); }

    /// Index of voxel (x, y, z) in a step's buffer. Precondition: inside dims.
    std::uint64_t linearIndex(std::uint64_t x, std::uint64_t y, std::uint64_t z) const noexcept {
        assert(x < dims_[0] && y < dims_[1] && z < dims_[2]);
        return x + dims_[0] * (y + dims_[1] * z);
    }

    /// The raw bytes of time step @p step (voxelCount() * scalarSize(scalarType()) bytes).
    std::span<const std::byte> bytes(std::size_t step = 0) const noexcept {
        assert(step < steps_.size());
        return steps_[step];
    }
    /// Writable bytes of @p step; forgets the step's cached value range (the caller changes the values).
    std::span<std::byte> mutableBytes(std::size_t step = 0) noexcept {
        assert(step < steps_.size());
        rangeCache_.forget(step);
        return steps_[step];
    }

    /// Typed view of step @p step. Precondition: T matches scalarType().
    template <class T> std::span<const T> values(std::size_t step = 0) const noexcept {
        assert(scalarTypeOf<T>() == type_);
        const auto b = bytes(step);
        return {reinterpret_cast<const T*>(b.data()), b.size() / sizeof(T)};
    }
    template <class T> std::span<T> mutableValues(std::size_t step = 0) noexcept {
        assert(scalarTypeOf<T>() == type_);
        const auto b = mutableBytes(step);
        return {reinterpret_cast<T*>(b.data()), b.size() / sizeof(T)};
    }

    /// The value of voxel (x, y, z) of @p step, converted to double. Precondition: inside dims.
    double valueAt(std::uint64_t x, std::uint64_t y, std::uint64_t z, std::size_t step = 0) const noexcept;

    /// Finite min/max over every time step; NaN voxels are ignored.
    ValueRange valueRange() const noexcept;
    /// Finite min/max of one time step. O(voxels) the first time, then cached until the step's
    /// values are written through mutableBytes/mutableValues. Safe to call from several threads.
    ValueRange valueRange(std::size_t step) const noexcept;
    /// Per axis a, the largest sum of the finite values of step @p step along one grid line
    /// parallel to a (data units x samples; NaN skipped, 0 for a step without data). Cached like
    /// valueRange. What the automatic accumulation scale is made from (resolveLayer).
    std::array<double, 3> largestLineSums(std::size_t step) const;

    /// Distance between samples along each local axis, in metres (building units). Positive.
    const glm::dvec3& spacing() const noexcept { return spacing_; }
    /// @throws Error unless every component is finite and > 0.
    void setSpacing(const glm::dvec3& spacing);
    /// Local position of sample (0, 0, 0).
    const glm::dvec3& origin() const noexcept { return origin_; }
    void setOrigin(const glm::dvec3& origin);
    /// Columns are the local directions of the i, j, k axes (identity unless the file says otherwise).
    const glm::dmat3& direction() const noexcept { return direction_; }
    /// @throws Error if @p direction is singular or not finite.
    void setDirection(const glm::dmat3& direction);
    /// The affine that places the local frame in building coordinates.
    const glm::dmat4& localToBuilding() const noexcept { return localToBuilding_; }
    /// @throws Error if @p m is not an invertible affine (last row 0 0 0 1).
    void setLocalToBuilding(const glm::dmat4& m);

    /// Continuous grid index (i, j, k) -> local position.
    glm::dmat4 indexToLocal() const noexcept;
    /// Continuous grid index -> building position (localToBuilding() * indexToLocal()).
    glm::dmat4 indexToBuilding() const noexcept { return localToBuilding_ * indexToLocal(); }
    /// The box spanned by the samples, in the local frame (axis-aligned when direction is).
    Box3 localBounds() const noexcept;
    /// Axis-aligned box around the samples in building coordinates.
    Box3 buildingBounds() const noexcept;

    /// Display name ("air velocity").
    const std::string& name() const noexcept { return name_; }
    void setName(std::string name) { name_ = std::move(name); }
    /// Unit of the values ("m/s", "degC"); empty when unknown.
    const std::string& unit() const noexcept { return unit_; }
    void setUnit(std::string unit) { unit_ = std::move(unit); }
    /// Time of each step in seconds; empty, or one entry per step.
    const std::vector<double>& times() const noexcept { return times_; }
    /// @throws Error unless @p times is empty or has timeStepCount() entries.
    void setTimes(std::vector<double> times);

private:
    /// The box [0, n-1] on each axis in continuous index space.
    Box3 indexBounds() const noexcept;

    Dims3 dims_;
    ScalarType type_;
    std::uint64_t voxelCount_;
    std::vector<std::vector<std::byte>> steps_;
    glm::dvec3 spacing_{1.0};
    glm::dvec3 origin_{0.0};
    glm::dmat3 direction_{1.0};
    glm::dmat4 localToBuilding_{1.0};
    std::string name_;
    std::string unit_;
    std::vector<double> times_;
    StepRangeCache rangeCache_;
};

/// True if @p m is an affine transform (last row 0 0 0 1) with finite entries and a
/// non-singular linear part.
bool isInvertibleAffine(const glm::dmat4& m) noexcept;

}  // namespace bauvox
