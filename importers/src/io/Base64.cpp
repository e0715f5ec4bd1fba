#include "io/Base64.hpp"

#include <array>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::io {

namespace {

constexpr std::array<signed char, 256> makeTable() {
    std::array<signed char, 256> t{};
    for (auto& v : t) v = -1;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = static_cast<signed char>(i);
    return t;
}
constexpr auto kTable = makeTable();

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace

Base64Reader::Base64Reader(const std::filesystem::path& file, std::string_view what, std::string_view text)
    : file_(file), what_(what), text_(text) {}

bool Base64Reader::decodeGroup() {
    int values[4];
    int have = 0;
    int padding = 0;
    while (have < 4) {
        while (pos_ < text_.size() && isSpace(text_[pos_])) ++pos_;
        if (pos_ >= text_.size()) {
            if (have == 0) return false;
            throw FileError(file_, what_ + ": base64 data ends in the middle of a group");
        }
        const char c = text_[pos_++];
        if (c == '=') {
            if (have < 2) throw FileError(file_, what_ + ": misplaced '=' in base64 data");
            ++padding;
            values[have++] = 0;
            continue;
        }
        if (padding > 0) throw FileError(file_, what_ + ": base64 data continues after '=' within a group");
        const int v = kTable[static_cast<unsigned char>(c)];
        if (v < 0) {
            throw FileError(file_, what_ + ": character '" + std::string(1, (c >= 0x20 && c < 0x7f) ? c : '?') +
                                       "' at offset " + std::to_string(pos_ - 1) + " is not base64");
        }
        values[have++] = v;
    }
    const unsigned triple = (static_cast<unsigned>(values[0]) << 18) | (static_cast<unsigned>(values[1]) << 12) |
                            (static_cast<unsigned>(values[2]) << 6) | static_cast<unsigned>(values[3]);
    group_[0] = static_cast<std::byte>((triple >> 16) & 0xff);
    group_[1] = static_cast<std::byte>((triple >> 8) & 0xff);
    group_[2] = static_cast<std::byte>(triple & 0xff);
    groupSize_ = static_cast<std::size_t>(3 - padding);
    groupUsed_ = 0;
    return true;
}

void Base64Reader::read(std::span<std::byte> out) {
    std::size_t written = 0;
    while (written < out.size()) {
        if (groupUsed_ == groupSize_) {
            if (!decodeGroup()) {
                throw FileError(file_, what_ + ": base64 data ends after " + std::to_string(written) + " of " +
                                           std::to_string(out.size()) + " bytes");
            }
            continue;
        }
        out[written++] = group_[groupUsed_++];
    }
}

}  // namespace bauvox::importers::io
