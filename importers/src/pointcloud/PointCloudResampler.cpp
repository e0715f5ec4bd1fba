#include "bauvox/importers/PointCloudResampler.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <span>
#include <thread>
#include <vector>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers {

namespace {

constexpr std::size_t kSpacingSample = 20000;

double medianOf(std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

/// Median distance to the nearest other point over an evenly strided sample of the cloud;
/// coincident duplicates are skipped so that repeated points do not make it zero.
double medianSpacing(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const pcl::PointCloud<pcl::PointXYZ>& points) {
    const std::size_t n = points.size();
    const std::size_t stride = std::max<std::size_t>(1, n / kSpacingSample);
    std::vector<double> distances;
    std::vector<int> index(8);
    std::vector<float> squared(8);
    for (std::size_t i = 0; i < n; i += stride) {
        const int found = tree.nearestKSearch(points[i], 8, index, squared);
        for (int k = 0; k < found; ++k) {
            if (squared[static_cast<std::size_t>(k)] > 0.0f) {
                distances.push_back(std::sqrt(static_cast<double>(squared[static_cast<std::size_t>(k)])));
                break;
            }
        }
    }
    if (distances.empty()) return 0.0;
    return medianOf(distances);
}

Dims3 gridDims(const glm::dvec3& extent, double voxel) {
    Dims3 dims{};
    for (int a = 0; a < 3; ++a) {
        const double n = std::ceil(extent[a] / voxel - 1e-9) + 1.0;
        if (!(n < 1e9)) {
            throw LimitError("a grid of voxel size " + std::to_string(voxel) + " over an extent of " +
                             std::to_string(extent[a]) + " would need more than 10^9 voxels along one axis");
        }
        dims[static_cast<std::size_t>(a)] = static_cast<std::uint64_t>(std::max(1.0, n));
    }
    return dims;
}

/// A grid over points that lie in a plane (a work plane of sensors) has one sample along that axis:
/// a box of zero thickness, which the ray caster never enters. Each such axis gets two identical
/// layers, half a voxel either side of the plane, so the slab is one voxel thick, centred on the
/// plane, and every sample inside it reads the plane's value.
std::shared_ptr<Volume> thickenFlatAxes(std::shared_ptr<Volume> volume, const glm::dvec3& extent, double voxel) {
    const Dims3 dims = volume->dims();
    Dims3 thick = dims;
    glm::dvec3 origin = volume->origin();
    bool flat = false;
    for (std::size_t a = 0; a < 3; ++a) {
        if (dims[a] == 1 && extent[static_cast<int>(a)] <= 1e-9 * voxel) {
            thick[a] = 2;
            origin[static_cast<int>(a)] -= 0.5 * voxel;
            flat = true;
        }
    }
    if (!flat) return volume;
    const std::size_t steps = volume->timeStepCount();
    checkAllocation(checkedByteCount(thick, ScalarType::Float32, steps), "slab of the resampled plane");
    auto slab = std::make_shared<Volume>(thick, ScalarType::Float32, steps);
    slab->setSpacing(volume->spacing());
    slab->setOrigin(origin);
    slab->setName(volume->name());
    for (std::size_t s = 0; s < steps; ++s) {
        const auto from = volume->values<float>(s);
        const auto to = slab->mutableValues<float>(s);
        for (std::uint64_t z = 0; z < thick[2]; ++z) {
            for (std::uint64_t y = 0; y < thick[1]; ++y) {
                for (std::uint64_t x = 0; x < thick[0]; ++x) {
                    to[slab->linearIndex(x, y, z)] = from[volume->linearIndex(std::min(x, dims[0] - 1), std::min(y, dims[1] - 1),
                                                                              std::min(z, dims[2] - 1))];
                }
            }
        }
    }
    return slab;
}

}  // namespace

std::string_view resampleKernelName(ResampleKernel kernel) noexcept {
    return kernel == ResampleKernel::Gaussian ? "gaussian" : "shepard";
}

std::optional<ResampleKernel> resampleKernelFromName(std::string_view name) noexcept {
    if (name == "shepard" || name == "idw") return ResampleKernel::Shepard;
    if (name == "gaussian") return ResampleKernel::Gaussian;
    return std::nullopt;
}

namespace {

/// The resampler proper. @p stepValues: point-major, @p steps values per point (one neighbour
/// search per voxel serves every step); nullptr: the density of points (one step).
template <class T>
ResampleResult resampleSteps(const PointCloud& cloud, const T* stepValues, std::size_t steps, std::string fieldName,
                             const ResampleOptions& options) {
    if (cloud.empty()) throw Error("the point cloud is empty: nothing to resample");
    if (steps == 0) throw Error("no values to resample");
    ResampleResult result;
    result.field = std::move(fieldName);
    for (double v : {options.voxelSize, options.radius, options.gaussianSigma}) {
        if (!(v >= 0.0) || !std::isfinite(v)) throw Error("voxel size, radius and sigma must be finite and not negative");
    }
    if (!(options.shepardPower > 0.0) || !std::isfinite(options.shepardPower)) throw Error("the Shepard power must be positive");

    // Make local: the grid origin (the cloud's or the box's minimum corner) is subtracted in
    // double precision before anything becomes a float for PCL.
    const Box3 bounds = options.box.value_or(cloud.bounds());
    if (options.box) {
        if (options.box->empty() || !std::isfinite(options.box->min.x + options.box->min.y + options.box->min.z + options.box->max.x +
                                                   options.box->max.y + options.box->max.z)) {
            throw Error("the resampling box " + boxForMessage(*options.box) + " is empty or not finite");
        }
        // A box in other coordinates than the points (a room in building coordinates, a scan in
        // the scanner's) is the likely mistake; a grid of nothing but NaN would hide it.
        if (!options.box->intersects(cloud.bounds())) {
            throw Error("the resampling box " + boxForMessage(*options.box) + " does not overlap the points (" +
                        boxForMessage(cloud.bounds()) + "): are both in the same coordinates?");
        }
    }
    const glm::dvec3 origin = bounds.min;
    const glm::dvec3 extent = bounds.max - bounds.min;
    auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    checkAllocation(checkedMultiply(cloud.size(), sizeof(pcl::PointXYZ), "point cloud size"), "PCL copy of the point cloud");
    points->resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 p = cloud.positions()[i] - origin;
        (*points)[i] = pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
    }
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(points);
    result.medianSpacing = medianSpacing(tree, *points);

