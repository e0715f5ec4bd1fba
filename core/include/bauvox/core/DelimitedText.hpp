#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bauvox {

/// Splitting and number parsing for delimited text tables (CSV, XYZ, TXT), shared by the
/// control-point and point-cloud readers so both accept the same dialects.
namespace delimited {

/// Sentinel delimiter meaning "runs of spaces and tabs".
inline constexpr char kWhitespace = ' ';

/// The delimiter of @p line: ',' if it has one, else ';', else '\t', else kWhitespace.
char detectDelimiter(std::string_view line) noexcept;

/// Splits @p line at @p delimiter (kWhitespace: at runs of blanks, ignoring leading and trailing
/// ones). Fields are trimmed of surrounding blanks; a field in double quotes may contain the
/// delimiter, and "" inside it stands for one quote.
std::vector<std::string> splitFields(std::string_view line, char delimiter);

/// The whole of @p text as a finite double (leading '+' allowed, no other characters);
/// nullopt otherwise ("1.2.3", "", "nan", "1e999").
std::optional<double> parseNumber(std::string_view text) noexcept;

/// @p line without a trailing '\r' (files written on Windows) and surrounding blanks.
std::string_view trimLine(std::string_view line) noexcept;

/// True for an empty line or a comment ("#", "//" not followed by a column name, "%", ";").
bool isCommentOrBlank(std::string_view trimmedLine) noexcept;

/// @p text in lower case (ASCII).
std::string lowerCase(std::string_view text);

}  // namespace delimited

}  // namespace bauvox
