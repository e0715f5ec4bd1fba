#include "io/DataFiles.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "io/InputFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers::io {

namespace fs = std::filesystem;

namespace {

/// The offset after @p lines newline characters from @p offset. @throws FileError if the file ends.
std::uint64_t skipLines(InputFile& in, std::uint64_t offset, std::uint64_t lines) {
    std::vector<std::byte> buffer(1u << 16);
    std::uint64_t found = 0;
    while (found < lines) {
        if (offset >= in.size()) {
            throw FileError(in.path(), "truncated: the file ends before the " + std::to_string(lines) + " lines to skip");
        }
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), in.size() - offset));
        in.readAt(offset, std::span(buffer).first(n), "line skip");
        for (std::size_t i = 0; i < n; ++i) {
            if (buffer[i] == std::byte{'\n'} && ++found == lines) return offset + i + 1;
        }
        offset += n;
    }
    return offset;
}

}  // namespace

void readDataPieces(const fs::path& header, std::span<const DataPiece> pieces, Encoding encoding, SampleType type,
                    Endian order, std::span<std::byte> destination, std::uint64_t count, const ProgressCallback& progress,
                    double from, double to) {
    if (pieces.empty() || count % pieces.size() != 0) {
        throw FileError(header, std::to_string(count) + " samples cannot be split evenly over " + std::to_string(pieces.size()) +
                                    " data files");
    }
    const std::uint64_t perPiece = count / pieces.size();
    const std::size_t valueSize = scalarSize(volumeTypeFor(type));
    const double share = (to - from) / static_cast<double>(pieces.size());
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const DataPiece& piece = pieces[p];
        InputFile in(piece.file);
        const std::span<std::byte> part = destination.subspan(static_cast<std::size_t>(p * perPiece * valueSize),
                                                              static_cast<std::size_t>(perPiece * valueSize));
        const double begin = from + share * static_cast<double>(p);
        const std::string what = pieces.size() == 1 ? std::string("the data") : "data file " + std::to_string(p + 1) + " of " + std::to_string(pieces.size());
        std::uint64_t offset = skipLines(in, 0, piece.lineSkip);
        if (piece.byteSkip == -1) {
            if (encoding != Encoding::Raw) throw FileError(header, "byte skip -1 (data at the end of the file) needs raw encoding");
            const std::uint64_t bytes = sourceByteCount(type, perPiece);
            if (bytes > in.size()) {
                throw FileError(in.path(), "truncated: " + what + " needs " + std::to_string(bytes) + " bytes, the file has " +
                                               std::to_string(in.size()));
            }
            offset = in.size() - bytes;
        } else if (piece.byteSkip < 0) {
            throw FileError(header, "byte skip must be -1 or at least 0, got " + std::to_string(piece.byteSkip));
        } else {
            offset += static_cast<std::uint64_t>(piece.byteSkip);
        }
        switch (encoding) {
            case Encoding::Raw: {
                SampleSink sink(in.path(), type, order, part, perPiece);
                in.readSamples(offset, sink, what, progress, begin, begin + share);
                break;
            }
            case Encoding::Zlib: {
                SampleSink sink(in.path(), type, order, part, perPiece);
                in.inflateSamples(offset, in.size(), sink, what, progress, begin, begin + share);
                break;
            }
            case Encoding::Ascii: {
                if (offset > in.size()) throw FileError(in.path(), "truncated: the data starts after the end of the file");
                const std::string text = in.readAll();
                TokenReader tokens(text, static_cast<std::size_t>(offset));
                parseAsciiSamples(in.path(), what, tokens, volumeTypeFor(type), part, perPiece);
                reportProgress(progress, begin + share, "reading");
                break;
            }
        }
    }
}

std::vector<std::string> expandNumberedFiles(const fs::path& header, std::string_view field, std::string_view pattern,
                                             std::int64_t min, std::int64_t max, std::int64_t step,
                                             std::uint64_t expectedCount) {
    const std::string prefix = std::string(field) + ": ";
    if (step == 0) throw FileError(header, prefix + "the step of a numbered file series must not be 0");
    std::int64_t span = 0;
    if (__builtin_sub_overflow(max, min, &span) || (step == -1 && span == INT64_MIN)) {
        throw FileError(header, prefix + "the numbered file series is too long");
    }
    if (span / step < 0) {
        throw FileError(header, prefix + "the series from " + std::to_string(min) + " to " + std::to_string(max) +
                                    " in steps of " + std::to_string(step) + " is empty");
    }
    // Count first, without building names: a hostile range (1 to 10^15) must not allocate anything.
    const std::uint64_t n = static_cast<std::uint64_t>(span / step) + 1;
    if (n != expectedCount) {
        throw FileError(header, prefix + "the series names " + std::to_string(n) + " files but the sizes need " +
                                    std::to_string(expectedCount));
    }
    // Exactly one integer conversion: %[0][width](d|i|u); "%%" is a literal percent sign.
    std::string before, after, spec;
    bool seen = false;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            (seen ? after : before) += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            (seen ? after : before) += '%';
            ++i;
            continue;
        }
        if (seen) throw FileError(header, prefix + "the file name pattern " + quoteForMessage(pattern) + " has more than one % conversion");
        std::size_t j = i + 1;
        while (j < pattern.size() && (pattern[j] == '0' || (pattern[j] >= '1' && pattern[j] <= '9'))) ++j;
        if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i' && pattern[j] != 'u') || j - i - 1 > 3) {
            throw FileError(header, prefix + "the file name pattern " + quoteForMessage(pattern) + " needs one %d-style conversion");
        }
        spec = std::string(pattern.substr(i, j - i)) + "lld";
        seen = true;
        i = j;
    }
    if (!seen) throw FileError(header, prefix + "the file name pattern " + quoteForMessage(pattern) + " has no %d conversion");
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(n));
    for (std::uint64_t k = 0; k < n; ++k) {
        char number[64];
        std::snprintf(number, sizeof number, spec.c_str(), static_cast<long long>(min + static_cast<std::int64_t>(k) * step));
        names.push_back(before + number + after);
    }
    return names;
}

}  // namespace bauvox::importers::io
