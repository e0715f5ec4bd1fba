#include "bauvox/core/Volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "VolumeGrid.hpp"
#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {

std::string describe(const Dims3& dims, ScalarType type, std::size_t steps) {
    std::string s = "volume " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                    std::to_string(dims[2]) + " of " + std::string(scalarTypeName(type));
    if (steps != 1) s += " x " + std::to_string(steps) + " time steps";
    return s;
}

bool allFinite(const double* v, int n) {
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) return false;
    }
    return true;
}

template <class T> void extendRange(std::span<const T> values, double& lo, double& hi) {
    if constexpr (std::is_floating_point_v<T>) {
        T mn = std::numeric_limits<T>::infinity();
        T mx = -std::numeric_limits<T>::infinity();
        for (const T v : values) {
            // NaN compares false both ways, so it never enters the range. Infinities are not data either.
            if (v >= -std::numeric_limits<T>::max() && v <= std::numeric_limits<T>::max()) {
                mn = v < mn ? v : mn;
                mx = v > mx ? v : mx;
            }
        }
        if (mn <= mx) {
            lo = std::fmin(lo, static_cast<double>(mn));
            hi = std::fmax(hi, static_cast<double>(mx));
        }
    } else {
        if (values.empty()) return;
        T mn = values[0];
        T mx = values[0];
        for (const T v : values) {
            mn = v < mn ? v : mn;
            mx = v > mx ? v : mx;
        }
        lo = std::fmin(lo, static_cast<double>(mn));
        hi = std::fmax(hi, static_cast<double>(mx));
    }
}

}  // namespace

Volume::Volume(const Dims3& dims, ScalarType type, std::size_t timeSteps)
    : dims_(dims), type_(type), voxelCount_(0) {
    const std::string what = describe(dims, type, timeSteps);
    if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0) {
        throw LimitError(what + ": every dimension must be at least 1");
    }
    if (timeSteps == 0) throw LimitError(what + ": a volume needs at least one time step");
    const std::uint64_t total = checkedByteCount(dims, type, timeSteps);
    checkAllocation(total, what);
    if (total > std::numeric_limits<std::size_t>::max()) throw LimitError(what + ": too large");
    voxelCount_ = checkedVoxelCount(dims);
    const std::size_t stepBytes = static_cast<std::size_t>(voxelCount_ * scalarSize(type));
    steps_.reserve(timeSteps);
    for (std::size_t s = 0; s < timeSteps; ++s) steps_.emplace_back(stepBytes);
}

double Volume::valueAt(std::uint64_t x, std::uint64_t y, std::uint64_t z, std::size_t step) const noexcept {
    const std::uint64_t i = linearIndex(x, y, z);
    return visitScalarType(type_, [&]<class T>(T) { return static_cast<double>(values<T>(step)[i]); });
}

std::optional<ValueRange> StepRangeCache::find(std::size_t step) const noexcept {
    const std::lock_guard lock(mutex_);
    return step < entries_.size() ? entries_[step].range : std::nullopt;
}

void StepRangeCache::store(std::size_t step, const ValueRange& range) const noexcept {
    const std::lock_guard lock(mutex_);
    try {
        if (entries_.size() <= step) entries_.resize(step + 1);
        entries_[step].range = range;
    } catch (const std::bad_alloc&) {
        // Not cached: the range is computed again next time.
    }
}

std::optional<std::array<double, 3>> StepRangeCache::findLineSums(std::size_t step) const noexcept {
    const std::lock_guard lock(mutex_);
    return step < entries_.size() ? entries_[step].lineSums : std::nullopt;
}

void StepRangeCache::storeLineSums(std::size_t step, const std::array<double, 3>& sums) const noexcept {
    const std::lock_guard lock(mutex_);
    try {
        if (entries_.size() <= step) entries_.resize(step + 1);
        entries_[step].lineSums = sums;
    } catch (const std::bad_alloc&) {
        // Not cached: computed again next time.
    }
}

void StepRangeCache::forget(std::optional<std::size_t> step) noexcept {
    const std::lock_guard lock(mutex_);
    if (!step) entries_.clear();
    else if (*step < entries_.size()) entries_[*step] = Entry{};
}

std::array<double, 3> Volume::largestLineSums(std::size_t step) const {
    if (const auto cached = rangeCache_.findLineSums(step)) return *cached;
    const std::size_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
    std::array<double, 3> largest{0.0, 0.0, 0.0};
    // One pass: rows along x directly, columns along y per slice, lines along z in a plane of sums.
    std::vector<double> alongY(nx), alongZ(nx * ny, 0.0);
    visitScalarType(type_, [&]<class T>(T) {
        const auto v = values<T>(step);
        for (std::size_t z = 0; z < nz; ++z) {
            std::fill(alongY.begin(), alongY.end(), 0.0);
            for (std::size_t y = 0; y < ny; ++y) {
                const T* row = v.data() + (z * ny + y) * nx;
                double alongX = 0.0;
                for (std::size_t x = 0; x < nx; ++x) {
                    const auto value = static_cast<double>(row[x]);
                    if (!std::isfinite(value)) continue;
                    alongX += value;
                    alongY[x] += value;
                    alongZ[y * nx + x] += value;
                }
                largest[0] = std::max(largest[0], alongX);
            }
            for (double s : alongY) largest[1] = std::max(largest[1], s);
        }
    });
    for (double s : alongZ) largest[2] = std::max(largest[2], s);
    rangeCache_.storeLineSums(step, largest);
    return largest;
}

