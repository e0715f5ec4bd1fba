#include "viewer/widgets/LegendTicks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bauvox::app {

std::vector<double> niceTicks(double min, double max, int maxCount) {
    std::vector<double> ticks;
    if (!std::isfinite(min) || !std::isfinite(max) || !(min < max) || maxCount < 2) return ticks;
    // The smallest step of 1, 2 or 5 times a power of ten that gives at most maxCount ticks.
    int exponent = static_cast<int>(std::floor(std::log10((max - min) / maxCount))) - 1;
    for (;; ++exponent) {
        for (int multiplier : {1, 2, 5}) {
            // Tick k is k * multiplier * 10^exponent; dividing by 10^-exponent (an exact integer power)
            // gives the double nearest to the decimal number, so 0.6 is 0.6 and not 0.6000000000000001.
            const double power = std::pow(10.0, std::abs(exponent));
            const auto value = [&](long long k) {
                const double n = static_cast<double>(k * multiplier);
                return exponent >= 0 ? n * power : n / power;
            };
            const double step = value(1);
            const auto first = static_cast<long long>(std::ceil(min / step - 1e-9));
            const auto last = static_cast<long long>(std::floor(max / step + 1e-9));
            if (last - first + 1 > maxCount) continue;
            for (long long k = first; k <= last; ++k) ticks.push_back(value(k));
            return ticks;
        }
    }
}

std::string formatTick(double value, double step) {
    char text[64];
    const double magnitude = std::max(std::abs(value), std::abs(step));
    if (magnitude != 0.0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
        std::snprintf(text, sizeof text, "%.3g", value);
    } else {
        const int decimals = step > 0.0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 8) : 0;
        std::snprintf(text, sizeof text, "%.*f", decimals, value);
    }
    return text;
}

}  // namespace bauvox::app
