// GSSI DZT: a 1024-byte header per channel (little-endian), then traces of samplesPerTrace
// words per channel, the channels interleaved trace by trace.

#include "bauvox/importers/DztFile.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "../ByteCursor.hpp"
#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using detail::ByteCursor;

namespace {

constexpr std::size_t kHeaderBlock = 1024;
constexpr std::uint32_t kMaxChannels = 4;
constexpr std::uint32_t kMaxSamples = 1u << 15;
constexpr std::size_t kAntennaOffset = 98, kAntennaLength = 14;

/// DOS-style packed date: seconds/2 (5 bits), minutes (6), hours (5), day (5), month (4), year-1980 (7).
std::string decodeDate(std::uint32_t bits) {
    const unsigned sec = (bits & 0x1Fu) * 2, min = (bits >> 5) & 0x3Fu, hour = (bits >> 11) & 0x1Fu;
    const unsigned day = (bits >> 16) & 0x1Fu, month = (bits >> 21) & 0x0Fu, year = ((bits >> 25) & 0x7Fu) + 1980;
    if (month < 1 || month > 12 || day < 1 || hour > 23 || min > 59 || sec > 59) return {};
    char text[32];
    std::snprintf(text, sizeof text, "%04u-%02u-%02u %02u:%02u:%02u", year, month, day, hour, min, sec);
    return text;
}

std::uint32_t encodeDate(const std::string& text) {
    unsigned y = 1980, mo = 1, d = 1, h = 0, mi = 0, s = 0;
    if (std::sscanf(text.c_str(), "%u-%u-%u %u:%u:%u", &y, &mo, &d, &h, &mi, &s) < 3) return 0;
    return (s / 2) | (mi << 5) | (h << 11) | (d << 16) | (mo << 21) | ((y - 1980) << 25);
}

/// Frequency in MHz from an antenna name ("400MHz", "2GHz", "1.6 GHz"); 0 when it names none.
double frequencyFromName(const std::string& name) {
    double value = 0.0;
    char unit[8] = {};
    for (std::size_t i = 0; i < name.size(); ++i) {
        if (std::sscanf(name.c_str() + i, "%lf %7[A-Za-z]", &value, unit) == 2) {
            std::string u(unit);
            std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            if (u.rfind("mhz", 0) == 0 && value > 0) return value;
            if (u.rfind("ghz", 0) == 0 && value > 0) return value * 1000.0;
        }
    }
    return 0.0;
}

DztHeader parseHeader(const fs::path& file, std::span<const char> bytes, std::uint64_t fileSize) {
    if (fileSize < kHeaderBlock) {
        throw FileError(file, "truncated: " + std::to_string(fileSize) + " bytes, shorter than a DZT header (1024)");
    }
    ByteCursor c(bytes, file);
    DztHeader h;
    h.tag = c.read<std::uint16_t>("rh_tag");
    h.dataField = c.read<std::uint16_t>("rh_data");
    h.samplesPerTrace = c.read<std::uint16_t>("rh_nsamp");
    h.bitsPerSample = c.read<std::uint16_t>("rh_bits");
    h.zeroField = c.read<std::int16_t>("rh_zero");
    h.scansPerSecond = c.read<float>("rhf_sps");
    h.scansPerMetre = c.read<float>("rhf_spm");
    h.metresPerMark = c.read<float>("rhf_mpm");
    h.positionNs = c.read<float>("rhf_position");
    h.rangeNs = c.read<float>("rhf_range");
    c.seek(32, "rhb_cdt");
    h.created = decodeDate(c.read<std::uint32_t>("rhb_cdt"));
    c.seek(52, "rh_nchan");
    h.channels = c.read<std::uint16_t>("rh_nchan");
    h.relativePermittivity = c.read<float>("rhf_epsr");
    h.topMetres = c.read<float>("rhf_top");
    h.depthMetres = c.read<float>("rhf_depth");

    if (h.bitsPerSample != 8 && h.bitsPerSample != 16 && h.bitsPerSample != 32) {
        throw FileError(file, "rh_bits = " + std::to_string(h.bitsPerSample) + ": only 8, 16 and 32 bits per sample exist");
    }
    if (h.samplesPerTrace < 3 || h.samplesPerTrace > kMaxSamples) {
        throw FileError(file, "rh_nsamp = " + std::to_string(h.samplesPerTrace) + " samples per trace is out of range (3.." +
                                  std::to_string(kMaxSamples) + ")");
    }
    if (h.channels < 1 || h.channels > kMaxChannels) {
        throw FileError(file, "rh_nchan = " + std::to_string(h.channels) + " channels is out of range (1.." + std::to_string(kMaxChannels) + ")");
    }
    if (!(h.rangeNs > 0.0) || !std::isfinite(h.rangeNs) || h.rangeNs > 1e6) {
        throw FileError(file, "rhf_range = " + std::to_string(h.rangeNs) + " ns is not a valid time window");
    }
    if (!std::isfinite(h.scansPerMetre) || h.scansPerMetre < 0) h.scansPerMetre = 0.0;
    if (!std::isfinite(h.positionNs)) h.positionNs = 0.0;
    if (!std::isfinite(h.relativePermittivity) || h.relativePermittivity < 1.0) h.relativePermittivity = 0.0;
    // readgssi: a small rh_data counts 1024-byte blocks; a large one means one header per channel.
    h.dataOffset = h.dataField < kHeaderBlock ? kHeaderBlock * std::max<std::uint64_t>(h.dataField, 1)
                                              : kHeaderBlock * static_cast<std::uint64_t>(h.channels);
    for (std::uint32_t ch = 0; ch < h.channels; ++ch) {
        const std::uint64_t at = kAntennaOffset + kHeaderBlock * ch;
        if (at + kAntennaLength > bytes.size()) {
            h.antennas.emplace_back();
            continue;
        }
        const char* p = bytes.data() + at;
        h.antennas.emplace_back(p, strnlen(p, kAntennaLength));
    }
    if (h.dataOffset > fileSize) {
        throw FileError(file, "truncated: the data should start at byte " + std::to_string(h.dataOffset) + " but the file has " +
                                  std::to_string(fileSize) + " bytes");
    }
    const std::uint64_t traceBytes = static_cast<std::uint64_t>(h.samplesPerTrace) * (h.bitsPerSample / 8) * h.channels;
    const std::uint64_t dataBytes = fileSize - h.dataOffset;
    if (dataBytes % traceBytes != 0) {
        throw FileError(file, "truncated: " + std::to_string(dataBytes) + " data bytes are not whole traces of " +
                                  std::to_string(traceBytes) + " bytes (" + std::to_string(h.samplesPerTrace) + " samples x " +
                                  std::to_string(h.bitsPerSample / 8) + " bytes x " + std::to_string(h.channels) + " channels)");
    }
    h.traceCount = dataBytes / traceBytes;
    if (h.traceCount == 0) throw FileError(file, "has a header but no traces");
    return h;
}

}  // namespace

