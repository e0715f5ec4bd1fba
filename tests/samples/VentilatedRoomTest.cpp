// The ventilated room in its first minutes (the transient variant): the series' steps and times,
// the plume and the stratification growing, the files as written and the scene's time line.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "TestSupport.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;
using namespace bauvox::samples::ventilated_room;

namespace fs = std::filesystem;

namespace {

/// The value of @p v's step @p step at voxel centre @p p (building metres on the voxel grid).
double at(const Volume& v, const glm::dvec3& p, std::size_t step) {
    const auto index = [&](double c) { return static_cast<std::uint64_t>(std::llround(c / transient::kSpacing)); };
    return v.valueAt(index(p.x), index(p.y), index(p.z), step);
}

std::string contents(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// In the plume, 0.4 m above the head; below the ceiling, in the room's open part.
constexpr glm::dvec3 kInPlume{2.5, 2.2, 1.8};
constexpr glm::dvec3 kNearCeiling{1.0, 0.6, 2.8};

}  // namespace

TEST(VentilatedRoomTransient, BothSeriesHaveTenStepsEveryThirtySecondsOnTheCoarseGrid) {
    const Volume velocity = transient::airVelocity();
    const Volume temperature = transient::temperature();
    for (const Volume* v : {&velocity, &temperature}) {
        EXPECT_EQ(v->timeStepCount(), transient::kSteps);
        ASSERT_EQ(v->times().size(), transient::kSteps);
        for (std::size_t step = 0; step < transient::kSteps; ++step) EXPECT_EQ(v->times()[step], 30.0 * static_cast<double>(step));
        EXPECT_EQ(v->dims(), (Dims3{51, 41, 31})) << "0.1 m over 5 x 4 x 3 m";
        EXPECT_EQ(v->spacing(), glm::dvec3(0.1));
        EXPECT_EQ(v->scalarType(), ScalarType::Float32);
    }
    EXPECT_EQ(velocity.name(), "air_velocity");
    EXPECT_EQ(velocity.unit(), "m/s");
    EXPECT_EQ(temperature.name(), "temperature");
    EXPECT_EQ(temperature.unit(), "degC");
}

TEST(VentilatedRoomTransient, ThePlumeAndTheStratificationGrowWithTime) {
    const Volume velocity = transient::airVelocity();
    const Volume temperature = transient::temperature();
    // At t = 0 the room is well mixed at 21 degrees (a little cooler where the supply air mixes
    // in) and nothing rises above the person but the background motion (0.04 m/s) and the exhaust's pull.
    EXPECT_NEAR(at(temperature, kNearCeiling, 0), 21.0, 0.15);
    EXPECT_LT(at(velocity, kInPlume, 0), 0.06);
    for (std::size_t step = 1; step < transient::kSteps; ++step) {
        EXPECT_GT(at(velocity, kInPlume, step), at(velocity, kInPlume, step - 1)) << "step " << step;
        EXPECT_GT(at(temperature, kInPlume, step), at(temperature, kInPlume, step - 1)) << "step " << step;
        EXPECT_GT(at(temperature, kNearCeiling, step), at(temperature, kNearCeiling, step - 1)) << "step " << step;
    }
    // Smooth: the rise per step shrinks (approach to the steady state), no jumps.
    const auto rise = [&](std::size_t step) { return at(temperature, kNearCeiling, step) - at(temperature, kNearCeiling, step - 1); };
    for (std::size_t step = 2; step < transient::kSteps; ++step) EXPECT_LT(rise(step), rise(step - 1)) << "step " << step;
    // After 270 s the plume is a steady one's (0.26 m/s core scale) and the stratification most of the way.
    EXPECT_GT(at(velocity, kInPlume, transient::kSteps - 1), 0.1);
    EXPECT_LT(at(velocity, kInPlume, transient::kSteps - 1), 0.3);
    EXPECT_GT(at(temperature, kNearCeiling, transient::kSteps - 1), 22.0);
    EXPECT_LT(at(temperature, kNearCeiling, transient::kSteps - 1), 23.0);
    // The supply jet runs from the start: fast near the intake at every step.
    for (std::size_t step = 0; step < transient::kSteps; ++step) EXPECT_GT(at(velocity, {4.8, 2.0, 2.6}, step), 1.0);
}

TEST(VentilatedRoomTransient, TheSceneLoadsWithTheTemperatureAMinuteBehind) {
    test::TempDir dir;
    const fs::path sceneFile = write(dir.path());
    const fs::path transientFile = dir.path() / "scene-transient.json";
    ASSERT_TRUE(fs::exists(transientFile));
    EXPECT_LT(fs::file_size(dir.path() / "room_transient.vdb"), 8u << 20) << "a few MB";

    // Both grids are time series in the file, steps and times exact.
    const auto velocity = importers::readVdb(dir.path() / "room_transient.vdb", "air_velocity");
    const auto temperature = importers::readVdb(dir.path() / "room_transient.vdb", "temperature");
    EXPECT_EQ(velocity->timeStepCount(), transient::kSteps);
    EXPECT_EQ(temperature->times(), transient::temperature().times());
    const Volume written = transient::airVelocity();
    for (std::size_t step = 0; step < transient::kSteps; ++step) {
        const auto read = velocity->bytes(step), expected = written.bytes(step);
        EXPECT_TRUE(std::equal(read.begin(), read.end(), expected.begin(), expected.end())) << "step " << step;
    }

    const Scene scene = readSceneFile(transientFile);
    ASSERT_EQ(scene.volumes.size(), 2u);
    EXPECT_EQ(scene.volumes[0].time.offset, 0.0);
    EXPECT_EQ(scene.volumes[1].time.offset, -60.0);
    EXPECT_EQ(scene.time.interpolation, TimeInterpolation::Linear);
    EXPECT_EQ(scene.time.current, 60.0);
    ASSERT_TRUE(scene.animation);
    EXPECT_EQ(scene.animation->frameCount, 120);
    ASSERT_EQ(scene.animation->time.size(), 2u);
    EXPECT_EQ(scene.animation->time.back().value, 270.0) << "the animation runs to the last step";

    SceneData data = importers::loadSceneData(scene);
    ASSERT_EQ(data.volumes.size(), 2u);
    for (const auto& v : data.volumes) {
        ASSERT_TRUE(v);
        EXPECT_EQ(v->timeStepCount(), transient::kSteps);
    }
    // At 60 s the air speed shows step 2, the temperature (60 - 60 = 0 s) step 0.
    ResolvedLayer speed = resolveLayer(data, 0), temp = resolveLayer(data, 1);
    EXPECT_EQ(speed.timeUnit, TimeUnit::Seconds);
    EXPECT_EQ(speed.time, 60.0);
    EXPECT_EQ(speed.timeStep, 2u);
    EXPECT_EQ(speed.timeBlend, 0.0);
    EXPECT_EQ(temp.time, 0.0);
    EXPECT_EQ(temp.timeStep, 0u);
    // At 135 s: the air speed halfway from step 4 to 5, the temperature (75 s) halfway from 2 to 3.
    data.scene.time.current = 135.0;
    speed = resolveLayer(data, 0);
    temp = resolveLayer(data, 1);
    EXPECT_EQ(speed.timeStep, 4u);
    EXPECT_EQ(speed.blendStep, 5u);
    EXPECT_DOUBLE_EQ(speed.timeBlend, 0.5);
    EXPECT_EQ(temp.time, 75.0);
    EXPECT_EQ(temp.timeStep, 2u);
    EXPECT_EQ(temp.blendStep, 3u);
    EXPECT_DOUBLE_EQ(temp.timeBlend, 0.5);

    // Deterministic: the same scene bytes and the same voxels when written again (OpenVDB gives
    // every file its own UUID, so the .vdb files differ in those bytes only).
    test::TempDir again;
    write(again.path());
    EXPECT_TRUE(contents(again.path() / "scene-transient.json") == contents(transientFile));
    const auto reread = importers::readVdb(again.path() / "room_transient.vdb", "temperature");
    for (std::size_t step = 0; step < transient::kSteps; ++step) {
        const auto a = reread->bytes(step), b = temperature->bytes(step);
        EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "step " << step;
    }
    EXPECT_NE(contents(transientFile).find("room_transient.vdb"), std::string::npos);
    EXPECT_EQ(sceneFile, dir.path() / "scene.json");
}

TEST(VentilatedRoomContours, TheSceneLoadsWithIsothermsOnTheCutAndTheJet) {
    test::TempDir dir;
    write(dir.path());
    const fs::path file = dir.path() / "scene-contours.json";
    ASSERT_TRUE(fs::exists(file));
    const SceneData data = importers::loadSceneFile(file);  // the step is checked against the range here
    const auto& volumes = data.scene.volumes;
    ASSERT_EQ(volumes.size(), 2u);
    ASSERT_TRUE(volumes[1].contours);
    EXPECT_EQ(volumes[1].mode, RenderMode::CrossSection);
    EXPECT_TRUE(volumes[1].contours->layer.empty()) << "the temperature's own isotherms";
    EXPECT_EQ(volumes[1].contours->step, 0.5);
    ASSERT_TRUE(volumes[0].contours);
    EXPECT_EQ(volumes[0].mode, RenderMode::Boundary);
    EXPECT_EQ(volumes[0].contours->layer, "temperature");
    // Several isotherms cross the cut: the temperature spans more than a few steps.
    const auto range = resolveLayer(data, 1).valueRange;
    EXPECT_GT((range[1] - range[0]) / volumes[1].contours->step, 4.0);
}
