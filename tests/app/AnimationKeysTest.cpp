// The keyframe editing behind the viewer's Animation dock (no Qt widgets, no GL).

#include <gtest/gtest.h>

#include "bauvox/core/Error.hpp"
#include "viewer/AnimationKeys.hpp"

namespace bauvox::app {
namespace {

CameraView viewAt(double x) {
    CameraView v;
    v.position = {x, -5.0, 3.0};
    return v;
}

TEST(AnimationKeys, firstKeyMakesAnAnimationAtTheDefaultRate) {
    EXPECT_EQ(nextFreeTime(std::nullopt), 0.0);
    const Animation a = withCameraKey(std::nullopt, 0.0, viewAt(1), std::nullopt);
    EXPECT_EQ(a.fps, 25);
    EXPECT_EQ(a.frameCount, 1);
    ASSERT_EQ(a.camera.size(), 1u);
    EXPECT_TRUE(a.time.empty());
    EXPECT_EQ(nextFreeTime(a), kKeyframeSpacing);
}

TEST(AnimationKeys, keysStaySortedAndTheVideoReachesTheLast) {
    Animation a = withCameraKey(std::nullopt, 4.0, viewAt(1), 100.0);
    a = withCameraKey(a, 1.0, viewAt(2), 50.0);
    ASSERT_EQ(a.camera.size(), 2u);
    EXPECT_EQ(a.camera[0].at, 1.0);
    EXPECT_EQ(a.camera[1].at, 4.0);
    EXPECT_EQ(a.time[0].value, 50.0);
    EXPECT_EQ(a.frameCount, 101);  // frame 100 shows 4 s
    EXPECT_FALSE(a.duration);
    const std::vector<KeyRow> rows = keyRows(a);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0], (KeyRow{KeyRow::Kind::Camera, 0, 1.0}));
    EXPECT_EQ(rows[1], (KeyRow{KeyRow::Kind::Time, 0, 1.0}));
    EXPECT_EQ(rows[3], (KeyRow{KeyRow::Kind::Time, 1, 4.0}));
}

TEST(AnimationKeys, recordingAtAKeysTimeReplacesIt) {
    Animation a = withCameraKey(std::nullopt, 2.0, viewAt(1), std::nullopt);
    a = withCameraKey(a, 2.0, viewAt(7), std::nullopt);
    ASSERT_EQ(a.camera.size(), 1u);
    EXPECT_EQ(a.camera[0].view.position.x, 7.0);
}

TEST(AnimationKeys, aLongerVideoIsNotShortened) {
    Animation a;
    a.fps = 10;
    a.duration = 10.0;
    a.frameCount = 100;
    a = withCameraKey(a, 3.0, viewAt(1), std::nullopt);
    EXPECT_EQ(a.frameCount, 100);
    EXPECT_EQ(a.duration, 10.0);
}

TEST(AnimationKeys, retimingRefusesAnOccupiedTimeAndResorts) {
    Animation a = withCameraKey(std::nullopt, 0.0, viewAt(1), std::nullopt);
    a = withCameraKey(a, 2.0, viewAt(2), std::nullopt);
    EXPECT_THROW(withKeyTime(a, KeyRow{KeyRow::Kind::Camera, 0, 0.0}, 2.0), Error);
    EXPECT_THROW(withKeyTime(a, KeyRow{KeyRow::Kind::Camera, 0, 0.0}, -1.0), Error);
    EXPECT_THROW(withCameraKey(a, 1e9, viewAt(3), std::nullopt), Error);
    const Animation moved = withKeyTime(a, KeyRow{KeyRow::Kind::Camera, 0, 0.0}, 5.0);
    ASSERT_EQ(moved.camera.size(), 2u);
    EXPECT_EQ(moved.camera[0].view.position.x, 2.0);
    EXPECT_EQ(moved.camera[1].at, 5.0);
    EXPECT_EQ(moved.frameCount, 126);
    const Animation fewer = withoutKey(moved, KeyRow{KeyRow::Kind::Camera, 0, 2.0});
    ASSERT_EQ(fewer.camera.size(), 1u);
    EXPECT_EQ(fewer.camera[0].at, 5.0);
}

}  // namespace
}  // namespace bauvox::app