double velocityFromPermittivity(double epsilonR) noexcept { return kSpeedOfLight / std::sqrt(epsilonR); }

DztHeader readDztHeader(const fs::path& file) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) throw FileError(file, fs::exists(file) ? "cannot read: " + ec.message() : "no such file");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, "cannot open");
    std::vector<char> head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kHeaderBlock * kMaxChannels)));
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    return parseHeader(file, head, size);
}

std::vector<std::uint64_t> readDztMarks(const fs::path& file, const DztHeader& header) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, "cannot open");
    const std::uint64_t width = header.bitsPerSample / 8;
    const std::uint64_t traceBytes = static_cast<std::uint64_t>(header.samplesPerTrace) * width * header.channels;
    std::vector<std::uint64_t> marks;
    char word[4] = {};
    for (std::uint64_t t = 0; t < header.traceCount; ++t) {
        in.seekg(static_cast<std::streamoff>(header.dataOffset + t * traceBytes + width));
        if (!in.read(word, static_cast<std::streamsize>(width))) {
            throw FileError(file, "cannot read trace " + std::to_string(t) + " (truncated while reading)");
        }
        if (std::any_of(word, word + width, [](char c) { return c != 0; })) marks.push_back(t);
    }
    return marks;
}

DztFile readDzt(const fs::path& file, const ProgressCallback& progress) {
    const std::vector<char> bytes = detail::readWholeFile(file);
    DztFile out;
    out.header = parseHeader(file, bytes, bytes.size());
    const DztHeader& h = out.header;
    const std::size_t n = h.samplesPerTrace;
    const std::size_t width = h.bitsPerSample / 8;
    checkAllocation(checkedMultiply(checkedMultiply(h.traceCount, n * h.channels, "DZT samples"), sizeof(float), "DZT samples"),
                    "DZT profile of " + std::to_string(h.traceCount) + " traces");
    for (std::uint32_t ch = 0; ch < h.channels; ++ch) {
        GprProfile p;
        p.samplesPerTrace = n;
        p.traceCount = static_cast<std::size_t>(h.traceCount);
        p.sampleIntervalNs = h.rangeNs / static_cast<double>(n);
        p.relativePermittivity = h.relativePermittivity > 0.0 ? h.relativePermittivity : std::numeric_limits<double>::quiet_NaN();
        p.traceSpacing = h.scansPerMetre > 0.0 ? 1.0 / h.scansPerMetre : 0.0;
        p.recordedTimeZeroNs = h.positionNs;
        p.antenna = h.antennas[ch];
        p.antennaFrequencyMHz = frequencyFromName(p.antenna);
        p.amplitudes.resize(p.traceCount * n);
        out.channels.push_back(std::move(p));
    }
    const char* data = bytes.data() + h.dataOffset;
    const std::size_t traceBytes = n * width * h.channels;
    for (std::size_t t = 0; t < h.traceCount; ++t) {
        for (std::uint32_t ch = 0; ch < h.channels; ++ch) {
            const char* src = data + t * traceBytes + ch * n * width;
            const auto dst = out.channels[ch].trace(t);
            for (std::size_t s = 0; s < n; ++s) {
                const char* v = src + s * width;
                switch (h.bitsPerSample) {
                    case 8: dst[s] = static_cast<float>(static_cast<int>(static_cast<unsigned char>(*v)) - 128); break;
                    case 16: dst[s] = static_cast<float>(static_cast<int>(ByteCursor::decode<std::uint16_t>(v)) - 32768); break;
                    default: dst[s] = static_cast<float>(ByteCursor::decode<std::int32_t>(v)); break;
                }
            }
            dst[0] = dst[1] = dst[2];  // trace marker words, not data
        }
        if ((t & 0x3FF) == 0) reportProgress(progress, static_cast<double>(t) / static_cast<double>(h.traceCount), "reading");
    }
    return out;
}