    double voxel = options.voxelSize;
    if (voxel == 0.0) {
        if (!(result.medianSpacing > 0.0)) throw Error("all points coincide: give a voxel size");
        voxel = result.medianSpacing;
        // Widen until the grid fits the cap, and all its steps the memory cap (each widening by
        // the cube root of the excess).
        const double cap = std::min(static_cast<double>(options.maxAutoVoxels),
                                    static_cast<double>(volumeMemoryLimit()) / (sizeof(float) * static_cast<double>(steps)));
        for (int i = 0; i < 64; ++i) {
            const Dims3 d = gridDims(extent, voxel);
            const double count = static_cast<double>(d[0]) * static_cast<double>(d[1]) * static_cast<double>(d[2]);
            if (count <= cap) break;
            voxel *= std::max(1.01, std::cbrt(count / std::max(cap, 1.0)));
        }
    }
    double radius = options.radius;
    if (radius == 0.0) radius = std::max(2.0 * result.medianSpacing, voxel);
    if (!(radius > 0.0)) throw Error("all points coincide: give a search radius");
    const double sigma = options.gaussianSigma > 0.0 ? options.gaussianSigma : 0.5 * radius;
    result.voxelSize = voxel;
    result.radius = radius;

    const Dims3 dims = gridDims(extent, voxel);
    checkAllocation(checkedByteCount(dims, ScalarType::Float32, steps), "resampled volume of " + std::to_string(steps) + " step(s)");
    auto volume = std::make_shared<Volume>(dims, ScalarType::Float32, steps);
    volume->setSpacing(glm::dvec3(voxel));
    volume->setOrigin(origin);
    volume->setName(result.field);
    std::vector<std::span<float>> stepOut;
    for (std::size_t s = 0; s < steps; ++s) stepOut.push_back(volume->mutableValues<float>(s));

