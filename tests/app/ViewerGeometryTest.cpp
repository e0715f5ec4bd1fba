// The viewer's pure geometry: mouse navigation, layer placement, clip-plane tools. No window.

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "viewer/CameraNavigator.hpp"
#include "viewer/ClipPlaneTools.hpp"
#include "viewer/LayerPlacement.hpp"

using namespace bauvox;
using namespace bauvox::app;

namespace {

Camera sampleCamera() {
    Camera c;
    c.position = {4.0, -3.0, 2.5};
    c.target = {1.0, 1.0, 0.5};
    return c;
}

double distance(const Camera& c) { return glm::length(c.position - c.target); }

}  // namespace

TEST(Navigation, OrbitTurnsAboutTheTargetKeepingTheDistance) {
    const Camera c = sampleCamera();
    const Camera turned = navigation::orbit(c, glm::radians(90.0), 0.0);
    EXPECT_NEAR(distance(turned), distance(c), 1e-9);
    EXPECT_EQ(turned.target, c.target);
    // A quarter turn about the vertical: the horizontal offset rotates by 90 degrees, height kept.
    const glm::dvec3 a = c.position - c.target, b = turned.position - turned.target;
    EXPECT_NEAR(a.z, b.z, 1e-9);
    EXPECT_NEAR(a.x * b.x + a.y * b.y, 0.0, 1e-9);
    EXPECT_GT(a.x * b.y - a.y * b.x, 0.0) << "positive yaw is counter-clockwise seen from above";
}

TEST(Navigation, OrbitStopsShortOfThePoles) {
    const Camera c = sampleCamera();
    const Camera top = navigation::orbit(c, 0.0, glm::radians(500.0));
    const glm::dvec3 offset = glm::normalize(top.position - top.target);
    EXPECT_NEAR(std::acos(offset.z), glm::radians(1.0), 1e-9) << "one degree from straight above";
    EXPECT_NEAR(distance(top), distance(c), 1e-9);
    const Camera bottom = navigation::orbit(c, 0.0, glm::radians(-500.0));
    EXPECT_NEAR(std::acos(glm::normalize(bottom.position - bottom.target).z), glm::radians(179.0), 1e-9);
}

TEST(Navigation, OrbitFromAViewStraightDownKeepsTheScreenOrientation) {
    Camera c = sampleCamera();
    c = navigation::alongAxis(c, 2);  // from above, screen up = +y
    ASSERT_EQ(c.up, glm::dvec3(0, 1, 0));
    const Camera tilted = navigation::orbit(c, 0.0, glm::radians(-10.0));
    // Tilting away from the pole moves the camera to the screen's bottom: towards -y.
    EXPECT_LT(tilted.position.y - tilted.target.y, -1e-3);
    EXPECT_NEAR(tilted.position.x - tilted.target.x, 0.0, 1e-9);
}

TEST(Navigation, PanMovesCameraAndTargetTogetherInTheViewPlane) {
    const Camera c = sampleCamera();
    const Camera moved = navigation::pan(c, 0.25, 0.0);
    const glm::dvec3 shift = moved.target - c.target;
    EXPECT_NEAR(glm::length((moved.position - c.position) - shift), 0.0, 1e-12);
    const glm::dvec3 forward = glm::normalize(c.target - c.position);
    EXPECT_NEAR(glm::dot(shift, forward), 0.0, 1e-9) << "in the view plane";
    const double viewHeight = 2.0 * distance(c) * std::tan(0.5 * glm::radians(c.fovYDegrees));
    EXPECT_NEAR(glm::length(shift), 0.25 * viewHeight, 1e-9) << "a quarter of the view height";
    const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
    EXPECT_LT(glm::dot(shift, right), 0.0) << "dragging right moves the camera left (the scene follows the mouse)";
}

TEST(Navigation, ZoomScalesTheDistanceAndNeverReachesTheTarget) {
    const Camera c = sampleCamera();
    EXPECT_NEAR(distance(navigation::zoom(c, 0.5)), 0.5 * distance(c), 1e-9);
    EXPECT_NEAR(distance(navigation::zoom(c, 1e-12)), 1e-3, 1e-12);
}

