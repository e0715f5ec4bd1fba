#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <random>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/PointCloudResampler.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

double field(const glm::dvec3& p) { return std::sin(3.0 * p.x) * std::cos(2.0 * p.y) + 0.5 * p.z; }

/// @p n points uniformly in the unit cube (offset by @p offset), valued by field() of the local position.
PointCloud randomCloud(std::size_t n, const glm::dvec3& offset, unsigned seed) {
    std::mt19937 rng(seed);
    const auto u = [&] { return static_cast<double>(rng()) / 4294967296.0; };
    std::vector<glm::dvec3> positions;
    std::vector<double> values;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 p{u(), u(), u()};
        positions.push_back(p + offset);
        values.push_back(field(p));
    }
    PointCloud cloud(std::move(positions));
    cloud.addField("value", std::move(values));
    return cloud;
}

struct Errors {
    double meanAbs = 0, maxAbs = 0;
    std::uint64_t compared = 0;
};

/// Errors against field() at the voxel positions, over voxels at least @p margin inside the cube
/// (near the faces a kernel sees points on one side only).
Errors compareInterior(const Volume& v, const glm::dvec3& offset, double margin) {
    Errors e;
    const auto values = v.values<float>();
    for (std::uint64_t z = 0; z < v.dims()[2]; ++z) {
        for (std::uint64_t y = 0; y < v.dims()[1]; ++y) {
            for (std::uint64_t x = 0; x < v.dims()[0]; ++x) {
                const glm::dvec3 local = v.origin() + v.spacing() * glm::dvec3(x, y, z) - offset;
                if (glm::any(glm::lessThan(local, glm::dvec3(margin))) || glm::any(glm::greaterThan(local, glm::dvec3(1.0 - margin)))) continue;
                const float value = values[v.linearIndex(x, y, z)];
                EXPECT_FALSE(std::isnan(value)) << "interior voxel empty at " << x << " " << y << " " << z;
                const double d = std::abs(value - field(local));
                e.meanAbs += d;
                e.maxAbs = std::max(e.maxAbs, d);
                ++e.compared;
            }
        }
    }
    e.meanAbs /= static_cast<double>(std::max<std::uint64_t>(1, e.compared));
    return e;
}

}  // namespace

TEST(PointCloudResampler, ReproducesAnAnalyticFieldWithBothKernels) {
    // 40000 random points in a unit cube (spacing ~0.03), a field whose gradient reaches ~3.2.
    // Measured: mean |error| 0.0047 (Shepard) / 0.0053 (Gaussian), largest 0.026; the bounds are
    // twice that (docs/resampling.md).
    const PointCloud cloud = randomCloud(40000, glm::dvec3(0.0), 1);
    ResampleOptions options;
    options.voxelSize = 0.05;
    options.radius = 0.08;
    for (ResampleKernel kernel : {ResampleKernel::Shepard, ResampleKernel::Gaussian}) {
        options.kernel = kernel;
        const ResampleResult r = resamplePointCloud(cloud, options);
        EXPECT_EQ(r.field, "value");
        EXPECT_EQ(r.volume->dims(), (Dims3{21, 21, 21}));
        const Errors e = compareInterior(*r.volume, glm::dvec3(0.0), 0.1);
        EXPECT_GT(e.compared, 3000u);
        EXPECT_LT(e.meanAbs, 0.011) << resampleKernelName(kernel);
        EXPECT_LT(e.maxAbs, 0.053) << resampleKernelName(kernel);
        EXPECT_DOUBLE_EQ(r.coverage, 1.0) << "every voxel of a filled cube has a point within 0.08";
        std::printf("[ figures  ] %s, 40000 points, voxel 0.05, radius 0.08: mean |error| %.4f, max %.4f over %llu interior voxels\n",
                    std::string(resampleKernelName(kernel)).c_str(), e.meanAbs, e.maxAbs, static_cast<unsigned long long>(e.compared));
    }
}

