#include "TerminalProgress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace bauvox::app {

ProgressCallback terminalProgress() {
    if (!::isatty(STDERR_FILENO)) return {};
    struct State {
        std::string stage;
        int percent = -1;
    };
    auto state = std::make_shared<State>();
    return [state](double fraction, std::string_view stage) {
        const int percent = static_cast<int>(std::floor(100.0 * std::clamp(fraction, 0.0, 1.0)));
        if (stage != state->stage) {
            if (!state->stage.empty() && state->percent < 100) std::fputc('\n', stderr);
            state->stage = stage;
            state->percent = -1;
        }
        if (percent == state->percent) return true;
        state->percent = percent;
        constexpr int width = 30;
        const int filled = percent * width / 100;
        std::fprintf(stderr, "\r  %-12s [%s%s] %3d %%", state->stage.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), percent);
        if (percent == 100) std::fputc('\n', stderr);
        std::fflush(stderr);
        return true;
    };
}

}  // namespace bauvox::app
