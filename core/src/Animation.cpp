#include "bauvox/core/Animation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox {

namespace {

/// Index i of the segment [times[i], times[i+1]] holding t. Precondition: times[0] <= t < times.back().
std::size_t segmentOf(const std::vector<double>& times, double t) {
    const auto after = std::upper_bound(times.begin(), times.end(), t);
    return static_cast<std::size_t>(after - times.begin()) - 1;
}

/// Linear interpolation of keyed values, held outside the keys. Precondition: keys not empty.
double linearAt(const std::vector<ValueKeyframe>& keys, double t) {
    if (t <= keys.front().at) return keys.front().value;
    if (t >= keys.back().at) return keys.back().value;
    const auto after = std::upper_bound(keys.begin(), keys.end(), t, [](double v, const ValueKeyframe& k) { return v < k.at; });
    const ValueKeyframe& b = *after;
    const ValueKeyframe& a = *(after - 1);
    const double w = (t - a.at) / (b.at - a.at);
    return a.value + w * (b.value - a.value);
}

/// Normalised blend of two up vectors; @p a where the blend passes through zero (opposite ups).
glm::dvec3 blendUp(const glm::dvec3& a, const glm::dvec3& b, double w) {
    const glm::dvec3 mixed = (1.0 - w) * glm::normalize(a) + w * glm::normalize(b);
    return glm::length(mixed) < 1e-9 ? a : glm::normalize(mixed);
}

/// The keyframed camera path at @p t; @p base where there are no keyframes.
CameraView pathView(const Animation& animation, const CameraView& base, double t) {
    const auto& keys = animation.camera;
    if (keys.empty()) return base;
    std::vector<double> times;
    std::vector<glm::dvec3> positions, targets;
    for (const CameraKeyframe& k : keys) {
        times.push_back(k.at);
        positions.push_back(k.view.position);
        targets.push_back(k.view.target);
    }
    CameraView view;
    view.position = catmullRom(times, positions, t);
    view.target = catmullRom(times, targets, t);
    if (t <= times.front() || keys.size() == 1) {
        view.up = keys.front().view.up;
        view.fovYDegrees = keys.front().view.fovYDegrees;
    } else if (t >= times.back()) {
        view.up = keys.back().view.up;
        view.fovYDegrees = keys.back().view.fovYDegrees;
    } else {
        const std::size_t i = segmentOf(times, t);
        const double w = (t - times[i]) / (times[i + 1] - times[i]);
        view.up = blendUp(keys[i].view.up, keys[i + 1].view.up, w);
        view.fovYDegrees = keys[i].view.fovYDegrees + w * (keys[i + 1].view.fovYDegrees - keys[i].view.fovYDegrees);
    }
    return view;
}

/// Where an action is at @p t: 0 before its start, 1 from its end on, linear between.
double progressOf(const CameraAction& action, double t) {
    if (t <= action.start) return 0.0;
    if (t >= action.end) return 1.0;
    return (t - action.start) / (action.end - action.start);
}

CameraView applyAction(const CameraAction& action, const CameraView& view, double t) {
    const double u = progressOf(action, t);
    switch (action.kind) {
        case CameraActionKind::Orbit: {
            if (u == 0.0) return view;
            const glm::dvec3 axis = glm::normalize(view.up);
            const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), glm::radians(action.degrees * u), axis);
            CameraView out = view;
            out.position = view.target + glm::dvec3(turn * glm::dvec4(view.position - view.target, 0.0));
            // The up vector is the axis, so it stays.
            return out;
        }
        case CameraActionKind::FlyTo: {
            if (u == 0.0) return view;
            if (u == 1.0) return action.view;
            // Smoothstep: starts and arrives without a jolt in speed.
            const double s = u * u * (3.0 - 2.0 * u);
            CameraView out;
            out.position = view.position + s * (action.view.position - view.position);
            out.target = view.target + s * (action.view.target - view.target);
            out.up = blendUp(view.up, action.view.up, s);
            out.fovYDegrees = view.fovYDegrees + s * (action.view.fovYDegrees - view.fovYDegrees);
            return out;
        }
    }
    return view;
}

}  // namespace

glm::dvec3 catmullRom(const std::vector<double>& times, const std::vector<glm::dvec3>& values, double t) {
    const std::size_t n = times.size();
    if (n == 1 || t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const auto tangent = [&](std::size_t i) {
        const std::size_t lo = i == 0 ? 0 : i - 1;
        const std::size_t hi = i + 1 == n ? i : i + 1;
        return (values[hi] - values[lo]) / (times[hi] - times[lo]);
    };
    const std::size_t i = segmentOf(times, t);
    const double h = times[i + 1] - times[i];
    const double s = (t - times[i]) / h;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    return h00 * values[i] + h10 * h * tangent(i) + h01 * values[i + 1] + h11 * h * tangent(i + 1);
}

Animation withFps(const Animation& animation, int fps) {
    if (!schema::kAnimationFps.allows(fps)) throw Error("fps must be a whole number in 1..240, got " + std::to_string(fps));
    Animation out = animation;
    out.fps = fps;
    if (animation.duration) {
        const double frames = *animation.duration * fps;
        const double whole = std::round(frames);
        if (std::abs(frames - whole) > 1e-9 * std::max(1.0, frames)) {
            std::ostringstream why;
            why << "a duration of " << *animation.duration << " s at " << fps << " frames/s is " << frames
                << " frames; frames must be whole (give \"frames\" instead, or another duration)";
            throw Error(why.str());
        }
        if (whole < 1 || whole > schema::kAnimationFrames.max) {
            std::ostringstream why;
            why << "a duration of " << *animation.duration << " s at " << fps << " frames/s is " << whole << " frames; 1.."
                << static_cast<long long>(schema::kAnimationFrames.max) << " are allowed";
            throw Error(why.str());
        }
        out.frameCount = static_cast<long long>(whole);
    }
    return out;
}

FrameState frameState(const Animation& animation, const Camera& baseCamera, double baseTime, long long frame) {
    FrameState state;
    state.videoTime = static_cast<double>(frame) / animation.fps;
    const double t = state.videoTime;
    CameraView view{baseCamera.position, baseCamera.target, baseCamera.up, baseCamera.fovYDegrees};
    view = pathView(animation, view, t);
    for (const CameraAction& action : animation.actions) view = applyAction(action, view, t);
    state.camera = baseCamera;
    state.camera.position = view.position;
    state.camera.target = view.target;
    state.camera.up = view.up;
    state.camera.fovYDegrees = view.fovYDegrees;
    state.sceneTime = animation.time.empty() ? baseTime : linearAt(animation.time, t);
    for (const LayerOpacityTrack& track : animation.opacity) {
        if (!track.keys.empty()) state.opacity.emplace_back(track.layer, linearAt(track.keys, t));
    }
    return state;
}

void applyFrameState(const FrameState& state, Scene& scene) {
    scene.camera = state.camera;
    scene.time.current = state.sceneTime;
    for (const auto& [name, factor] : state.opacity) {
        for (VolumeLayer& layer : scene.volumes) {
            if (layer.name != name) continue;
            std::vector<OpacityKnot> knots = layer.transferFunction.opacityKnots();
            for (OpacityKnot& k : knots) k.alpha = std::clamp(k.alpha * factor, 0.0, 1.0);
            layer.transferFunction.setOpacityKnots(std::move(knots));
        }
    }
}

}  // namespace bauvox
