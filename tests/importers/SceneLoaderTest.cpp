#include <gtest/gtest.h>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;

TEST(SceneLoader, LoadsTheVentilatedRoomSample) {
    test::TempDir dir;
    const auto scenes = samples::writeSamples(dir.path());
    ASSERT_EQ(scenes.size(), samples::availableSamples().size());  // the ventilated room comes first
    const SceneData data = importers::loadSceneFile(scenes[0]);
    ASSERT_TRUE(data.mesh);
    ASSERT_EQ(data.volumes.size(), 2u);
    EXPECT_EQ(data.volumes[0]->name(), "air_velocity");
    EXPECT_EQ(data.volumes[0]->unit(), "m/s");
    EXPECT_EQ(data.volumes[1]->name(), "temperature");
    EXPECT_EQ(data.volumes[0]->dims(), (Dims3{101, 81, 61}));
    const ValueRange speed = data.volumes[0]->valueRange();
    EXPECT_GE(speed.min, 0.0);
    EXPECT_GT(speed.max, 1.0);  // the supply jet
    EXPECT_LT(speed.max, 2.0);
    const ValueRange temperature = data.volumes[1]->valueRange();
    EXPECT_GT(temperature.min, 15.0);
    EXPECT_LT(temperature.max, 36.0);
    bool person = false;
    for (const MeshPart& p : data.mesh->parts) person = person || p.name.rfind("Person", 0) == 0;
    EXPECT_TRUE(person);
}

TEST(SceneLoader, HiddenPartsAreMarkedInvisible) {
    test::TempDir dir;
    Scene scene = samples::ventilated_room::scene(dir.path());
    samples::ventilated_room::write(dir.path());
    scene.model->hiddenParts = {"Ceiling", "Air-Intake", "Exhaust"};
    const SceneData data = importers::loadSceneData(scene);
    std::vector<std::string> hidden;
    for (const MeshPart& p : data.mesh->parts) {
        if (!p.visible) hidden.push_back(p.name);
    }
    EXPECT_EQ(hidden, (std::vector<std::string>{"Ceiling", "Air-Intake", "Exhaust"}));
}

TEST(SceneLoader, ContoursWithTooManyLevelsAreAnError) {
    test::TempDir dir;
    Scene scene = samples::ventilated_room::scene(dir.path());
    samples::ventilated_room::write(dir.path());
    scene.volumes[0].contours = ContourSettings{"temperature", 0.5, 0.0, 1.5, {0.0, 0.0, 0.0, 1.0}};
    EXPECT_NO_THROW(importers::loadSceneData(scene));
    scene.volumes[0].contours->step = 1e-4;
    try {
        importers::loadSceneData(scene);
        FAIL() << "a step of 1e-4 K puts tens of thousands of levels across the temperature's range";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.jsonPath(), "volumes[0].contours.step");
        EXPECT_NE(e.reason().find("levels across the value range"), std::string::npos) << e.what();
        EXPECT_NE(e.reason().find("at most 1000"), std::string::npos) << e.what();
    }
}

TEST(SceneLoader, TimeStepBeyondTheVolumeIsAnError) {
    test::TempDir dir;
    Scene scene = samples::ventilated_room::scene(dir.path());
    samples::ventilated_room::write(dir.path());
    scene.volumes[0].time.frozenStep = 3;
    try {
        importers::loadSceneData(scene);
        FAIL();
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("is frozen at time step 3 but the volume has 1"), std::string::npos) << e.what();
    }
}
