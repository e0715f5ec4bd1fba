#include "viewer/widgets/LegendTicks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bauvox::app {

std::vector<double> niceTicks(double min, double max, int maxCount) {
    std::vector<double> ticks;
    if (!std::isfinite(min) || !std::isfinite(max) || !(min < max) || maxCount < 2) return ticks;
    const double rough = (max - min) / (maxCount - 1);
    const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
    double step = magnitude * 10.0;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (magnitude * m >= rough) {
            step = magnitude * m;
            break;
        }
    }
    const double first = std::ceil(min / step - 1e-9) * step;
    for (int i = 0;; ++i) {
        double v = first + i * step;
        if (v > max + step * 1e-9) break;
        if (std::abs(v) < step * 1e-9) v = 0.0;  // no "-0" or "1e-17" at zero
        ticks.push_back(v);
    }
    return ticks;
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
