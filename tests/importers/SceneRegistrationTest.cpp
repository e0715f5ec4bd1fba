#include <gtest/gtest.h>

#include "TestSupport.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VdbFile.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

/// A scene with one layer over a volume in its own frame (millimetres, with a transform in the
/// file that the control points must replace).
Scene sceneWithControlPoints(const test::TempDir& dir, std::vector<ControlPoint> points) {
    auto volume = test::constantVolume({4, 4, 4}, 1.0f, 10.0);
    volume->setName("ultrasound");
    glm::dmat4 stale(1.0);
    stale[3] = glm::dvec4(100.0, 0.0, 0.0, 1.0);
    volume->setLocalToBuilding(stale);
    const Volume* volumes[] = {volume.get()};
    importers::writeVdb(dir / "us.vdb", volumes);
    Scene s;
    VolumeLayer layer;
    layer.name = "ultrasound";
    layer.file = dir / "us.vdb";
    layer.registration = LayerRegistration{RegistrationModel::Similarity, std::move(points)};
    layer.transform[3] = glm::dvec4(0.0, 0.0, 1.0, 1.0);  // manual adjustment: 1 m up
    s.volumes.push_back(layer);
    return s;
}

}  // namespace

TEST(SceneRegistration, ControlPointsReplaceTheFilesTransformAndTheManualAdjustmentFollows) {
    test::TempDir dir;
    // Local millimetres -> building metres, turned 90 degrees about z and moved to (5, 2, 0).
    const auto toBuilding = [](glm::dvec3 mm) { return glm::dvec3(5.0 - 0.001 * mm.y, 2.0 + 0.001 * mm.x, 0.001 * mm.z); };
    std::vector<ControlPoint> points;
    for (const glm::dvec3 mm : {glm::dvec3(0, 0, 0), glm::dvec3(30, 0, 0), glm::dvec3(0, 30, 0), glm::dvec3(30, 30, 30)}) {
        points.push_back({std::string("P").append(std::to_string(points.size())), mm, toBuilding(mm)});
    }
    const Scene scene = sceneWithControlPoints(dir, points);
    writeSceneFile(scene, dir / "scene.json");
    const SceneData data = importers::loadSceneFile(dir / "scene.json");
    const ResolvedLayer resolved = resolveLayer(data, 0);
    const glm::dvec3 corner(resolved.localToBuilding * glm::dvec4(30.0, 30.0, 30.0, 1.0));
    EXPECT_NEAR(glm::distance(corner, toBuilding({30, 30, 30}) + glm::dvec3(0, 0, 1)), 0.0, 1e-12);
    EXPECT_NEAR(resolved.placement[0][0], 0.0, 1e-12);
    EXPECT_NEAR(resolved.placement[0][1], 0.001, 1e-12);
    EXPECT_NEAR(data.volumes[0]->localToBuilding()[3][0], 100.0, 1e-12) << "the file's own transform is kept as read";
}

TEST(SceneRegistration, DegenerateControlPointsNameTheSceneAndTheLayer) {
    test::TempDir dir;
    std::vector<ControlPoint> line;
    for (int i = 0; i < 4; ++i) line.push_back({std::string("P").append(std::to_string(i)), {i * 10.0, 0, 0}, {i * 0.01, 0, 0}});
    writeSceneFile(sceneWithControlPoints(dir, line), dir / "scene.json");
    try {
        importers::loadSceneFile(dir / "scene.json");
        ADD_FAILURE() << "collinear control points were accepted";
    } catch (const FileError& e) {
        EXPECT_EQ(std::string(e.what()).rfind((dir / "scene.json").string() + ": volumes[0].registration: the control points are collinear", 0), 0u)
            << e.what();
    }
}
