#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/ScalarType.hpp"

namespace bauvox::importers::io {

/// @p text without leading and trailing whitespace.
std::string_view trim(std::string_view text) noexcept;

/// The whitespace-separated words of @p text.
std::vector<std::string_view> splitWords(std::string_view text);

/// Strict number parsing for header fields: the whole token must be the number.
/// Errors are FileError(file, "<field>: \"<token>\" is not a number") and the like.
double parseDouble(const std::filesystem::path& file, std::string_view field, std::string_view token);
/// A finite number.
double parseFinite(const std::filesystem::path& file, std::string_view field, std::string_view token);
std::int64_t parseInteger(const std::filesystem::path& file, std::string_view field, std::string_view token);
/// A non-negative integer (a size, a count, an offset).
std::uint64_t parseCount(const std::filesystem::path& file, std::string_view field, std::string_view token);

/// Exactly @p count finite numbers from the words of @p text.
std::vector<double> parseFiniteList(const std::filesystem::path& file, std::string_view field, std::string_view text,
                                    std::size_t count);
/// Exactly @p count sizes from the words of @p text.
std::vector<std::uint64_t> parseCountList(const std::filesystem::path& file, std::string_view field,
                                          std::string_view text, std::size_t count);

/// Walks whitespace-separated tokens of a text buffer (ASCII data sections).
class TokenReader {
public:
    explicit TokenReader(std::string_view text, std::size_t position = 0) : text_(text), pos_(position) {}
    /// The next token; empty at the end of the text.
    std::string_view next() noexcept;
    /// The rest of the current line (from the current position up to and excluding '\n'), then
    /// moves past the line end.
    std::string_view restOfLine() noexcept;
    std::size_t position() const noexcept { return pos_; }
    void seek(std::size_t position) noexcept { pos_ = position; }
    bool atEnd() noexcept;

private:
    std::string_view text_;
    std::size_t pos_;
};

/// The next token of @p tokens as a number (value @p index of @p count, for the error message).
/// @throws FileError if the data ends or the token is not a number.
double nextAsciiNumber(const std::filesystem::path& file, std::string_view what, TokenReader& tokens, std::uint64_t index,
                       std::uint64_t count);

/// Parses @p count whitespace-separated numbers from @p tokens into @p destination, a buffer of
/// @p count values of @p type. Integer types take integral numbers in their range; floating types
/// take any number (nan and inf included). @p what names the data in errors ("point data \"p1\"").
/// @throws FileError for garbage, out-of-range values or too few numbers.
void parseAsciiSamples(const std::filesystem::path& file, std::string_view what, TokenReader& tokens, ScalarType type,
                       std::span<std::byte> destination, std::uint64_t count);

}  // namespace bauvox::importers::io
