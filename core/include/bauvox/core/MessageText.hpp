#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "bauvox/core/Box3.hpp"

namespace bauvox {

/// How much of a piece of file content a message shows by default (characters, not bytes).
inline constexpr std::size_t kMessageTextLimit = 80;

/// File content (a grid, field, dataset or attribute name, a header key or value, a token) made
/// safe to put into a message: printable ASCII and well-formed UTF-8 stay as they are; control
/// bytes, DEL, C1 controls, bidirectional-override characters and every byte of invalid UTF-8
/// become `\xNN`; a backslash becomes `\\`, so the escape is unambiguous. Longer than
/// @p maxCharacters characters, it is cut there and ends in "... (N bytes)". The result is valid
/// UTF-8 and carries no terminal control sequence.
std::string escapeForMessage(std::string_view raw, std::size_t maxCharacters = kMessageTextLimit);

/// escapeForMessage in double quotes, a `"` inside escaped as `\"`: how names from files appear
/// in messages (`grid "temp\x1b[2J"`).
std::string quoteForMessage(std::string_view raw, std::size_t maxCharacters = kMessageTextLimit);

/// A box as messages show it: "(x, y, z) to (x, y, z)", six significant digits; "empty".
std::string boxForMessage(const Box3& box);

}  // namespace bauvox
