#include "bauvox/core/TimeLine.hpp"

#include <algorithm>
#include <cmath>

namespace bauvox {

TimeUnit timeUnit(const Volume& volume) noexcept { return volume.times().empty() ? TimeUnit::Step : TimeUnit::Seconds; }

std::string_view timeUnitSymbol(TimeUnit unit) noexcept {
    switch (unit) {
        case TimeUnit::Seconds: return "s";
        case TimeUnit::Step: return "step";
    }
    return "";
}

double stepTime(const Volume& volume, std::size_t step) noexcept {
    return volume.times().empty() ? static_cast<double>(step) : volume.times()[step];
}

TimeSample sampleTime(const Volume& volume, double time, TimeInterpolation interpolation) noexcept {
    // One pass over the steps, not a binary search: files may list their steps out of time order.
    const std::size_t count = volume.timeStepCount();
    std::optional<std::size_t> before, after, first, last;  // latest time <= t, earliest time > t, the ends
    for (std::size_t s = 0; s < count; ++s) {
        const double ts = stepTime(volume, s);
        if (!first || ts < stepTime(volume, *first)) first = s;
        if (!last || ts > stepTime(volume, *last)) last = s;
        if (ts <= time && (!before || ts > stepTime(volume, *before))) before = s;
        if (ts > time && (!after || ts < stepTime(volume, *after))) after = s;
    }
    if (!before) return {*first, *first, 0.0};  // before the first time (or t is NaN): hold the first step
    if (!after) return {*before, *before, 0.0};  // at or after the last time: hold it
    const double ta = stepTime(volume, *before), tb = stepTime(volume, *after);
    const double fraction = (time - ta) / (tb - ta);
    switch (interpolation) {
        case TimeInterpolation::Nearest: {
            const std::size_t nearest = fraction <= 0.5 ? *before : *after;
            return {nearest, nearest, 0.0};
        }
        case TimeInterpolation::Linear:
            if (fraction <= 0.0) return {*before, *before, 0.0};
            return {*before, *after, fraction};
    }
    return {*before, *before, 0.0};
}

std::optional<EarlierSample> earlierSample(const Volume& volume, const TimeSample& now, std::size_t k) {
    std::vector<std::size_t> order(volume.timeStepCount());
    for (std::size_t s = 0; s < order.size(); ++s) order[s] = s;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return stepTime(volume, a) < stepTime(volume, b); });
    const auto rank = [&](std::size_t step) { return static_cast<std::size_t>(std::find(order.begin(), order.end(), step) - order.begin()); };
    const std::size_t stepRank = rank(now.step), blendRank = rank(now.blendStep);
    if (k == 0 || stepRank >= order.size() || blendRank >= order.size() || stepRank < k || blendRank < k) return std::nullopt;
    EarlierSample out;
    out.sample = {order[stepRank - k], order[blendRank - k], now.blend};
    out.timeBack = (1.0 - now.blend) * (stepTime(volume, now.step) - stepTime(volume, out.sample.step)) +
                   now.blend * (stepTime(volume, now.blendStep) - stepTime(volume, out.sample.blendStep));
    return out;
}

std::vector<double> stepSceneTimes(const VolumeLayer& layer, const Volume& volume) {
    std::vector<double> out;
    if (layer.time.frozenStep) return out;
    for (std::size_t s = 0; s < volume.timeStepCount(); ++s) out.push_back(stepTime(volume, s) - layer.time.offset);
    return out;
}

std::vector<double> sceneStepTimes(const SceneData& data) {
    std::vector<double> out;
    for (std::size_t i = 0; i < data.scene.volumes.size() && i < data.volumes.size(); ++i) {
        const VolumeLayer& layer = data.scene.volumes[i];
        if (!layer.visible || !data.volumes[i] || data.volumes[i]->timeStepCount() < 2) continue;
        for (double t : stepSceneTimes(layer, *data.volumes[i])) {
            if (std::isfinite(t)) out.push_back(t);
        }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace bauvox
