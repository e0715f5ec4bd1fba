#include "viewer/AnimationKeys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bauvox/core/Error.hpp"

namespace bauvox::app {

namespace {

std::string secondsText(double at) {
    std::ostringstream out;
    out << at << " s";
    return out.str();
}

void checkTime(double at) {
    if (!schema::kKeyframeTime.allows(at)) {
        std::ostringstream out;
        out << "a keyframe's video time must be " << schema::kKeyframeTime.min << " to " << schema::kKeyframeTime.max << " s, got " << at;
        throw Error(out.str());
    }
}

/// Puts @p key into @p keys sorted by time, replacing one at the same time.
template <typename Key>
void insertKey(std::vector<Key>& keys, Key key) {
    const auto at = std::lower_bound(keys.begin(), keys.end(), key.at, [](const Key& k, double t) { return k.at < t; });
    if (at != keys.end() && at->at == key.at) *at = std::move(key);
    else keys.insert(at, std::move(key));
}

/// Moves keys[index] to @p time, keeping the list sorted. @throws Error if another key is there.
template <typename Key>
void moveKey(std::vector<Key>& keys, std::size_t index, double time, const char* what) {
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (i != index && keys[i].at == time) throw Error("there is already a " + std::string(what) + " keyframe at " + secondsText(time));
    }
    Key key = keys[index];
    key.at = time;
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(index));
    insertKey(keys, std::move(key));
}

}  // namespace

std::vector<KeyRow> keyRows(const Animation& animation) {
    std::vector<KeyRow> rows;
    for (std::size_t i = 0; i < animation.camera.size(); ++i) rows.push_back({KeyRow::Kind::Camera, i, animation.camera[i].at});
    for (std::size_t i = 0; i < animation.time.size(); ++i) rows.push_back({KeyRow::Kind::Time, i, animation.time[i].at});
    std::stable_sort(rows.begin(), rows.end(), [](const KeyRow& a, const KeyRow& b) { return a.at < b.at; });
    return rows;
}

double nextFreeTime(const std::optional<Animation>& animation) {
    if (!animation) return 0.0;
    const std::vector<KeyRow> rows = keyRows(*animation);
    return rows.empty() ? 0.0 : rows.back().at + kKeyframeSpacing;
}

void coverKeys(Animation& animation) {
    const std::vector<KeyRow> rows = keyRows(animation);
    if (rows.empty()) return;
    const long long needed = std::llround(rows.back().at * animation.fps) + 1;
    if (animation.frameCount >= needed) return;
    animation.frameCount = std::min(needed, static_cast<long long>(schema::kAnimationFrames.max));
    animation.duration.reset();
}

Animation withCameraKey(std::optional<Animation> animation, double at, const CameraView& view, std::optional<double> sceneTime) {
    checkTime(at);
    Animation out = animation ? std::move(*animation) : Animation{};
    insertKey(out.camera, CameraKeyframe{at, view});
    if (sceneTime) insertKey(out.time, ValueKeyframe{at, *sceneTime});
    coverKeys(out);
    return out;
}

Animation withoutKey(Animation animation, const KeyRow& row) {
    switch (row.kind) {
        case KeyRow::Kind::Camera:
            if (row.index < animation.camera.size()) animation.camera.erase(animation.camera.begin() + static_cast<std::ptrdiff_t>(row.index));
            break;
        case KeyRow::Kind::Time:
            if (row.index < animation.time.size()) animation.time.erase(animation.time.begin() + static_cast<std::ptrdiff_t>(row.index));
            break;
    }
    return animation;
}

Animation withKeyTime(Animation animation, const KeyRow& row, double at) {
    checkTime(at);
    switch (row.kind) {
        case KeyRow::Kind::Camera: moveKey(animation.camera, row.index, at, "camera"); break;
        case KeyRow::Kind::Time: moveKey(animation.time, row.index, at, "time"); break;
    }
    coverKeys(animation);
    return animation;
}

}  // namespace bauvox::app