TEST(PointCloudResampler, LeavesFarVoxelsEmptyAndReportsCoverage) {
    // Points on two separate blobs: the space between them has no point within the radius.
    std::vector<glm::dvec3> positions;
    std::vector<double> values;
    for (int i = 0; i <= 10; ++i) {
        for (int j = 0; j <= 10; ++j) {
            positions.push_back({0.01 * i, 0.01 * j, 0.0});
            values.push_back(1.0);
            positions.push_back({1.0 + 0.01 * i, 0.01 * j, 0.0});
            values.push_back(3.0);
        }
    }
    PointCloud cloud(positions);
    cloud.addField("value", values);
    ResampleOptions options;
    options.voxelSize = 0.02;
    options.radius = 0.03;
    const ResampleResult r = resamplePointCloud(cloud, options);
    const Volume& v = *r.volume;
    // The points lie in the plane z = 0: a slab of two identical layers half a voxel either side.
    ASSERT_EQ(v.dims(), (Dims3{56, 6, 2}));
    EXPECT_DOUBLE_EQ(v.origin().z, -0.01);
    std::uint64_t filled = 0;
    for (std::uint64_t x = 0; x < v.dims()[0]; ++x) {
        for (std::uint64_t y = 0; y < v.dims()[1]; ++y) {
            const double value = v.valueAt(x, y, 0);
            const double other = v.valueAt(x, y, 1);
            EXPECT_TRUE(value == other || (std::isnan(value) && std::isnan(other))) << "layers differ at " << x << " " << y;
            if (!std::isnan(other)) ++filled;
            const double px = 0.02 * static_cast<double>(x);
            if (px > 0.1 + 0.03 + 1e-9 && px < 1.0 - 0.03 - 1e-9) {
                EXPECT_TRUE(std::isnan(value)) << "voxel " << x << " lies beyond the radius of every point";
            }
            if (px <= 0.1) {
                EXPECT_DOUBLE_EQ(value, 1.0);
            }
            if (px >= 1.0 && y <= 5) {
                EXPECT_DOUBLE_EQ(value, 3.0);
            }
            if (!std::isnan(value)) ++filled;
        }
    }
    EXPECT_EQ(r.filledVoxels, filled);
    EXPECT_DOUBLE_EQ(r.coverage, static_cast<double>(filled) / static_cast<double>(v.voxelCount()));
    EXPECT_LT(r.coverage, 0.3);
    EXPECT_GT(r.coverage, 0.15);
}

TEST(PointCloudResampler, KeepsGeoreferencedOffsetsExact) {
    // A lidar-like offset of 637000 m: made local in double before PCL's floats.
    const glm::dvec3 offset{637012.24, 5849028.31, 431.66};
    const PointCloud cloud = randomCloud(40000, offset, 2);
    ResampleOptions options;
    options.voxelSize = 0.05;
    options.radius = 0.08;
    const ResampleResult r = resamplePointCloud(cloud, options);
    EXPECT_EQ(r.volume->origin(), cloud.bounds().min);
    const Errors e = compareInterior(*r.volume, offset, 0.1);
    EXPECT_LT(e.meanAbs, 0.011);  // the same as without the offset: nothing was lost to float rounding
    EXPECT_LT(e.maxAbs, 0.053);
    std::printf("[ figures  ] shepard with a 637 km offset: mean |error| %.4f, max %.4f\n", e.meanAbs, e.maxAbs);
}

TEST(PointCloudResampler, ShepardReturnsAPointsValueAtThePoint) {
    PointCloud cloud({{0, 0, 0}, {1, 0, 0}});
    cloud.addField("value", {2.0, 4.0});
    ResampleOptions options;
    options.voxelSize = 0.5;
    options.radius = 1.5;
    const ResampleResult r = resamplePointCloud(cloud, options);
    EXPECT_DOUBLE_EQ(r.volume->valueAt(0, 0, 0), 2.0);
    EXPECT_DOUBLE_EQ(r.volume->valueAt(2, 0, 0), 4.0);
    EXPECT_DOUBLE_EQ(r.volume->valueAt(1, 0, 0), 3.0);  // equidistant: the mean
    options.kernel = ResampleKernel::Gaussian;
    options.gaussianSigma = 0.5;
    const ResampleResult g = resamplePointCloud(cloud, options);
    const double w = std::exp(-1.0 / (2.0 * 0.25));
    EXPECT_NEAR(g.volume->valueAt(0, 0, 0), (2.0 + w * 4.0) / (1.0 + w), 1e-6);
}

TEST(PointCloudResampler, ChoosesSizesFromTheDensityAndResamplesDensityWithoutFields) {
    std::vector<glm::dvec3> grid;
    for (int i = 0; i < 20; ++i) {
        for (int j = 0; j < 20; ++j) {
            for (int k = 0; k < 20; ++k) grid.push_back({0.1 * i, 0.1 * j, 0.1 * k});
        }
    }
    const ResampleResult r = resamplePointCloud(PointCloud(grid), {});
    EXPECT_EQ(r.field, "density");
    EXPECT_NEAR(r.medianSpacing, 0.1, 1e-6);
    EXPECT_NEAR(r.voxelSize, 0.1, 1e-6);
    EXPECT_NEAR(r.radius, 0.2, 1e-6);
    // Interior voxel on a point: 1 + 6 + 12 (at 0.141) + 8 (0.173) = 27 points, plus up to 6 at 0.2
    // exactly (on the radius: float rounding decides); density = count / (4/3 pi r^3).
    const double density = r.volume->valueAt(10, 10, 10);
    const double sphere = 4.0 / 3.0 * 3.14159265358979 * 0.008;
    const double count = density * sphere;
    EXPECT_NEAR(count, std::round(count), 1e-3 * count) << "a whole number of points per sphere: " << count;
    EXPECT_GE(count, 27.0);
    EXPECT_LE(count, 33.0);

    ResampleOptions capped;
    capped.maxAutoVoxels = 1000;
    const ResampleResult c = resamplePointCloud(PointCloud(grid), capped);
    EXPECT_LE(c.volume->voxelCount(), 1000u);
}

