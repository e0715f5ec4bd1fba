#pragma once
// Timing helpers shared by the benchmark programs in bench/ (not by `bauvox bench`, which times
// GL frames with its own timer queries).

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace bauvox::bench {

/// Wall-clock seconds that @p f takes.
inline double seconds(const std::function<void()>& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Milliseconds from @p start until now (steady clock).
inline double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// The median of @p v (the mean of the middle two for an even count); 0 for none, so a table
/// row of a case that ran no time reads 0 rather than crashing the bench.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace bauvox::bench
