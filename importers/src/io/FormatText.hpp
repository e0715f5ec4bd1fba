#pragma once

#include <cstdio>
#include <string>

namespace bauvox::importers {

/// printf-style text for messages and reports (at most 511 bytes; longer text is cut).
inline std::string formatText(const char* pattern, auto... values) {
    char text[512];
    std::snprintf(text, sizeof text, pattern, values...);
    return text;
}

}  // namespace bauvox::importers
