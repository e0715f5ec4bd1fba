#include "bauvox/core/Histogram.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox {

std::uint64_t Histogram::peak() const noexcept {
    return counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
}

Histogram computeHistogram(const Volume& volume, std::size_t step, double min, double max, std::size_t bins) {
    if (bins == 0) throw Error("histogram needs at least one bin");
    if (!std::isfinite(min) || !std::isfinite(max) || !(min < max)) {
        throw Error("histogram range [" + std::to_string(min) + ", " + std::to_string(max) + "] is empty or not finite");
    }
    if (step >= volume.timeStepCount()) {
        throw Error("histogram of time step " + std::to_string(step) + " of a volume with " +
                    std::to_string(volume.timeStepCount()) + " steps");
    }
    Histogram h;
    h.min = min;
    h.max = max;
    h.counts.assign(bins, 0);
    const double scale = static_cast<double>(bins) / (max - min);
    const auto last = static_cast<std::int64_t>(bins) - 1;
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        for (const T raw : volume.values<T>(step)) {
            const double v = static_cast<double>(raw);
            if (v != v) {
                ++h.noData;
            } else if (v < min) {
                ++h.below;
            } else if (v > max) {
                ++h.above;
            } else {
                const auto b = std::min(static_cast<std::int64_t>((v - min) * scale), last);
                ++h.counts[static_cast<std::size_t>(b)];
            }
        }
    });
    return h;
}

}  // namespace bauvox