TEST(Navigation, LookingAlongAnAxisTwiceFlipsTheView) {
    const Camera c = sampleCamera();
    const Camera x = navigation::alongAxis(c, 0);
    EXPECT_NEAR(glm::dot(glm::normalize(x.position - x.target), glm::dvec3(1, 0, 0)), 1.0, 1e-12);
    EXPECT_NEAR(distance(x), distance(c), 1e-9);
    const Camera flipped = navigation::alongAxis(x, 0);
    EXPECT_NEAR(glm::dot(glm::normalize(flipped.position - flipped.target), glm::dvec3(-1, 0, 0)), 1.0, 1e-12);
    EXPECT_EQ(navigation::alongAxis(c, 1).up, glm::dvec3(0, 0, 1));
}

TEST(Navigation, ClipPlanesEncloseTheScene) {
    Box3 box;
    box.extend(glm::dvec3(0.0));
    box.extend(glm::dvec3(5.0, 4.0, 3.0));
    const Camera fitted = navigation::fitClipPlanes(sampleCamera(), box);
    const double radius = 0.5 * glm::length(box.size());
    const double d = glm::length(sampleCamera().position - box.center());
    EXPECT_GE(fitted.farPlane, d + radius);
    EXPECT_LE(fitted.nearPlane, std::max(d - radius, 0.0) + 1e-9);
    EXPECT_GT(fitted.nearPlane, 0.0);
}

TEST(Navigation, LightAnglesRoundTrip) {
    for (double az : {-170.0, -45.0, 0.0, 30.0, 120.0}) {
        for (double el : {-60.0, 0.0, 25.0, 85.0}) {
            double a = 0.0, e = 0.0;
            navigation::anglesFromDirection(navigation::directionFromAngles(az, el), a, e);
            EXPECT_NEAR(a, az, 1e-9);
            EXPECT_NEAR(e, el, 1e-9);
        }
    }
    EXPECT_NEAR(glm::length(navigation::directionFromAngles(33.0, 44.0)), 1.0, 1e-12);
}

TEST(LayerPlacement, ComposedPlacementsDecomposeToTheSameValues) {
    const glm::dvec3 pivot{2.5, 2.0, 1.5};
    const Placement p{{0.3, -1.2, 0.25}, {10.0, -35.0, 120.0}, {1.5, 0.5, 2.0}};
    const glm::dmat4 m = composePlacement(p, pivot);
    const auto back = decomposePlacement(m, pivot);
    ASSERT_TRUE(back);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(back->translation[a], p.translation[a], 1e-9);
        EXPECT_NEAR(back->rotationDegrees[a], p.rotationDegrees[a], 1e-9);
        EXPECT_NEAR(back->scale[a], p.scale[a], 1e-9);
    }
}

TEST(LayerPlacement, RotationAndScaleTurnAboutThePivot) {
    const glm::dvec3 pivot{2.5, 2.0, 1.5};
    const glm::dmat4 m = composePlacement({{0.0, 0.0, 0.0}, {0.0, 0.0, 90.0}, {2.0, 2.0, 2.0}}, pivot);
    const glm::dvec3 moved = glm::dvec3(m * glm::dvec4(pivot, 1.0));
    EXPECT_NEAR(glm::length(moved - pivot), 0.0, 1e-12) << "the pivot stays put";
    const glm::dvec3 x = glm::dvec3(m * glm::dvec4(pivot + glm::dvec3(1, 0, 0), 1.0)) - pivot;
    EXPECT_NEAR(x.x, 0.0, 1e-12);
    EXPECT_NEAR(x.y, 2.0, 1e-12) << "+x turned to +y and doubled";
    EXPECT_EQ(composePlacement(Placement{}, pivot), glm::dmat4(1.0));
}