ValueRange Volume::valueRange(std::size_t step) const noexcept {
    if (const auto cached = rangeCache_.find(step)) return *cached;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    visitScalarType(type_, [&]<class T>(T) { extendRange(values<T>(step), lo, hi); });
    const ValueRange range = lo <= hi ? ValueRange{lo, hi} : ValueRange{std::nan(""), std::nan("")};
    rangeCache_.store(step, range);
    return range;
}

ValueRange Volume::valueRange() const noexcept {
    ValueRange all{std::nan(""), std::nan("")};
    for (std::size_t s = 0; s < steps_.size(); ++s) {
        const ValueRange r = valueRange(s);
        if (!r.valid()) continue;
        all = all.valid() ? ValueRange{std::fmin(all.min, r.min), std::fmax(all.max, r.max)} : r;
    }
    return all;
}

void Volume::setSpacing(const glm::dvec3& spacing) {
    detail::checkSpacing(spacing);
    spacing_ = spacing;
}

void Volume::setOrigin(const glm::dvec3& origin) {
    detail::checkOrigin(origin);
    origin_ = origin;
}

void Volume::setDirection(const glm::dmat3& direction) {
    detail::checkDirection(direction);
    direction_ = direction;
}

void Volume::setLocalToBuilding(const glm::dmat4& m) {
    detail::checkLocalToBuilding(m);
    localToBuilding_ = m;
}

void Volume::setTimes(std::vector<double> times) {
    if (!times.empty() && times.size() != steps_.size()) {
        throw Error("volume has " + std::to_string(steps_.size()) + " time steps but " +
                    std::to_string(times.size()) + " times were given");
    }
    times_ = std::move(times);
}

glm::dmat4 Volume::indexToLocal() const noexcept { return detail::indexToLocalMatrix(spacing_, origin_, direction_); }

Box3 Volume::indexBounds() const noexcept {
    Box3 box;
    box.extend(glm::dvec3(0.0));
    box.extend(glm::dvec3(static_cast<double>(dims_[0] - 1), static_cast<double>(dims_[1] - 1),
                          static_cast<double>(dims_[2] - 1)));
    return box;
}

Box3 Volume::localBounds() const noexcept { return indexBounds().transformed(indexToLocal()); }

Box3 Volume::buildingBounds() const noexcept { return indexBounds().transformed(indexToBuilding()); }

namespace detail {

void checkSpacing(const glm::dvec3& spacing) {
    if (!allFinite(&spacing.x, 3) || spacing.x <= 0 || spacing.y <= 0 || spacing.z <= 0) {
        throw Error("volume spacing must be finite and positive, got (" + std::to_string(spacing.x) +
                    ", " + std::to_string(spacing.y) + ", " + std::to_string(spacing.z) + ")");
    }
}

void checkOrigin(const glm::dvec3& origin) {
    if (!allFinite(&origin.x, 3)) throw Error("volume origin must be finite");
}

void checkDirection(const glm::dmat3& direction) {
    if (!allFinite(&direction[0][0], 9)) throw Error("volume direction matrix must be finite");
    const double det = glm::determinant(direction);
    if (!(std::abs(det) > 1e-12)) throw Error("volume direction matrix is singular");
}

void checkLocalToBuilding(const glm::dmat4& m) {
    if (!isInvertibleAffine(m)) {
        throw Error("local -> building transform must be an invertible affine matrix (last row 0 0 0 1)");
    }
}

glm::dmat4 indexToLocalMatrix(const glm::dvec3& spacing, const glm::dvec3& origin, const glm::dmat3& direction) noexcept {
    glm::dmat4 m(1.0);
    for (int c = 0; c < 3; ++c) {
        m[c] = glm::dvec4(direction[c] * spacing[c], 0.0);
    }
    m[3] = glm::dvec4(origin, 1.0);
    return m;
}

}  // namespace detail

bool isInvertibleAffine(const glm::dmat4& m) noexcept {
    if (!allFinite(&m[0][0], 16)) return false;
    // glm is column-major: m[c][r]. The last row is (m[0][3], m[1][3], m[2][3], m[3][3]).
    if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) return false;
    const double det = glm::determinant(glm::dmat3(m));
    return std::abs(det) > 1e-15;
}

}  // namespace bauvox
