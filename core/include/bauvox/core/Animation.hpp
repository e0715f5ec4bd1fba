#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Camera.hpp"
#include "bauvox/core/SceneSchema.hpp"

namespace bauvox {

struct Scene;

/// A view of the camera, as keyframes and fly-to actions give it (near/far come from the scene's
/// camera: an animation moves the camera, it does not change its clip distances).
struct CameraView {
    glm::dvec3 position{5.0, -5.0, 5.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    double fovYDegrees = schema::kFovY.defaultValue;
    bool operator==(const CameraView&) const = default;
};

/// The camera at a video time (seconds from the first frame).
struct CameraKeyframe {
    double at = 0.0;
    CameraView view;
    bool operator==(const CameraKeyframe&) const = default;
};

/// A number (the scene time, a layer's opacity factor) at a video time.
struct ValueKeyframe {
    double at = 0.0;
    double value = 0.0;
    bool operator==(const ValueKeyframe&) const = default;
};

/// The opacity of one layer over the video: a factor in [0, 1] on its transfer function's opacity.
struct LayerOpacityTrack {
    std::string layer;
    std::vector<ValueKeyframe> keys;
    bool operator==(const LayerOpacityTrack&) const = default;
};

enum class CameraActionKind : std::uint8_t {
    /// Turns the camera about its target, about the axis of its up vector, by `degrees` between
    /// `start` and `end` at constant speed (right-handed: positive turns counter-clockwise seen
    /// from above); the turn reached holds after `end`.
    Orbit,
    /// Flies from wherever the camera is at each moment to `view`, eased (smoothstep) between
    /// `start` and `end`; the camera stays at `view` after `end`.
    FlyTo,
};

/// A camera action (VoluViz's camera actions), applied on top of the keyframed camera path.
struct CameraAction {
    CameraActionKind kind = CameraActionKind::Orbit;
    double start = 0.0;
    double end = 1.0;
    /// Orbit: the angle turned.
    double degrees = 360.0;
    /// FlyTo: where it arrives.
    CameraView view;
    bool operator==(const CameraAction&) const = default;
};

/// A scene's animation (docs/scene-format.md, `animation`): a video of `frameCount` frames at
/// `fps`, frame f showing video time f / fps. Keyframe lists are sorted by time, strictly increasing.
struct Animation {
    int fps = static_cast<int>(schema::kAnimationFps.defaultValue);
    /// Frames in the video; the scene gives it as "frames" or as "duration" (seconds x fps, a
    /// whole number). Which one it gave is kept, so that changing the fps keeps the other fixed.
    long long frameCount = 1;
    /// Set when the scene gave the duration: the frame count follows the fps (withFps).
    std::optional<double> duration;
    /// Camera path through keyframes: Catmull-Rom positions and targets, linear up and field of
    /// view; none: the scene's camera.
    std::vector<CameraKeyframe> camera;
    /// Applied in order on top of the path.
    std::vector<CameraAction> actions;
    /// The scene's time, linear between keys; none: the scene's time.current throughout.
    std::vector<ValueKeyframe> time;
    std::vector<LayerOpacityTrack> opacity;
    bool operator==(const Animation&) const = default;
};

/// @p animation at another frame rate: with a duration the frame count becomes duration x fps
/// (@throws Error unless that is a whole number of frames, up to kAnimationFrames.max); with a frame
/// count given, it is kept (the video gets shorter or longer).
Animation withFps(const Animation& animation, int fps);

/// What an animation sets in the scene for one frame.
struct FrameState {
    /// Video time of the frame, seconds.
    double videoTime = 0.0;
    Camera camera;
    /// The scene's time.current.
    double sceneTime = 0.0;
    /// (layer name, factor on its opacity) for every layer with an opacity track.
    std::vector<std::pair<std::string, double>> opacity;
};

/// The state of frame @p frame (0-based; need not be below frameCount) of @p animation:
/// @p baseCamera (the scene's camera, or the framed one) where no keyframe moves it, its near and
/// far planes always; @p baseTime where no time keys are given.
FrameState frameState(const Animation& animation, const Camera& baseCamera, double baseTime, long long frame);

/// Sets @p state in @p scene: the camera, time.current, and each track's layer's opacity knots
/// scaled by its factor. Layers are matched by name (the scene reader checks that they exist).
void applyFrameState(const FrameState& state, Scene& scene);

/// Catmull-Rom interpolation of @p values at @p times (sorted, strictly increasing, same size >= 1)
/// at @p t: cubic Hermite with tangents (v[i+1] - v[i-1]) / (t[i+1] - t[i-1]), one-sided at the
/// ends; held before the first and after the last time. Exposed for the tests.
glm::dvec3 catmullRom(const std::vector<double>& times, const std::vector<glm::dvec3>& values, double t);

}  // namespace bauvox
