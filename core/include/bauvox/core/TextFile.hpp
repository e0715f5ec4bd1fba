#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace bauvox {

/// The most a small text file (scene, colour table, survey, track, control points) may hold:
/// each is a few KiB, so anything near this is not one, and it is never read into memory.
inline constexpr std::uintmax_t kMaxSmallTextFileBytes = std::uintmax_t{64} << 20;

/// The whole of a small text file; @p what names the kind in messages ("scene file").
/// @throws FileError naming @p file: no such file, not a regular file (a folder, a FIFO that would
///         block), larger than @p maxBytes, cannot open, read error.
std::string readSmallTextFile(const std::filesystem::path& file, std::string_view what,
                              std::uintmax_t maxBytes = kMaxSmallTextFileBytes);

}  // namespace bauvox
