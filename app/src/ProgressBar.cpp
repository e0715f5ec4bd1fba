#include "ProgressBar.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace bauvox::app {

namespace {
constexpr double kDelaySeconds = 1.0;
constexpr double kRedrawSeconds = 0.1;
constexpr int kBarWidth = 30;
}  // namespace

ProgressBar::ProgressBar(std::FILE* out, bool enabled, Clock clock)
    : out_(out), enabled_(enabled), clock_(std::move(clock)), start_(clock_()) {}

ProgressBar::~ProgressBar() { finish(); }

double ProgressBar::steadySeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool ProgressBar::interactive(std::FILE* out) {
    if (const char* env = std::getenv("BAUVOX_PROGRESS")) {
        if (std::strcmp(env, "always") == 0) return true;
        if (std::strcmp(env, "never") == 0) return false;
    }
    return ::isatty(::fileno(out)) == 1;
}

ProgressCallback ProgressBar::callback(double from, double to) {
    return [this, from, to](double fraction, std::string_view stage) {
        update(from + (to - from) * std::clamp(fraction, 0.0, 1.0), stage);
        return true;
    };
}

void ProgressBar::update(double fraction, std::string_view stage) {
    if (!enabled_) return;
    const double now = clock_();
    if (now - start_ < kDelaySeconds) return;
    if (drawn_ && now - lastDraw_ < kRedrawSeconds && fraction < 1.0) return;
    lastDraw_ = now;
    const int filled = static_cast<int>(fraction * kBarWidth + 0.5);
    std::string line = "\r[";
    line.append(static_cast<std::size_t>(filled), '=');
    line.append(static_cast<std::size_t>(kBarWidth - filled), ' ');
    char percent[16];
    std::snprintf(percent, sizeof percent, "] %3d%% ", static_cast<int>(fraction * 100.0 + 0.5));
    line += percent;
    line += stage;
    // Pad over the rest of a longer previous line.
    const std::size_t width = line.size();
    if (width < lastWidth_) line.append(lastWidth_ - width, ' ');
    lastWidth_ = width;
    std::fputs(line.c_str(), out_);
    std::fflush(out_);
    drawn_ = true;
}

void ProgressBar::finish() {
    if (!drawn_ || lastWidth_ == 0) return;
    std::string clear = "\r";
    clear.append(lastWidth_, ' ');
    clear += "\r";
    std::fputs(clear.c_str(), out_);
    std::fflush(out_);
    lastWidth_ = 0;
}

}  // namespace bauvox::app