TEST(LayerPlacement, ShearAndMirrorsAreNotPlacements) {
    glm::dmat4 shear(1.0);
    shear[1][0] = 0.4;
    EXPECT_FALSE(decomposePlacement(shear, glm::dvec3(0.0)));
    EXPECT_FALSE(decomposePlacement(glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0)), glm::dvec3(0.0)));
    glm::dmat4 projective(1.0);
    projective[0][3] = 0.1;
    EXPECT_FALSE(decomposePlacement(projective, glm::dvec3(0.0)));
}

TEST(LayerPlacement, GimbalLockStillRoundTripsTheTransform) {
    const glm::dvec3 pivot{1.0, 2.0, 3.0};
    const glm::dmat4 m = composePlacement({{0.0, 0.0, 0.0}, {20.0, 90.0, 15.0}, {1.0, 1.0, 1.0}}, pivot);
    const auto back = decomposePlacement(m, pivot);
    ASSERT_TRUE(back);
    const glm::dmat4 again = composePlacement(*back, pivot);
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(again[c][r], m[c][r], 1e-9);
    }
}

TEST(ClipTools, AnAxisPlaneThroughABoxCutsARectangle) {
    Box3 box;
    box.extend(glm::dvec3(0.0));
    box.extend(glm::dvec3(5.0, 4.0, 3.0));
    ClipPlane p;
    p.point = {0.0, 0.0, 1.5};
    p.normal = {0.0, 0.0, 2.0};
    const auto polygon = clip_tools::sectionPolygon(p, box);
    ASSERT_EQ(polygon.size(), 4u);
    double area = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        EXPECT_NEAR(polygon[i].z, 1.5, 1e-12);
        const auto& a = polygon[i];
        const auto& b = polygon[(i + 1) % polygon.size()];
        area += a.x * b.y - b.x * a.y;
    }
    EXPECT_NEAR(std::abs(area) / 2.0, 20.0, 1e-9) << "ordered around: the shoelace area is 5 x 4";
    p.point.z = 7.0;
    EXPECT_TRUE(clip_tools::sectionPolygon(p, box).empty());
}

TEST(ClipTools, AligningTwiceFlipsAndSlidingMovesAlongTheNormal) {
    ClipPlane p;
    p.point = {1.0, 1.0, 1.0};
    p.normal = {0.3, 0.2, 0.9};
    const ClipPlane z = clip_tools::alignWithAxis(p, 2);
    EXPECT_EQ(z.normal, glm::dvec3(0, 0, 1));
    EXPECT_EQ(z.point, p.point);
    EXPECT_EQ(clip_tools::alignWithAxis(z, 2).normal, glm::dvec3(0, 0, -1));
    EXPECT_NEAR(clip_tools::offset(clip_tools::slide(z, 0.5)), 1.5, 1e-12);
    const ClipPlane moved = clip_tools::withOffset(z, glm::dvec3(0, 0, 1), -2.0);
    EXPECT_NEAR(clip_tools::offset(moved), -2.0, 1e-12);
    EXPECT_NEAR(moved.point.x, 1.0, 1e-12) << "the point moves only along the normal";
}

TEST(ClipTools, TurningKeepsTheNormalUnitAndThePlaneNearTheCentre) {
    Box3 box;
    box.extend(glm::dvec3(0.0));
    box.extend(glm::dvec3(4.0));
    const Camera camera = sampleCamera();
    const ClipPlane start = clip_tools::facingCamera(box, camera);
    EXPECT_NEAR(glm::dot(start.normal, glm::normalize(camera.position - camera.target)), 1.0, 1e-12)
        << "removes the half towards the viewer";
    EXPECT_EQ(start.point, box.center());
    const ClipPlane turned = clip_tools::turn(start, 0.4, -0.3, camera, box);
    EXPECT_NEAR(glm::length(turned.normal), 1.0, 1e-12);
    EXPECT_LT(glm::dot(turned.normal, start.normal), 0.99);
    EXPECT_NEAR(glm::dot(turned.normal, box.center() - turned.point), 0.0, 1e-9) << "still through the centre";
}
