#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "bauvox/core/Scene.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// The unit of a layer's step times.
enum class TimeUnit : std::uint8_t {
    /// The file gives each step a time in seconds (Volume::times()).
    Seconds,
    /// The file gives none: a step's time is its index.
    Step,
};

/// Seconds where @p volume has times, else Step.
TimeUnit timeUnit(const Volume& volume) noexcept;
/// "s" or "step", as the viewer and the render notes write it.
std::string_view timeUnitSymbol(TimeUnit unit) noexcept;
/// The time of step @p step in the volume's unit: its time from the file, else the index.
/// Precondition: step < volume.timeStepCount().
double stepTime(const Volume& volume, std::size_t step) noexcept;

/// Which step(s) of a volume show at one time.
struct TimeSample {
    /// The step shown (the earlier of two blended ones).
    std::size_t step = 0;
    /// The step blended in with weight `blend` (== step when nothing is blended).
    std::size_t blendStep = 0;
    /// In [0, 1): the value is (1 - blend) * step + blend * blendStep.
    double blend = 0.0;
};

/// The step(s) of @p volume at time @p time (its unit). Steps are taken in the order of their
/// times whatever their order in the file. Before the first step's time the first step shows,
/// after the last step's time the last (no blend: the series is held, not extrapolated). Between
/// two neighbouring times ta <= t < tb: Nearest picks the closer one (ta at a tie), Linear blends
/// them with weight (t - ta) / (tb - ta) on tb.
TimeSample sampleTime(const Volume& volume, double time, TimeInterpolation interpolation) noexcept;

/// What a layer showed @p k of its steps earlier than @p now (prev(a, k), rate(a) in derived layers).
struct EarlierSample {
    /// Each of now's steps moved k places back in the order of the step times (steps with equal
    /// times in file order), with now's blend weight.
    TimeSample sample;
    /// The time between now and then in the volume's unit: the difference of the step times,
    /// blended with the same weight ((1 - w) (t_step - t_earlier) + w (t_blend - t_blendEarlier)).
    double timeBack = 0.0;
};

/// @p now moved @p k steps back (k >= 1); nullopt when now's step has fewer than k steps before it
/// (or k is 0), so the earlier value does not exist.
std::optional<EarlierSample> earlierSample(const Volume& volume, const TimeSample& now, std::size_t k);

/// The scene times at which @p layer (not frozen) shows each of @p volume's steps exactly: each
/// step's time minus the layer's offset, in step order. Empty for a frozen layer.
std::vector<double> stepSceneTimes(const VolumeLayer& layer, const Volume& volume);

/// Every scene time at which a visible, not frozen layer of @p data with several steps reaches one
/// of them: sorted, without repeats (what playing the time line visits).
std::vector<double> sceneStepTimes(const SceneData& data);

}  // namespace bauvox