    // Coarse occupancy, cells of one radius: a voxel can only have a point within the radius if
    // its cell or one of the 26 around it holds a point, so empty space costs no kd-tree query.
    Dims3 cells{};
    for (int a = 0; a < 3; ++a) {
        cells[static_cast<std::size_t>(a)] = static_cast<std::uint64_t>(std::floor(extent[a] / radius)) + 1;
    }
    const std::uint64_t cellCount = checkedVoxelCount(cells);
    checkAllocation(cellCount, "occupancy grid of the resampler");
    std::vector<std::uint8_t> occupied(static_cast<std::size_t>(cellCount), 0);
    const auto cellOf = [&](double v, int axis) {
        const auto c = static_cast<std::int64_t>(std::floor(v / radius));
        return std::clamp<std::int64_t>(c, 0, static_cast<std::int64_t>(cells[static_cast<std::size_t>(axis)]) - 1);
    };
    for (const pcl::PointXYZ& p : *points) {
        const auto cx = static_cast<std::uint64_t>(cellOf(p.x, 0)), cy = static_cast<std::uint64_t>(cellOf(p.y, 1)),
                   cz = static_cast<std::uint64_t>(cellOf(p.z, 2));
        occupied[static_cast<std::size_t>(cx + cells[0] * (cy + cells[1] * cz))] = 1;
    }
    const auto nearOccupied = [&](double x, double y, double z) {
        const std::int64_t cx = cellOf(x, 0), cy = cellOf(y, 1), cz = cellOf(z, 2);
        for (std::int64_t k = std::max<std::int64_t>(cz - 1, 0); k <= std::min<std::int64_t>(cz + 1, static_cast<std::int64_t>(cells[2]) - 1); ++k) {
            for (std::int64_t j = std::max<std::int64_t>(cy - 1, 0); j <= std::min<std::int64_t>(cy + 1, static_cast<std::int64_t>(cells[1]) - 1); ++j) {
                for (std::int64_t i = std::max<std::int64_t>(cx - 1, 0); i <= std::min<std::int64_t>(cx + 1, static_cast<std::int64_t>(cells[0]) - 1); ++i) {
                    if (occupied[static_cast<std::size_t>(static_cast<std::uint64_t>(i) + cells[0] * (static_cast<std::uint64_t>(j) + cells[1] * static_cast<std::uint64_t>(k)))]) return true;
                }
            }
        }
        return false;
    };

    const double sphere = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    const auto radiusF = static_cast<float>(radius);
    const double exactDistance = 1e-9 * radius;
    const double inverseTwoSigmaSquared = 1.0 / (2.0 * sigma * sigma);
    const float empty = std::numeric_limits<float>::quiet_NaN();

