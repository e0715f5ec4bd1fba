#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "io/SampleType.hpp"

namespace bauvox::importers::io {

/// How the samples of a data file are stored.
enum class Encoding : std::uint8_t {
    Raw,    ///< bytes as in memory, in the given byte order
    Zlib,   ///< one zlib or gzip stream (detected from its header) of the raw bytes
    Ascii,  ///< whitespace-separated numbers
};

/// One file (or the data part of one) holding an equal share of a volume's samples.
struct DataPiece {
    std::filesystem::path file;
    /// Bytes to skip after the line skip; -1: the data is the last bytes of the file (raw only).
    std::int64_t byteSkip = 0;
    /// Lines to skip first.
    std::uint64_t lineSkip = 0;
};

/// Reads @p count samples of @p type, split evenly over @p pieces in order, into @p destination
/// (count values of volumeTypeFor(type)). @p header is the file that named the pieces, for errors
/// that concern the header itself. Progress runs from @p from to @p to.
/// @throws FileError naming the piece at fault ("quarter.7: truncated: ...").
void readDataPieces(const std::filesystem::path& header, std::span<const DataPiece> pieces, Encoding encoding,
                    SampleType type, Endian order, std::span<std::byte> destination, std::uint64_t count,
                    const ProgressCallback& progress, double from, double to);

/// The file names of a numbered series: @p pattern holds one printf-style integer conversion
/// (`%d`, `%03d`, `%i`, `%u`), filled with min, min + step, ... up to max inclusive. The series
/// must have exactly @p expectedCount names. @throws FileError (naming @p header and @p field).
std::vector<std::string> expandNumberedFiles(const std::filesystem::path& header, std::string_view field,
                                             std::string_view pattern, std::int64_t min, std::int64_t max,
                                             std::int64_t step, std::uint64_t expectedCount);

}  // namespace bauvox::importers::io
