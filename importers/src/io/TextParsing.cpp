#include "io/TextParsing.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers::io {

namespace {

bool isSpace(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

/// std::from_chars for double, accepting a leading '+' and the spellings of NaN and infinity that
/// VTK and NRRD writers use ("nan", "NaN", "inf", "-Infinity").
bool toDouble(std::string_view token, double& value) noexcept {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec == std::errc::result_out_of_range) {
        // Denormals and overflow: from_chars leaves value unset; strtod-like clamping is what the
        // writers meant (a value too small is 0, too large is infinite).
        return false;
    }
    return ec == std::errc{} && ptr == token.data() + token.size();
}

template <class T> bool toInteger(std::string_view token, T& value) noexcept {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc{} && ptr == token.data() + token.size();
}

}  // namespace

std::string_view trim(std::string_view text) noexcept {
    while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
    while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
    return text;
}

std::vector<std::string_view> splitWords(std::string_view text) {
    std::vector<std::string_view> words;
    TokenReader reader(text);
    for (std::string_view w = reader.next(); !w.empty(); w = reader.next()) words.push_back(w);
    return words;
}

double parseDouble(const std::filesystem::path& file, std::string_view field, std::string_view token) {
    double v = 0;
    if (!toDouble(trim(token), v)) throw FileError(file, std::string(field) + ": " + quoteForMessage(token) + " is not a number");
    return v;
}

double parseFinite(const std::filesystem::path& file, std::string_view field, std::string_view token) {
    const double v = parseDouble(file, field, token);
    if (!std::isfinite(v)) throw FileError(file, std::string(field) + ": " + quoteForMessage(token) + " is not a finite number");
    return v;
}

std::int64_t parseInteger(const std::filesystem::path& file, std::string_view field, std::string_view token) {
    std::int64_t v = 0;
    if (!toInteger(trim(token), v)) throw FileError(file, std::string(field) + ": " + quoteForMessage(token) + " is not an integer");
    return v;
}

std::uint64_t parseCount(const std::filesystem::path& file, std::string_view field, std::string_view token) {
    const std::string_view t = trim(token);
    if (!t.empty() && t[0] == '-') {
        throw FileError(file, std::string(field) + ": " + quoteForMessage(token) + " is negative");
    }
    std::uint64_t v = 0;
    if (!toInteger(t, v)) throw FileError(file, std::string(field) + ": " + quoteForMessage(token) + " is not a non-negative integer");
    return v;
}

std::vector<double> parseFiniteList(const std::filesystem::path& file, std::string_view field, std::string_view text,
                                    std::size_t count) {
    const auto words = splitWords(text);
    if (words.size() != count) {
        throw FileError(file, std::string(field) + ": expected " + std::to_string(count) + " numbers, got " +
                                  std::to_string(words.size()));
    }
    std::vector<double> out;
    out.reserve(count);
    for (const auto w : words) out.push_back(parseFinite(file, field, w));
    return out;
}

std::vector<std::uint64_t> parseCountList(const std::filesystem::path& file, std::string_view field,
                                          std::string_view text, std::size_t count) {
    const auto words = splitWords(text);
    if (words.size() != count) {
        throw FileError(file, std::string(field) + ": expected " + std::to_string(count) + " values, got " +
                                  std::to_string(words.size()));
    }
    std::vector<std::uint64_t> out;
    out.reserve(count);
    for (const auto w : words) out.push_back(parseCount(file, field, w));
    return out;
}

std::string_view TokenReader::next() noexcept {
    while (pos_ < text_.size() && isSpace(text_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
}

std::string_view TokenReader::restOfLine() noexcept {
    const std::size_t start = std::min(pos_, text_.size());
    std::size_t end = text_.find('\n', start);
    if (end == std::string_view::npos) end = text_.size();
    pos_ = end < text_.size() ? end + 1 : end;
    std::string_view line = text_.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
}

bool TokenReader::atEnd() noexcept {
    while (pos_ < text_.size() && isSpace(text_[pos_])) ++pos_;
    return pos_ >= text_.size();
}

double nextAsciiNumber(const std::filesystem::path& file, std::string_view what, TokenReader& tokens, std::uint64_t index,
                       std::uint64_t count) {
    const std::string_view token = tokens.next();
    if (token.empty()) {
        throw FileError(file, std::string(what) + ": the data ends after " + std::to_string(index) + " of " +
                                  std::to_string(count) + " values");
    }
    double v = 0;
    if (!toDouble(token, v)) {
        throw FileError(file, std::string(what) + ": value " + std::to_string(index) + " " + quoteForMessage(token) + " is not a number");
    }
    return v;
}

void parseAsciiSamples(const std::filesystem::path& file, std::string_view what, TokenReader& tokens, ScalarType type,
                       std::span<std::byte> destination, std::uint64_t count) {
    visitScalarType(type, [&]<class T>(T) {
        auto* out = reinterpret_cast<T*>(destination.data());
        for (std::uint64_t i = 0; i < count; ++i) {
            const std::string_view token = tokens.next();
            if (token.empty()) {
                throw FileError(file, std::string(what) + ": the data ends after " + std::to_string(i) + " of " +
                                          std::to_string(count) + " values");
            }
            if constexpr (std::is_floating_point_v<T>) {
                double v = 0;
                if (!toDouble(token, v)) {
                    throw FileError(file, std::string(what) + ": value " + std::to_string(i) + " " + quoteForMessage(token) +
                                              " is not a number");
                }
                out[i] = static_cast<T>(v);
            } else {
                std::int64_t v = 0;
                if (!toInteger(token, v)) {
                    // Integral values written as floating point ("3.0", "1e2") are accepted.
                    double d = 0;
                    if (!toDouble(token, d) || std::floor(d) != d || std::abs(d) > 9.0e18) {
                        throw FileError(file, std::string(what) + ": value " + std::to_string(i) + " " +
                                                  quoteForMessage(token) + " is not an integer");
                    }
                    v = static_cast<std::int64_t>(d);
                }
                if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                    v > static_cast<std::int64_t>(std::numeric_limits<T>::max())) {
                    throw FileError(file, std::string(what) + ": value " + std::to_string(i) + " " + quoteForMessage(token) +
                                              " is out of range for " + std::string(scalarTypeName(type)));
                }
                out[i] = static_cast<T>(v);
            }
        }
    });
}

}  // namespace bauvox::importers::io
