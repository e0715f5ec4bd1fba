#pragma once

#include <functional>
#include <string_view>

#include "bauvox/core/Error.hpp"

namespace bauvox {

/// Reports progress of a long operation: @p fraction in [0, 1] and a short stage name
/// ("reading", "resampling"). Return false to cancel; the operation then throws Cancelled.
using ProgressCallback = std::function<bool(double fraction, std::string_view stage)>;

/// Thrown when a ProgressCallback asked to stop. Nothing half-done is left behind.
class Cancelled : public Error {
public:
    Cancelled() : Error("cancelled") {}
};

/// Calls @p progress if set; throws Cancelled if it returns false.
inline void reportProgress(const ProgressCallback& progress, double fraction, std::string_view stage) {
    if (progress && !progress(fraction, stage)) throw Cancelled();
}

}  // namespace bauvox