TEST(PointCloudResampler, ThreadCountDoesNotChangeTheResult) {
    const PointCloud cloud = randomCloud(5000, glm::dvec3(0.0), 3);
    ResampleOptions options;
    options.voxelSize = 0.1;
    options.threads = 1;
    const ResampleResult one = resamplePointCloud(cloud, options);
    options.threads = 4;
    const ResampleResult four = resamplePointCloud(cloud, options);
    ASSERT_EQ(one.volume->voxelCount(), four.volume->voxelCount());
    const auto a = one.volume->values<float>(), b = four.volume->values<float>();
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_TRUE((std::isnan(a[i]) && std::isnan(b[i])) || a[i] == b[i]) << i;
    }
}

TEST(PointCloudResampler, RefusesBadRequestsAndCancels) {
    const PointCloud cloud = randomCloud(1000, glm::dvec3(0.0), 4);
    ResampleOptions unknown;
    unknown.field = "intensity";
    try {
        resamplePointCloud(cloud, unknown);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no field \"intensity\" (it has: value"), std::string::npos) << e.what();
    }
    ResampleOptions huge;
    huge.voxelSize = 1e-7;
    EXPECT_THROW(resamplePointCloud(cloud, huge), LimitError);
    ResampleOptions negative;
    negative.radius = -1.0;
    EXPECT_THROW(resamplePointCloud(cloud, negative), Error);
    EXPECT_THROW(resamplePointCloud(PointCloud(), {}), Error);
    EXPECT_THROW(resamplePointCloud(PointCloud({{1, 1, 1}, {1, 1, 1}}), {}), Error);  // coincident: no size to derive

    ResampleOptions cancel;
    cancel.voxelSize = 0.004;  // 250^3 voxels: long enough to be cancelled
    cancel.progress = [](double, std::string_view) { return false; };
    EXPECT_THROW(resamplePointCloud(cloud, cancel), Cancelled);
}

TEST(PointCloudResampler, AGivenBoxSetsTheGridAndKeepsTheValuesOfTheWholeCloudsGrid) {
    const glm::dvec3 offset(100.0, 200.0, 0.0);
    const PointCloud cloud = randomCloud(20000, offset, 7);
    ResampleOptions options;
    options.voxelSize = 0.05;
    options.radius = 0.1;
    const ResampleResult whole = resamplePointCloud(cloud, options);
    // A box on the whole grid's points, 4 voxels in: the same samples, from a smaller grid.
    Box3 box;
    box.min = whole.volume->origin() + 0.05 * glm::dvec3(4.0);
    box.max = box.min + glm::dvec3(0.4, 0.3, 0.2);
    options.box = box;
    const ResampleResult part = resamplePointCloud(cloud, options);
    const Volume& a = *whole.volume;
    const Volume& b = *part.volume;
    EXPECT_EQ(b.origin(), box.min);
    EXPECT_EQ(b.dims(), (Dims3{9, 7, 5}));
    for (std::uint64_t z = 0; z < 5; ++z) {
        for (std::uint64_t y = 0; y < 7; ++y) {
            for (std::uint64_t x = 0; x < 9; ++x) {
                EXPECT_NEAR(b.values<float>()[b.linearIndex(x, y, z)], a.values<float>()[a.linearIndex(x + 4, y + 4, z + 4)], 1e-4)
                    << x << " " << y << " " << z;
            }
        }
    }
    // A box reaching past the points: the voxels beyond the radius of every point are empty.
    box.min = cloud.bounds().min - glm::dvec3(0.5);
    box.max = cloud.bounds().min + glm::dvec3(0.5);
    options.box = box;
    const ResampleResult past = resamplePointCloud(cloud, options);
    EXPECT_TRUE(std::isnan(past.volume->values<float>()[0])) << "half a metre outside the cloud";
    EXPECT_FALSE(std::isnan(past.volume->values<float>()[past.volume->voxelCount() - 1])) << "inside the cloud";
    // A box in other coordinates (a room of the building, a scan still in the scanner's frame).
    box.min = glm::dvec3(0.0);
    box.max = glm::dvec3(5.0, 4.0, 2.5);
    options.box = box;
    try {
        resamplePointCloud(cloud, options);
        ADD_FAILURE() << "a box away from the points";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("does not overlap the points"), std::string::npos) << e.what();
    }
}
