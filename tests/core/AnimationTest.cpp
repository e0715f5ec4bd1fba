#include <gtest/gtest.h>

#include <cmath>

#include "bauvox/core/Animation.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Scene.hpp"

using namespace bauvox;

namespace {

constexpr double kTol = 1e-9;

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tol = kTol) {
    EXPECT_NEAR(actual.x, expected.x, tol);
    EXPECT_NEAR(actual.y, expected.y, tol);
    EXPECT_NEAR(actual.z, expected.z, tol);
}

Camera cameraAt(const glm::dvec3& position, const glm::dvec3& target) {
    Camera c;
    c.position = position;
    c.target = target;
    c.up = {0, 0, 1};
    c.nearPlane = 0.25;
    c.farPlane = 80.0;
    return c;
}

}  // namespace

TEST(Animation, CatmullRomPassesTheKeysAndMatchesTheHermiteForm) {
    const std::vector<double> times{0.0, 1.0, 2.0};
    const std::vector<glm::dvec3> values{{0, 0, 0}, {1, 0, 0}, {4, 0, 0}};
    for (std::size_t i = 0; i < times.size(); ++i) expectNear(catmullRom(times, values, times[i]), values[i]);
    // Tangents m0 = 1, m1 = (4 - 0) / 2 = 2, m2 = 3; at s = 1/2 the Hermite weights are 1/2, 1/8, 1/2, -1/8.
    EXPECT_NEAR(catmullRom(times, values, 0.5).x, 0.5 * 0 + 0.125 * 1 + 0.5 * 1 - 0.125 * 2, kTol);  // 0.375
    EXPECT_NEAR(catmullRom(times, values, 1.5).x, 0.5 * 1 + 0.125 * 2 + 0.5 * 4 - 0.125 * 3, kTol);  // 2.375
    // Held outside the keys.
    expectNear(catmullRom(times, values, -1.0), values.front());
    expectNear(catmullRom(times, values, 7.0), values.back());
}

TEST(Animation, CatmullRomReproducesUniformMotionOnALine) {
    // Keys on a line at uneven times but constant speed: the spline is that line, at that speed.
    const std::vector<double> times{0.0, 0.5, 2.0, 3.0};
    std::vector<glm::dvec3> values;
    const glm::dvec3 origin{1, 2, 3}, velocity{0.5, -1.0, 2.0};
    for (double t : times) values.push_back(origin + t * velocity);
    for (double t = 0.0; t <= 3.0; t += 0.125) expectNear(catmullRom(times, values, t), origin + t * velocity);
}

TEST(Animation, NoKeysKeepTheSceneCameraAndTime) {
    Animation a;
    a.frameCount = 10;
    const Camera base = cameraAt({3, 4, 5}, {0, 0, 1});
    const FrameState s = frameState(a, base, 42.0, 7);
    EXPECT_EQ(s.camera, base);
    EXPECT_EQ(s.sceneTime, 42.0);
    EXPECT_NEAR(s.videoTime, 7.0 / 25.0, kTol);
    EXPECT_TRUE(s.opacity.empty());
}

TEST(Animation, OrbitTurnsAboutTheTargetAtConstantSpeed) {
    Animation a;
    a.fps = 25;
    a.frameCount = 100;
    a.actions.push_back({CameraActionKind::Orbit, 0.0, 4.0, 360.0, {}});
    const Camera base = cameraAt({11, 1, 2}, {1, 1, 2});
    // 90 degrees a second, counter-clockwise seen from above (+z): +x -> +y -> -x.
    expectNear(frameState(a, base, 0, 0).camera.position, {11, 1, 2});
    expectNear(frameState(a, base, 0, 25).camera.position, {1, 11, 2});
    expectNear(frameState(a, base, 0, 50).camera.position, {-9, 1, 2});
    const double quarter = std::sqrt(0.5) * 10.0;  // 45 degrees at frame 12.5 -> use t = 0.5 s
    a.fps = 2;
    expectNear(frameState(a, base, 0, 1).camera.position, {1 + quarter, 1 + quarter, 2});
    a.fps = 25;
    // The full turn holds after the end; target, up, fov, near and far never change.
    const FrameState after = frameState(a, base, 0, 150);
    expectNear(after.camera.position, {11, 1, 2});
    expectNear(after.camera.target, base.target);
    expectNear(after.camera.up, base.up);
    EXPECT_EQ(after.camera.nearPlane, 0.25);
    EXPECT_EQ(after.camera.farPlane, 80.0);
}

