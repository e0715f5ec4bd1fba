#include <gtest/gtest.h>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"

using namespace bauvox;

namespace {

std::string sceneWith(const std::string& registration) {
    return R"({"bauvox_scene": 1, "volumes": [{"name": "gpr", "file": "gpr.vdb", "registration": )" + registration + "}]}";
}

std::string errorOf(const std::string& json) {
    try {
        parseScene(json, "/base");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(SceneRegistrationJson, LayerControlPointsRoundTrip) {
    Scene s;
    VolumeLayer layer;
    layer.name = "gpr";
    layer.file = "/base/gpr.vdb";
    LayerRegistration r;
    r.model = RegistrationModel::Affine;
    r.points = {{"A", {0, 0, 0}, {10.25, 4.5, 0.3}},
                {"B", {1.2, 0, 0}, {11.45, 4.5, 0.3}},
                {"C", {0, 0.8, 0}, {10.25, 5.3, 0.3}},
                {"D", {0, 0, -0.3}, {10.25, 4.5, 0.0}}};
    layer.registration = r;
    s.volumes.push_back(layer);
    const std::string text = sceneToJson(s, "/base");
    EXPECT_NE(text.find("\"registration\""), std::string::npos);
    EXPECT_NE(text.find("\"model\": \"affine\""), std::string::npos);
    EXPECT_EQ(parseScene(text, "/base"), s);

    // The standalone control-point document is the same object.
    EXPECT_EQ(parseRegistration(registrationToJson(r)), r);
}

TEST(SceneRegistrationJson, DefaultsToSimilarity) {
    const Scene s = parseScene(sceneWith(R"({"control_points": [
        {"name": "A", "local": [0, 0, 0], "building": [1, 0, 0]},
        {"name": "B", "local": [1, 0, 0], "building": [2, 0, 0]},
        {"name": "C", "local": [0, 1, 0], "building": [1, 1, 0]}]})"), "/base");
    ASSERT_TRUE(s.volumes.at(0).registration);
    EXPECT_EQ(s.volumes[0].registration->model, RegistrationModel::Similarity);
    EXPECT_EQ(s.volumes[0].registration->points.size(), 3u);
}

TEST(SceneRegistrationJson, ErrorsNameTheJsonPath) {
    const std::string three = R"([{"name": "A", "local": [0, 0, 0], "building": [1, 0, 0]},
        {"name": "B", "local": [1, 0, 0], "building": [2, 0, 0]},
        {"name": "C", "local": [0, 1, 0], "building": [1, 1, 0]}])";
    EXPECT_EQ(errorOf(sceneWith(R"({"model": "affine", "control_points": )" + three + "}")),
              "volumes[0].registration.control_points: the affine model needs at least 4 control points, got 3");
    EXPECT_NE(errorOf(sceneWith(R"({"model": "rigidd", "control_points": )" + three + "}"))
                  .find("volumes[0].registration.model: unknown model \"rigidd\" (known: rigid, similarity, affine)"),
              std::string::npos);
    EXPECT_EQ(errorOf(sceneWith(R"({"control_points": [{"name": "A", "local": [0, 0, 0], "building": [1, 0, 0]},
        {"name": "A", "local": [1, 0, 0], "building": [2, 0, 0]}, {"name": "C", "local": [0, 1, 0], "building": [1, 1, 0]}]})")),
              "volumes[0].registration.control_points[1].name: duplicate control point name \"A\"");
    EXPECT_NE(errorOf(sceneWith(R"({"control_points": [{"name": "A", "local": [0, 0], "building": [1, 0, 0]}]})"))
                  .find("control_points"), std::string::npos);
    EXPECT_NE(errorOf(sceneWith(R"({"points": []})")).find("volumes[0].registration.points: unknown key"), std::string::npos);
    EXPECT_NE(errorOf(sceneWith(R"({"control_points": [{"name": "A", "local": [0, 0, 0], "building": [1, 0, 0], "weight": 2},
        {"name": "B", "local": [1, 0, 0], "building": [2, 0, 0]}, {"name": "C", "local": [0, 1, 0], "building": [1, 1, 0]}]})"))
                  .find("control_points[0].weight: unknown key"), std::string::npos);
}
