#include "bauvox/core/DelimitedText.hpp"

#include <cctype>
#include <charconv>
#include <cmath>

namespace bauvox::delimited {

namespace {
bool isBlank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) noexcept {
    while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
    while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
    return s;
}
}  // namespace

char detectDelimiter(std::string_view line) noexcept {
    for (char d : {',', ';', '\t'}) {
        if (line.find(d) != std::string_view::npos) return d;
    }
    return kWhitespace;
}

std::vector<std::string> splitFields(std::string_view line, char delimiter) {
    std::vector<std::string> fields;
    line = trim(line);
    if (line.empty()) return fields;
    std::string current;
    bool quoted = false;
    bool wasQuoted = false;
    const auto finish = [&] {
        fields.push_back(wasQuoted ? current : std::string(trim(current)));
        current.clear();
        wasQuoted = false;
    };
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                current += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                current += c;
            }
        } else if (c == '"' && trim(current).empty()) {
            quoted = true;
            wasQuoted = true;
            current.clear();
        } else if (delimiter == kWhitespace ? (c == ' ' || c == '\t') : c == delimiter) {
            if (delimiter == kWhitespace) {
                while (i + 1 < line.size() && (line[i + 1] == ' ' || line[i + 1] == '\t')) ++i;
            }
            finish();
        } else if (!(wasQuoted && isBlank(c))) {
            current += c;
        }
    }
    finish();
    return fields;
}

std::optional<double> parseNumber(std::string_view text) noexcept {
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    if (text.empty()) return std::nullopt;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

std::string_view trimLine(std::string_view line) noexcept { return trim(line); }

bool isCommentOrBlank(std::string_view line) noexcept {
    if (line.empty()) return true;
    if (line.front() == '#' || line.front() == '%' || line.front() == ';') return true;
    // CloudCompare writes its header as "//X,Y,Z,..."; "//" followed by a letter is that header.
    if (line.size() >= 2 && line[0] == '/' && line[1] == '/') {
        return !(line.size() > 2 && std::isalpha(static_cast<unsigned char>(line[2])));
    }
    return false;
}

std::string lowerCase(std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

}  // namespace bauvox::delimited