TEST(Animation, OrbitAxisIsTheCamerasUp) {
    Animation a;
    a.fps = 1;
    a.actions.push_back({CameraActionKind::Orbit, 0.0, 1.0, 90.0, {}});
    Camera base = cameraAt({0, 0, 5}, {0, 0, 0});
    base.up = {1, 0, 0};  // about +x: +z -> -y
    expectNear(frameState(a, base, 0, 1).camera.position, {0, -5, 0});
}

TEST(Animation, FlyToEasesWithSmoothstepAndStaysThere) {
    Animation a;
    a.fps = 4;
    CameraView to{{0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 90.0};
    a.actions.push_back({CameraActionKind::FlyTo, 1.0, 3.0, 0.0, to});
    const Camera base = cameraAt({8, 0, 2}, {0, 0, 2});  // fov 45
    expectNear(frameState(a, base, 0, 4).camera.position, base.position);  // t = 1: not yet moved
    // t = 1.5: u = 1/4, smoothstep 3/16 - 2/64 = 0.15625.
    const FrameState early = frameState(a, base, 0, 6);
    const double s = 0.15625;
    expectNear(early.camera.position, base.position + s * (to.position - base.position));
    expectNear(early.camera.target, base.target + s * (to.target - base.target));
    EXPECT_NEAR(early.camera.fovYDegrees, 45.0 + s * 45.0, kTol);
    // t = 2: half way, smoothstep 1/2; up is the normalised blend of z and y.
    const FrameState half = frameState(a, base, 0, 8);
    expectNear(half.camera.position, {4, 0, 6});
    expectNear(half.camera.up, glm::normalize(glm::dvec3(0, 1, 1)));
    const FrameState end = frameState(a, base, 0, 40);
    expectNear(end.camera.position, to.position);
    expectNear(end.camera.up, to.up);
    EXPECT_NEAR(end.camera.fovYDegrees, 90.0, kTol);
}

TEST(Animation, KeyframedPathInterpolatesUpAndFovLinearly) {
    Animation a;
    a.fps = 10;
    a.camera.push_back({0.0, {{0, 0, 0}, {0, 10, 0}, {0, 0, 1}, 30.0}});
    a.camera.push_back({1.0, {{2, 0, 0}, {2, 10, 0}, {1, 0, 0}, 60.0}});
    const Camera base = cameraAt({50, 50, 50}, {0, 0, 0});
    const FrameState s = frameState(a, base, 0, 5);
    // Two keys: both tangents are the chord, so the Hermite curve is the straight line.
    expectNear(s.camera.position, {1, 0, 0});
    expectNear(s.camera.target, {1, 10, 0});
    expectNear(s.camera.up, glm::normalize(glm::dvec3(1, 0, 1)));
    EXPECT_NEAR(s.camera.fovYDegrees, 45.0, kTol);
    EXPECT_EQ(s.camera.farPlane, base.farPlane);
    expectNear(frameState(a, base, 0, 30).camera.position, {2, 0, 0});
}

TEST(Animation, ActionsApplyOnTopOfThePathInOrder) {
    Animation a;
    a.fps = 1;
    a.camera.push_back({0.0, {{10, 0, 0}, {0, 0, 0}, {0, 0, 1}, 45.0}});
    a.actions.push_back({CameraActionKind::FlyTo, 0.0, 1.0, 0.0, {{0, -4, 3}, {0, 0, 3}, {0, 0, 1}, 45.0}});
    a.actions.push_back({CameraActionKind::Orbit, 1.0, 2.0, 180.0, {}});
    const Camera base = cameraAt({1, 1, 1}, {0, 0, 0});
    expectNear(frameState(a, base, 0, 1).camera.position, {0, -4, 3});
    expectNear(frameState(a, base, 0, 2).camera.position, {0, 4, 3});  // the flown-to view, turned half way round
}

TEST(Animation, TimeAndOpacityAreLinearAndHeld) {
    Animation a;
    a.fps = 25;
    a.time = {{1.0, 100.0}, {3.0, 700.0}};
    a.opacity.push_back({"air", {{0.0, 0.0}, {2.0, 1.0}}});
    const Camera base = cameraAt({5, 0, 0}, {0, 0, 0});
    EXPECT_NEAR(frameState(a, base, 9, 0).sceneTime, 100.0, kTol);   // before the first key
    EXPECT_NEAR(frameState(a, base, 9, 50).sceneTime, 400.0, kTol);  // t = 2
    EXPECT_NEAR(frameState(a, base, 9, 60).sceneTime, 520.0, kTol);  // t = 2.4: 100 + 0.7 * 600
    EXPECT_NEAR(frameState(a, base, 9, 500).sceneTime, 700.0, kTol);
    const FrameState s = frameState(a, base, 9, 25);
    ASSERT_EQ(s.opacity.size(), 1u);
    EXPECT_EQ(s.opacity[0].first, "air");
    EXPECT_NEAR(s.opacity[0].second, 0.5, kTol);
}

TEST(Animation, ApplyingAFrameSetsCameraTimeAndScalesTheLayersOpacity) {
    Scene scene;
    VolumeLayer air;
    air.name = "air";
    air.transferFunction = TransferFunction({{0.0, {0, 0, 0}}, {1.0, {1, 1, 1}}}, {{0.0, 0.2}, {0.5, 0.8}, {1.0, 1.0}});
    VolumeLayer other;
    other.name = "other";
    scene.volumes = {air, other};
    FrameState state;
    state.camera = cameraAt({1, 2, 3}, {0, 0, 0});
    state.sceneTime = 12.5;
    state.opacity = {{"air", 0.5}};
    applyFrameState(state, scene);
    ASSERT_TRUE(scene.camera);
    EXPECT_EQ(*scene.camera, state.camera);
    EXPECT_EQ(scene.time.current, 12.5);
    const auto& knots = scene.volumes[0].transferFunction.opacityKnots();
    ASSERT_EQ(knots.size(), 3u);
    EXPECT_NEAR(knots[0].alpha, 0.1, kTol);
    EXPECT_NEAR(knots[1].alpha, 0.4, kTol);
    EXPECT_NEAR(knots[2].alpha, 0.5, kTol);
    EXPECT_EQ(knots[1].position, 0.5);
    EXPECT_EQ(scene.volumes[1].transferFunction, other.transferFunction);
}

TEST(Animation, ChangingTheFpsKeepsTheDurationOrTheFrameCount) {
    Animation byDuration;
    byDuration.duration = 2.0;
    EXPECT_EQ(withFps(byDuration, 30).frameCount, 60);
    EXPECT_EQ(withFps(byDuration, 1).frameCount, 2);
    Animation byFrames;
    byFrames.frameCount = 48;
    EXPECT_EQ(withFps(byFrames, 12).frameCount, 48);
    Animation odd;
    odd.duration = 1.02;
    try {
        (void)withFps(odd, 25);
        FAIL() << "25.5 frames accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("25.5 frames"), std::string::npos) << e.what();
    }
    EXPECT_EQ(withFps(odd, 50).frameCount, 51);
    EXPECT_THROW((void)withFps(byFrames, 0), Error);
    EXPECT_THROW((void)withFps(byFrames, 241), Error);
}
