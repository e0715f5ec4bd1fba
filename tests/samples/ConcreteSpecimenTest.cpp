#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_inverse.hpp>

#include "TestSupport.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;
using namespace bauvox::samples;
namespace fs = std::filesystem;

namespace {

/// The layer's value at building position @p p (trilinear; NaN outside or where data is missing).
double sampleAt(const SceneData& data, std::size_t layer, const glm::dvec3& p) {
    const Volume& v = *data.volumes[layer];
    const glm::dmat4 toIndex = glm::inverse(resolveLayer(data, layer).localToBuilding * v.indexToLocal());
    const glm::dvec3 q(toIndex * glm::dvec4(p, 1.0));
    for (int a = 0; a < 3; ++a) {
        if (q[a] < 0.0 || q[a] > static_cast<double>(v.dims()[static_cast<std::size_t>(a)] - 1)) return std::nan("");
    }
    const glm::dvec3 f = glm::fract(q);
    const auto i = glm::u64vec3(glm::floor(q));
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) {
        const glm::u64vec3 at = glm::min(i + glm::u64vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1),
                                         glm::u64vec3(v.dims()[0] - 1, v.dims()[1] - 1, v.dims()[2] - 1));
        const double w = (c & 1 ? f.x : 1 - f.x) * (c & 2 ? f.y : 1 - f.y) * (c & 4 ? f.z : 1 - f.z);
        sum += w * v.valueAt(at.x, at.y, at.z);
    }
    return sum;
}

class ConcreteSpecimen : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new test::TempDir;
        data_ = new SceneData(importers::loadSceneFile(concrete_specimen::write(dir_->path() / "concrete-specimen")));
    }
    static void TearDownTestSuite() {
        delete data_;
        delete dir_;
    }
    static inline test::TempDir* dir_ = nullptr;
    static inline SceneData* data_ = nullptr;
};

}  // namespace

TEST_F(ConcreteSpecimen, WritesEveryInstrumentFileAndRegistersBothLayersByTheirCorners) {
    const fs::path folder = dir_->path() / "concrete-specimen";
    for (const char* f : {"specimen.obj", "gpr/survey.json", "gpr/line_00.dzt", "gpr/line_28.dzt", "gpr.vdb", "ultrasound.ply",
                          "ultrasound.vdb", "gpr_control_points.csv", "ultrasound_control_points.csv"}) {
        EXPECT_TRUE(fs::exists(folder / f)) << f;
    }
    ASSERT_EQ(data_->scene.volumes.size(), 2u);
    for (const VolumeLayer& layer : data_->scene.volumes) {
        ASSERT_TRUE(layer.registration) << layer.name;
        const auto r = registration::registerControlPoints(layer.registration->points, layer.registration->model);
        EXPECT_LT(r.rms, 0.003) << layer.name << ": 1.5 mm survey noise per axis";
        for (const auto& p : r.points) EXPECT_FALSE(p.suspect) << layer.name << " " << p.name;
    }
    // The georadar is in metres (scale ~1), the ultrasound in millimetres (scale ~0.001).
    const auto scaleOf = [&](std::size_t i) { return std::cbrt(glm::determinant(glm::dmat3(resolveLayer(*data_, i).placement))); };
    EXPECT_NEAR(scaleOf(0), 1.0, 0.002);
    EXPECT_NEAR(scaleOf(1), 0.001, 2e-6);
    // Registered, both volumes cover the block.
    for (std::size_t i = 0; i < 2; ++i) {
        const Box3 b = data_->volumes[i]->localBounds().transformed(resolveLayer(*data_, i).localToBuilding);
        EXPECT_NEAR(b.center().x, concrete_specimen::kMinX + 0.5 * concrete_specimen::kLength, 0.02) << i;
        EXPECT_NEAR(b.center().y, concrete_specimen::kMinY + 0.5 * concrete_specimen::kWidth, 0.02) << i;
    }
}

TEST_F(ConcreteSpecimen, GeoradarReflectionsSitOnTheUpperBars) {
    // Along the vertical through each upper bar (at several points along it), the strongest
    // georadar reflection in the upper half of the block lies at the bar's top surface, within
    // 1 cm; halfway to the next bar, at that depth, the amplitude is a fraction of it. (The lower
    // half holds the pipes and the bottom bars, whose reflections are stronger than some bars'.)
    const std::array<double, 2> range = *data_->scene.volumes[0].valueRange;
    int checked = 0;
    double worst = 0.0, worstRatio = 0.0;
    for (const concrete_specimen::Inclusion& bar : concrete_specimen::inclusions()) {
        if (bar.name != "Rebar-Top-X") continue;
        const double top = bar.a.z + bar.radius;
        for (double x : {2.3, 2.75, 3.2}) {
            double best = -1.0, bestZ = 0.0;
            for (double z = 0.16; z <= 0.3; z += 0.0025) {
                const double v = sampleAt(*data_, 0, {x, bar.a.y, z});
                if (v == v && v > best) {
                    best = v;
                    bestZ = z;
                }
            }
            EXPECT_NEAR(bestZ, top, 0.01) << "bar at y = " << bar.a.y << ", x = " << x;
            ASSERT_TRUE(data_->scene.volumes[0].surface.threshold);
            EXPECT_GT(best, *data_->scene.volumes[0].surface.threshold) << "inside the boundary surface the scene draws";
            EXPECT_GT((best - range[0]) / (range[1] - range[0]), 0.6);
            const double halfway = bar.a.y + (bar.a.y < 2.3 ? 0.1 : -0.1);
            const double between = sampleAt(*data_, 0, {x, halfway, top});
            EXPECT_LT(between, 0.35 * best) << "between the bars at y = " << halfway;
            EXPECT_LT(between, *data_->scene.volumes[0].surface.threshold) << "outside the surface between the bars";
            worst = std::max(worst, std::abs(bestZ - top));
            worstRatio = std::max(worstRatio, between / best);
            ++checked;
        }
    }
    EXPECT_EQ(checked, 15);
    std::printf("[ figures  ] georadar peak vs bar top: largest offset %.1f mm over 15 places; between bars at most %.0f %% of the peak\n",
                1000.0 * worst, 100.0 * worstRatio);
}

TEST_F(ConcreteSpecimen, UltrasoundShowsThePipes) {
    // The ultrasound reflectivity peaks on the PVC pipe's wall and is low in plain concrete.
    const std::array<double, 2> range = *data_->scene.volumes[1].valueRange;
    const auto pipe = [&] {
        for (const auto& inc : concrete_specimen::inclusions()) {
            if (inc.name == "Pipe-PVC") return inc;
        }
        return concrete_specimen::Inclusion{};
    }();
    for (double y : {1.7, 2.0, 2.3}) {
        const double onWall = sampleAt(*data_, 1, {pipe.a.x, y, pipe.a.z + pipe.radius});
        const double concrete = sampleAt(*data_, 1, {pipe.a.x + 0.25, y, pipe.a.z + pipe.radius});
        EXPECT_GT((onWall - range[0]) / (range[1] - range[0]), 0.75) << y;
        EXPECT_LT(concrete, 0.3 * onWall) << y;
    }
}
