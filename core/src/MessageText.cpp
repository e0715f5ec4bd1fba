#include "bauvox/core/MessageText.hpp"

#include <cstdio>

namespace bauvox {

namespace {

/// Length of the well-formed UTF-8 sequence starting @p text (1..4), or 0 when it is not one
/// (overlong forms, surrogates and code points past U+10FFFF are not well formed).
std::size_t utf8SequenceLength(std::string_view text, char32_t& codePoint) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    const unsigned char b0 = byte(0);
    std::size_t n = 0;
    char32_t min = 0;
    if (b0 < 0x80) {
        codePoint = b0;
        return 1;
    }
    if ((b0 & 0xE0) == 0xC0) n = 2, min = 0x80, codePoint = b0 & 0x1F;
    else if ((b0 & 0xF0) == 0xE0) n = 3, min = 0x800, codePoint = b0 & 0x0F;
    else if ((b0 & 0xF8) == 0xF0) n = 4, min = 0x10000, codePoint = b0 & 0x07;
    else return 0;
    if (text.size() < n) return 0;
    for (std::size_t i = 1; i < n; ++i) {
        if ((byte(i) & 0xC0) != 0x80) return 0;
        codePoint = (codePoint << 6) | (byte(i) & 0x3F);
    }
    if (codePoint < min || codePoint > 0x10FFFF || (codePoint >= 0xD800 && codePoint <= 0xDFFF)) return 0;
    return n;
}

/// Characters that are valid but do not belong in a message: C0/C1 controls, DEL, and the
/// invisible ones that reorder or hide text on a terminal (bidirectional overrides, line and
/// paragraph separators).
bool unprintable(char32_t c) {
    return c < 0x20 || c == 0x7F || (c >= 0x80 && c < 0xA0) || c == 0x2028 || c == 0x2029 || (c >= 0x202A && c <= 0x202E) ||
           (c >= 0x2066 && c <= 0x2069);
}

void appendHex(std::string& out, unsigned char b) {
    static constexpr char kDigits[] = "0123456789ABCDEF";
    out += "\\x";
    out += kDigits[b >> 4];
    out += kDigits[b & 0xF];
}

std::string escape(std::string_view raw, std::size_t maxCharacters, bool escapeQuote) {
    std::string out;
    std::size_t characters = 0, i = 0;
    for (; i < raw.size() && characters < maxCharacters; ++characters) {
        char32_t c = 0;
        const std::size_t n = utf8SequenceLength(raw.substr(i), c);
        if (n == 0 || unprintable(c)) {
            for (std::size_t k = 0; k < (n == 0 ? 1 : n); ++k) appendHex(out, static_cast<unsigned char>(raw[i + k]));
            i += n == 0 ? 1 : n;
            continue;
        }
        if (c == '\\' || (escapeQuote && c == '"')) out += '\\';
        out.append(raw.substr(i, n));
        i += n;
    }
    if (i < raw.size()) out += "... (" + std::to_string(raw.size()) + " bytes)";
    return out;
}

}  // namespace

std::string escapeForMessage(std::string_view raw, std::size_t maxCharacters) { return escape(raw, maxCharacters, false); }

std::string quoteForMessage(std::string_view raw, std::size_t maxCharacters) {
    std::string out(1, '"');
    out += escape(raw, maxCharacters, true);
    out += '"';
    return out;
}

std::string boxForMessage(const Box3& box) {
    if (box.empty()) return "empty";
    char text[160];
    std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g) to (%.6g, %.6g, %.6g)", box.min.x, box.min.y, box.min.z, box.max.x, box.max.y,
                  box.max.z);
    return text;
}

}  // namespace bauvox
