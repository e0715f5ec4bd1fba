#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace bauvox {

/// Writes a file atomically: @p write fills a stream on `FILE.part` beside it, which is renamed
/// over @p file only when everything was written, so a failed or interrupted write never leaves a
/// half-written file under the real name.
/// @throws FileError naming @p file (cannot open, write failed, rename failed); whatever @p write
///         throws, after removing the partial file.
void writeFileAtomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write);

}  // namespace bauvox