    std::atomic<std::uint64_t> nextSlice{0}, slicesDone{0}, filled{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    std::atomic<bool> failed{false};
    const auto work = [&] {
        std::vector<int> index;
        std::vector<float> squared;
        std::vector<double> sums(steps);
        std::uint64_t localFilled = 0;
        try {
            for (;;) {
                const std::uint64_t z = nextSlice.fetch_add(1);
                if (z >= dims[2] || stop.load(std::memory_order_relaxed)) break;
                for (std::uint64_t y = 0; y < dims[1]; ++y) {
                    for (std::uint64_t x = 0; x < dims[0]; ++x) {
                        const double px = static_cast<double>(x) * voxel, py = static_cast<double>(y) * voxel,
                                     pz = static_cast<double>(z) * voxel;
                        const std::size_t at = volume->linearIndex(x, y, z);
                        const auto fill = [&](float value) {
                            for (std::size_t s = 0; s < steps; ++s) stepOut[s][at] = value;
                        };
                        const int found = nearOccupied(px, py, pz)
                                              ? tree.radiusSearch(pcl::PointXYZ(static_cast<float>(px), static_cast<float>(py),
                                                                                static_cast<float>(pz)),
                                                                  radiusF, index, squared)
                                              : 0;
                        if (found <= 0) {
                            fill(empty);
                            continue;
                        }
                        if (!stepValues) {
                            fill(static_cast<float>(found / sphere));
                            ++localFilled;
                            continue;
                        }
                        // A point at the sample position gives its values exactly (Shepard).
                        std::ptrdiff_t exactPoint = -1;
                        std::fill(sums.begin(), sums.end(), 0.0);
                        double weightSum = 0.0;
                        for (int k = 0; k < found; ++k) {
                            const double d2 = squared[static_cast<std::size_t>(k)];
                            const auto point = static_cast<std::size_t>(index[static_cast<std::size_t>(k)]);
                            double w;
                            if (options.kernel == ResampleKernel::Shepard) {
                                const double d = std::sqrt(d2);
                                if (d <= exactDistance) {
                                    exactPoint = static_cast<std::ptrdiff_t>(point);
                                    break;
                                }
                                w = std::pow(d, -options.shepardPower);
                            } else {
                                w = std::exp(-d2 * inverseTwoSigmaSquared);
                            }
                            weightSum += w;
                            const T* v = stepValues + point * steps;
                            for (std::size_t s = 0; s < steps; ++s) sums[s] += w * static_cast<double>(v[s]);
                        }
                        if (exactPoint >= 0) {
                            const T* v = stepValues + static_cast<std::size_t>(exactPoint) * steps;
                            for (std::size_t s = 0; s < steps; ++s) stepOut[s][at] = static_cast<float>(v[s]);
                            ++localFilled;
                        } else if (weightSum > 0.0) {
                            for (std::size_t s = 0; s < steps; ++s) stepOut[s][at] = static_cast<float>(sums[s] / weightSum);
                            ++localFilled;
                        } else {
                            fill(empty);
                        }
                    }
                }
                slicesDone.fetch_add(1);
            }
        } catch (...) {
            if (!failed.exchange(true)) failure = std::current_exception();
            stop = true;
        }
        filled.fetch_add(localFilled);
    };

    unsigned threadCount = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    threadCount = static_cast<unsigned>(std::min<std::uint64_t>(threadCount, dims[2]));
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threadCount; ++t) workers.emplace_back(work);
    std::exception_ptr cancelled;
    while (slicesDone.load() < dims[2] && !stop.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        try {
            reportProgress(options.progress, static_cast<double>(slicesDone.load()) / static_cast<double>(dims[2]), "resampling");
        } catch (...) {
            cancelled = std::current_exception();
            stop = true;
        }
    }
    for (std::thread& t : workers) t.join();
    if (cancelled) std::rethrow_exception(cancelled);
    if (failure) std::rethrow_exception(failure);
    reportProgress(options.progress, 1.0, "resampling");

    result.filledVoxels = filled.load();
    result.coverage = static_cast<double>(result.filledVoxels) / static_cast<double>(volume->voxelCount());
    const std::uint64_t planeVoxels = volume->voxelCount();
    result.volume = thickenFlatAxes(std::move(volume), extent, voxel);
    result.filledVoxels *= result.volume->voxelCount() / planeVoxels;  // every layer of a slab is the plane
    return result;
}

}  // namespace

ResampleResult resamplePointCloud(const PointCloud& cloud, const ResampleOptions& options) {
    if (cloud.empty()) throw Error("the point cloud is empty: nothing to resample");
    const PointField* field = nullptr;
    if (options.field.empty()) {
        if (!cloud.fields().empty()) field = &cloud.fields().front();
    } else if (options.field != kDensityField) {
        field = cloud.field(options.field);
        if (!field) {
            std::string names;
            for (const PointField& f : cloud.fields()) names += (names.empty() ? "" : ", ") + escapeForMessage(f.name);
            throw Error("the point cloud has no field " + quoteForMessage(options.field) + " (it has: " +
                        (names.empty() ? std::string("no fields") : names) + "; or use \"density\")");
        }
    }
    return resampleSteps<double>(cloud, field ? field->values.data() : nullptr, 1,
                                 field ? field->name : std::string(kDensityField), options);
}

ResampleResult resamplePointSteps(const PointCloud& cloud, std::span<const float> values, std::size_t steps,
                                  std::string name, const ResampleOptions& options) {
    if (steps == 0 || values.size() / steps != cloud.size() || values.size() % steps != 0) {
        throw Error("resamplePointSteps: " + std::to_string(values.size()) + " values are not " + std::to_string(steps) +
                    " step(s) of " + std::to_string(cloud.size()) + " points");
    }
    return resampleSteps<float>(cloud, values.data(), steps, std::move(name), options);
}

}  // namespace bauvox::importers
