#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

#include "bauvox/core/Progress.hpp"

namespace bauvox::app {

/// A progress bar on the terminal for long commands: drawn on one line of @p out (stderr), only
/// once the work has taken more than a second, redrawn at most ten times a second, and cleared when
/// finished. Off when @p out is not a terminal, unless BAUVOX_PROGRESS=always (never: off always).
class ProgressBar {
public:
    /// Seconds since some fixed point (injected so that tests control time).
    using Clock = std::function<double()>;

    /// @p enabled: whether to draw at all (see interactive()).
    ProgressBar(std::FILE* out, bool enabled, Clock clock = steadySeconds);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    /// A callback that maps an operation's [0, 1] onto [@p from, @p to] of the bar. Never cancels.
    ProgressCallback callback(double from = 0.0, double to = 1.0);
    /// Clears the bar's line if it was drawn.
    void finish();
    /// Whether a bar was drawn at least once.
    bool drawn() const noexcept { return drawn_; }

    /// True if @p out is a terminal, or BAUVOX_PROGRESS says so.
    static bool interactive(std::FILE* out);
    static double steadySeconds();

private:
    void update(double fraction, std::string_view stage);

    std::FILE* out_;
    bool enabled_;
    Clock clock_;
    double start_;
    double lastDraw_ = -1.0;
    bool drawn_ = false;
    std::size_t lastWidth_ = 0;
};

}  // namespace bauvox::app
