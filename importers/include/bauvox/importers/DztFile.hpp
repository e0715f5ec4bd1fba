#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/importers/GprProfile.hpp"

namespace bauvox::importers {

/// The fields of a GSSI DZT header that bauvox uses (offsets as in GSSI's SIR-3000 manual and
/// readgssi; little-endian, 1024 bytes per channel).
struct DztHeader {
    std::uint16_t tag = 0x00FF;
    /// rh_data as stored, and the byte offset of the first trace derived from it.
    std::uint16_t dataField = 1024;
    std::uint64_t dataOffset = 1024;
    std::uint32_t samplesPerTrace = 0;
    /// 8 and 16: unsigned with the zero at 2^(bits-1); 32: signed.
    std::uint32_t bitsPerSample = 16;
    /// rh_zero as stored (informative; the offset follows from the bit depth).
    std::int32_t zeroField = 0;
    double scansPerSecond = 0.0;
    double scansPerMetre = 0.0;
    double metresPerMark = 0.0;
    /// Time-zero position setting, ns.
    double positionNs = 0.0;
    /// Time window of a trace, ns.
    double rangeNs = 0.0;
    std::uint32_t channels = 1;
    double relativePermittivity = 0.0;
    double topMetres = 0.0;
    double depthMetres = 0.0;
    /// Antenna name of each channel ("400MHz").
    std::vector<std::string> antennas;
    /// Creation date "YYYY-MM-DD hh:mm:ss" (decoded from the packed DOS date), empty when invalid.
    std::string created;
    /// Traces per channel, from the data size.
    std::uint64_t traceCount = 0;
};

/// A DZT file: its header and one profile per channel.
struct DztFile {
    DztHeader header;
    std::vector<GprProfile> channels;
};

/// Reads only the header (and derives the trace count from the file size).
/// @throws FileError (shorter than a header, bit depth other than 8/16/32, absurd sample or
///         channel counts, a non-positive time range, a data size that is not whole traces).
DztHeader readDztHeader(const std::filesystem::path& file);

/// The traces carrying a user mark (0-based, first channel): GSSI units write a trace counter in
/// a trace's first word and a mark code in its second, zero on unmarked traces (as in the shared
/// FILE____032.DZT: 11 of 1040 traces marked). Reads two words per trace.
/// @throws FileError when the file cannot be read.
std::vector<std::uint64_t> readDztMarks(const std::filesystem::path& file, const DztHeader& header);

/// Reads header and traces. Channels are interleaved trace by trace; 8- and 16-bit samples are
/// made signed by subtracting 2^(bits-1); the first two samples of every trace, where GSSI units
/// store a trace marker, are replaced by the third.
/// @throws FileError as readDztHeader; LimitError past the memory cap.
DztFile readDzt(const std::filesystem::path& file, const ProgressCallback& progress = {});

/// Writes a 16-bit DZT file with @p header's fields (samplesPerTrace, rangeNs, scans per metre,
/// permittivity, antennas, ...) and @p channels (equal sizes; amplitudes are rounded and clamped
/// to -32768..32767 before the 0x8000 offset is added); each trace's first two words are its
/// header, as GSSI units write them (a trace counter, then 0: no mark), so the first two
/// amplitudes are not stored. Written atomically.
/// @throws FileError; Error if the channels disagree with each other.
void writeDzt(const std::filesystem::path& file, const DztHeader& header, std::span<const GprProfile> channels);

}  // namespace bauvox::importers
