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

/// The same for writers that need a path rather than a stream (libraries that open the file
/// themselves: OpenVDB, HDF5): @p write creates `FILE.part`, which then replaces @p file.
/// @throws FileError naming @p file (rename failed); whatever @p write throws, after removing the
///         partial file.
void writePathAtomically(const std::filesystem::path& file, const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace bauvox
