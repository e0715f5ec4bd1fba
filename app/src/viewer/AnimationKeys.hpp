#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "bauvox/core/Animation.hpp"

namespace bauvox::app {

/// One keyframe as the Animation panel lists it: a camera key or a scene-time key.
struct KeyRow {
    enum class Kind { Camera, Time };
    Kind kind = Kind::Camera;
    /// Index into Animation::camera or Animation::time.
    std::size_t index = 0;
    double at = 0.0;
    bool operator==(const KeyRow&) const = default;
};

/// The camera and time keys of @p animation by video time (a camera key before a time key at the
/// same time).
std::vector<KeyRow> keyRows(const Animation& animation);

/// Seconds between a new keyframe and the last one (the default the panel offers).
inline constexpr double kKeyframeSpacing = 2.0;

/// Where the next keyframe goes by default: 0 without keys, else kKeyframeSpacing after the last
/// camera or time key.
double nextFreeTime(const std::optional<Animation>& animation);

/// @p animation (or a new one at the default fps) with a camera key @p view at video time @p at and,
/// when @p sceneTime is set, a time key of that value at @p at; a key of the same kind already at
/// @p at is replaced (recording again over a key). The video is lengthened to show the key.
/// @throws Error when @p at is outside the keyframe times the scene format allows.
Animation withCameraKey(std::optional<Animation> animation, double at, const CameraView& view, std::optional<double> sceneTime);

/// @p animation without key @p row (which must be one of keyRows(animation)).
Animation withoutKey(Animation animation, const KeyRow& row);

/// @p animation with key @p row moved to video time @p at (the list kept sorted; the video
/// lengthened to show it). @throws Error when another key of the same kind is at @p at, or @p at
/// is outside the allowed times.
Animation withKeyTime(Animation animation, const KeyRow& row, double at);

/// Lengthens @p animation (if needed) so that its last frame shows its last camera or time key:
/// the frame count becomes round(at x fps) + 1 and is kept as "frames" (a duration would have to
/// be a whole number of frames).
void coverKeys(Animation& animation);

}  // namespace bauvox::app
