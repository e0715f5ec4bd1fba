#pragma once

#include <string>
#include <vector>

namespace bauvox::app {

/// Tick values for a legend or axis over [min, max]: "nice" numbers (1, 2 or 5 times a power of ten
/// apart), as many as fit within @p maxCount (>= 2), all inside the range. Empty when the range is
/// empty or not finite.
std::vector<double> niceTicks(double min, double max, int maxCount);

/// A tick label with no more digits than the tick spacing @p step needs ("0.2", "1200", "1e-06").
std::string formatTick(double value, double step);

}  // namespace bauvox::app