void writeDzt(const fs::path& file, const DztHeader& header, std::span<const GprProfile> channels) {
    if (channels.empty() || channels.size() > kMaxChannels) throw Error("a DZT file holds 1 to 4 channels");
    const GprProfile& first = channels.front();
    for (const GprProfile& p : channels) {
        if (p.samplesPerTrace != first.samplesPerTrace || p.traceCount != first.traceCount ||
            p.amplitudes.size() != p.samplesPerTrace * p.traceCount) {
            throw Error("DZT channels must have equal, consistent sizes");
        }
    }
    if (first.samplesPerTrace < 3 || first.samplesPerTrace > kMaxSamples) throw Error("DZT traces need 3..32768 samples");
    std::vector<char> head(kHeaderBlock * channels.size(), 0);
    const auto put = [&](std::size_t at, auto value) { std::memcpy(head.data() + at, &value, sizeof value); };
    for (std::size_t ch = 0; ch < channels.size(); ++ch) {
        const std::size_t b = ch * kHeaderBlock;
        put(b + 0, static_cast<std::uint16_t>(header.tag));
        put(b + 2, static_cast<std::uint16_t>(kHeaderBlock));
        put(b + 4, static_cast<std::uint16_t>(first.samplesPerTrace));
        put(b + 6, static_cast<std::uint16_t>(16));
        put(b + 8, static_cast<std::int16_t>(0));
        put(b + 10, static_cast<float>(header.scansPerSecond));
        put(b + 14, static_cast<float>(header.scansPerMetre));
        put(b + 18, static_cast<float>(header.metresPerMark));
        put(b + 22, static_cast<float>(header.positionNs));
        put(b + 26, static_cast<float>(header.rangeNs > 0 ? header.rangeNs : first.traceDurationNs()));
        put(b + 30, static_cast<std::int16_t>(1));
        put(b + 32, encodeDate(header.created));
        put(b + 36, encodeDate(header.created));
        put(b + 52, static_cast<std::uint16_t>(channels.size()));
        put(b + 54, static_cast<float>(header.relativePermittivity));
        put(b + 58, static_cast<float>(header.topMetres));
        put(b + 62, static_cast<float>(header.depthMetres));
        const std::string antenna = ch < header.antennas.size() ? header.antennas[ch] : channels[ch].antenna;
        std::memcpy(head.data() + b + kAntennaOffset, antenna.data(), std::min(antenna.size(), kAntennaLength - 1));
    }
    static_assert(std::endian::native == std::endian::little, "the DZT writer copies little-endian words");
    writeFileAtomically(file, [&](std::ostream& out) {
        out.write(head.data(), static_cast<std::streamsize>(head.size()));
        std::vector<char> trace(first.samplesPerTrace * 2);
        for (std::size_t t = 0; t < first.traceCount; ++t) {
            for (const GprProfile& p : channels) {
                const auto src = p.trace(t);
                for (std::size_t s = 0; s < src.size(); ++s) {
                    const long v = std::lround(std::clamp<double>(src[s], -32768.0, 32767.0));
                    const auto word = static_cast<std::uint16_t>(v + 32768);
                    std::memcpy(trace.data() + 2 * s, &word, 2);
                }
                // The trace header words as GSSI units write them: a trace counter, and no mark.
                const auto counter = static_cast<std::uint16_t>(t & 0xFFFFu);
                const std::uint16_t noMark = 0;
                std::memcpy(trace.data(), &counter, 2);
                std::memcpy(trace.data() + 2, &noMark, 2);
                out.write(trace.data(), static_cast<std::streamsize>(trace.size()));
            }
        }
    });
}

}  // namespace bauvox::importers
