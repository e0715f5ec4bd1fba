// PCD, the Point Cloud Library's format (pointclouds.org/documentation/tutorials/pcd_file_format):
// a text header, then ascii rows, binary records, or LZF-compressed field-major arrays.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <limits>

#include "../ByteCursor.hpp"
#include "CloudBuilder.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

namespace {

/// The most bytes one point record may have.
constexpr std::uint64_t kMaxPointBytes = 1u << 16;

struct PcdField {
    std::string name;
    char type = 'F';        // F, I or U
    unsigned size = 4;      // bytes per element
    unsigned count = 1;     // elements
    std::uint64_t offset = 0;  // within a binary record
};

enum class PcdData { Ascii, Binary, BinaryCompressed };

struct PcdHeader {
    std::vector<PcdField> fields;
    std::uint64_t width = 0, height = 1, points = 0;
    bool havePoints = false;
    PcdData data = PcdData::Ascii;
    std::uint64_t pointBytes = 0;
    std::size_t dataOffset = 0;
};

std::uint64_t parseCount(const fs::path& file, std::size_t line, const std::string& key, const std::string& text) {
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || end != text.data() + text.size()) {
        throw FileError(file, "header line " + std::to_string(line) + ": " + key + " " + quoteForMessage(text) + " is not a count");
    }
    return v;
}

PcdHeader parseHeader(const fs::path& file, std::span<const char> bytes) {
    PcdHeader h;
    std::vector<std::string> sizes, types, counts;
    LineCursor lines(bytes, file);
    bool haveData = false;
    while (!haveData) {
        std::string_view text;
        if (!lines.next(text)) throw FileError(file, "truncated header: no DATA line");
        const std::size_t line = lines.lineNumber();
        if (text.empty() || text.front() == '#') continue;
        auto words = delimited::splitFields(text, delimited::kWhitespace);
        const std::string key = delimited::lowerCase(words[0]);
        words.erase(words.begin());
        if (key == "version") {
        } else if (key == "fields" || key == "columns") {
            for (auto& w : words) h.fields.push_back({w, 'F', 4, 1, 0});
        } else if (key == "size") {
            sizes = words;
        } else if (key == "type") {
            types = words;
        } else if (key == "count") {
            counts = words;
        } else if (key == "width") {
            if (words.size() != 1) throw FileError(file, "header line " + std::to_string(line) + ": WIDTH needs one value");
            h.width = parseCount(file, line, "WIDTH", words[0]);
        } else if (key == "height") {
            if (words.size() != 1) throw FileError(file, "header line " + std::to_string(line) + ": HEIGHT needs one value");
            h.height = parseCount(file, line, "HEIGHT", words[0]);
        } else if (key == "points") {
            if (words.size() != 1) throw FileError(file, "header line " + std::to_string(line) + ": POINTS needs one value");
            h.points = parseCount(file, line, "POINTS", words[0]);
            h.havePoints = true;
        } else if (key == "viewpoint") {
            // The sensor pose; bauvox keeps the points in the file's frame (as PCL's loaders do).
        } else if (key == "data") {
            const std::string kind = words.empty() ? "" : delimited::lowerCase(words[0]);
            if (kind == "ascii") h.data = PcdData::Ascii;
            else if (kind == "binary") h.data = PcdData::Binary;
            else if (kind == "binary_compressed") h.data = PcdData::BinaryCompressed;
            else throw FileError(file, "header line " + std::to_string(line) + ": unknown DATA " + quoteForMessage(kind) + " (ascii, binary, binary_compressed)");
            haveData = true;
        } else {
            throw FileError(file, "header line " + std::to_string(line) + ": unknown PCD header entry " + quoteForMessage(key));
        }
    }
    h.dataOffset = lines.position();
    if (h.fields.empty()) throw FileError(file, "the header has no FIELDS");
    if (sizes.size() != h.fields.size() || types.size() != h.fields.size()) {
        throw FileError(file, "FIELDS, SIZE and TYPE disagree in length (" + std::to_string(h.fields.size()) + ", " +
                                  std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + ")");
    }
    if (!counts.empty() && counts.size() != h.fields.size()) throw FileError(file, "FIELDS and COUNT disagree in length");
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
        PcdField& f = h.fields[i];
        const std::string t = delimited::lowerCase(types[i]);
        if (t.size() != 1 || (t[0] != 'f' && t[0] != 'i' && t[0] != 'u')) throw FileError(file, "field " + quoteForMessage(f.name) + ": unknown TYPE " + quoteForMessage(types[i]));
        f.type = static_cast<char>(std::toupper(t[0]));
        f.size = static_cast<unsigned>(parseCount(file, 0, "SIZE", sizes[i]));
        const bool validSize = f.type == 'F' ? (f.size == 4 || f.size == 8) : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
        if (!validSize) throw FileError(file, "field " + quoteForMessage(f.name) + ": SIZE " + sizes[i] + " is invalid for TYPE " + types[i]);
        if (!counts.empty()) {
            const std::uint64_t c = parseCount(file, 0, "COUNT", counts[i]);
            if (c == 0 || c > kMaxPointFields * 8) throw FileError(file, "field " + quoteForMessage(f.name) + ": COUNT " + counts[i] + " is out of range");
            f.count = static_cast<unsigned>(c);
        }
        f.offset = h.pointBytes;
        h.pointBytes += static_cast<std::uint64_t>(f.size) * f.count;
        if (h.pointBytes > kMaxPointBytes) throw FileError(file, "a point record is larger than " + std::to_string(kMaxPointBytes) + " bytes");
    }
    const std::uint64_t grid = checkedMultiply(h.width, h.height, "PCD WIDTH x HEIGHT");
    if (!h.havePoints) h.points = grid;
    if (h.points != grid) {
        throw FileError(file, "POINTS " + std::to_string(h.points) + " does not equal WIDTH x HEIGHT = " + std::to_string(grid));
    }
    return h;
}

/// Decompresses Marc Lehmann's LZF format (as PCL writes binary_compressed), never writing or
/// reading outside the buffers. @returns false on corrupt input.
bool lzfDecompress(std::span<const char> in, std::span<char> out) {
    std::size_t ip = 0, op = 0;
    const auto* src = reinterpret_cast<const unsigned char*>(in.data());
    while (ip < in.size()) {
        unsigned ctrl = src[ip++];
        if (ctrl < 32) {  // literal run of ctrl + 1 bytes
            const std::size_t len = ctrl + 1u;
            if (ip + len > in.size() || op + len > out.size()) return false;
            std::memcpy(out.data() + op, in.data() + ip, len);
            ip += len;
            op += len;
        } else {  // back reference
            std::size_t len = ctrl >> 5;
            if (len == 7) {
                if (ip >= in.size()) return false;
                len += src[ip++];
            }
            if (ip >= in.size()) return false;
            const std::size_t back = ((ctrl & 0x1fu) << 8) + src[ip++] + 1u;
            len += 2;
            if (back > op || op + len > out.size()) return false;
            for (std::size_t i = 0; i < len; ++i, ++op) out[op] = out[op - back];
        }
    }
    return op == out.size();
}

double elementValue(const PcdField& f, const char* p) {
    switch (f.type) {
        case 'F': return f.size == 4 ? ByteCursor::decode<float>(p) : ByteCursor::decode<double>(p);
        case 'I':
            switch (f.size) {
                case 1: return ByteCursor::decode<std::int8_t>(p);
                case 2: return ByteCursor::decode<std::int16_t>(p);
                case 4: return ByteCursor::decode<std::int32_t>(p);
                default: return static_cast<double>(ByteCursor::decode<std::int64_t>(p));
            }
        default:
            switch (f.size) {
                case 1: return ByteCursor::decode<std::uint8_t>(p);
                case 2: return ByteCursor::decode<std::uint16_t>(p);
                case 4: return ByteCursor::decode<std::uint32_t>(p);
                default: return static_cast<double>(ByteCursor::decode<std::uint64_t>(p));
            }
    }
}

/// Where each output column comes from: field index, element, and for packed colour which byte.
struct Column {
    std::size_t field;
    unsigned element;
    int colourShift;  // -1: the value itself; 16/8/0/24: a byte of a packed rgb(a) value
};

bool isPackedColour(const PcdField& f) {
    const std::string n = delimited::lowerCase(f.name);
    return (n == "rgb" || n == "rgba") && f.size == 4 && f.count == 1;
}

/// The packed colour's 32 bits: PCL stores rgb as a float (or rgba as a uint32) whose bit pattern is 0xAARRGGBB.
std::uint32_t packedBits(const char* p) { return ByteCursor::decode<std::uint32_t>(p); }

}  // namespace

PointCloudFile readPcd(const fs::path& file, std::span<const char> bytes, const PointCloudReadOptions& options) {
    const PcdHeader h = parseHeader(file, bytes);
    std::array<std::ptrdiff_t, 3> xyz{-1, -1, -1};
    std::vector<std::string> names;
    std::vector<Column> columns;
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
        const PcdField& f = h.fields[i];
        const std::string lower = delimited::lowerCase(f.name);
        if ((lower == "x" || lower == "y" || lower == "z") && f.count == 1) {
            const auto axis = static_cast<std::size_t>(lower[0] - 'x');
            if (xyz[axis] >= 0) throw FileError(file, "field " + quoteForMessage(f.name) + " given twice");
            xyz[axis] = static_cast<std::ptrdiff_t>(i);
        } else if (f.name == "_") {
            // padding
        } else if (isPackedColour(f)) {
            for (auto [name, shift] : {std::pair{"red", 16}, {"green", 8}, {"blue", 0}}) {
                names.emplace_back(name);
                columns.push_back({i, 0, shift});
            }
            if (lower == "rgba") {
                names.emplace_back("alpha");
                columns.push_back({i, 0, 24});
            }
        } else if (f.count == 1) {
            names.push_back(f.name);
            columns.push_back({i, 0, -1});
        } else {
            for (unsigned e = 0; e < f.count; ++e) {
                names.push_back(f.name + "_" + std::to_string(e));
                columns.push_back({i, e, -1});
            }
        }
    }
    if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) throw FileError(file, "needs the fields x, y and z");

    CloudBuilder builder(file, names);
    std::vector<double> values(columns.size());
    const std::span<const char> data = bytes.subspan(h.dataOffset);
    const auto at = [&](std::size_t index) { return static_cast<std::size_t>(xyz[index]); };

    if (h.data == PcdData::Ascii) {
        // Elements per point in the text rows.
        std::vector<std::size_t> firstToken(h.fields.size());
        std::size_t tokens = 0;
        for (std::size_t i = 0; i < h.fields.size(); ++i) {
            firstToken[i] = tokens;
            tokens += h.fields[i].count;
        }
        // An ascii point takes at least two bytes per value: reserve no more than the file can hold.
        builder.reserve(std::min<std::uint64_t>(h.points, data.size() / (2 * tokens) + 1));
        LineCursor rows(data, file);
        std::uint64_t done = 0;
        std::vector<double> row(tokens);
        while (done < h.points) {
            std::string_view text;
            if (!rows.next(text)) {
                throw FileError(file, "truncated: the header announces " + std::to_string(h.points) + " points, the data has " + std::to_string(done));
            }
            if (text.empty()) continue;
            const auto words = delimited::splitFields(text, delimited::kWhitespace);
            const std::string where = "data row " + std::to_string(rows.lineNumber()) + ": ";
            if (words.size() != tokens) {
                throw FileError(file, where + "has " + std::to_string(words.size()) + " values, the header declares " + std::to_string(tokens));
            }
            for (std::size_t t = 0; t < tokens; ++t) {
                const std::string lower = delimited::lowerCase(words[t]);
                if (lower == "nan" || lower == "-nan") {
                    row[t] = std::numeric_limits<double>::quiet_NaN();
                } else if (const auto v = delimited::parseNumber(words[t])) {
                    row[t] = *v;
                } else {
                    throw FileError(file, where + "value " + std::to_string(t + 1) + ": " + quoteForMessage(words[t]) + " is not a number");
                }
            }
            for (std::size_t c = 0; c < columns.size(); ++c) {
                const double v = row[firstToken[columns[c].field] + columns[c].element];
                if (columns[c].colourShift >= 0) {
                    // A float rgb is written as the float whose bits hold the colour; a U rgba as the integer.
                    const auto bits = h.fields[columns[c].field].type == 'F' ? std::bit_cast<std::uint32_t>(static_cast<float>(v))
                                                                             : static_cast<std::uint32_t>(v);
                    values[c] = static_cast<double>((bits >> columns[c].colourShift) & 0xFFu);
                } else {
                    values[c] = v;
                }
            }
            builder.add({row[firstToken[at(0)]], row[firstToken[at(1)]], row[firstToken[at(2)]]}, values.data());
            reportEvery(options.progress, ++done, h.points);
        }
        return builder.finish("pcd");
    }

    // Binary: records of pointBytes; compressed: field-major arrays after LZF.
    std::vector<char> unpacked;
    std::span<const char> records;
    const std::uint64_t total = checkedMultiply(h.points, h.pointBytes, "PCD data size");
    if (h.data == PcdData::Binary) {
        if (total > data.size()) {
            throw FileError(file, "truncated: " + std::to_string(h.points) + " points of " + std::to_string(h.pointBytes) +
                                      " bytes need " + std::to_string(total) + " bytes of data, the file has " + std::to_string(data.size()));
        }
        records = data.first(static_cast<std::size_t>(total));
    } else {
        ByteCursor cursor(data, file);
        const auto compressed = cursor.read<std::uint32_t>("compressed size");
        const auto uncompressed = cursor.read<std::uint32_t>("uncompressed size");
        if (uncompressed != total) {
            throw FileError(file, "binary_compressed: the uncompressed size " + std::to_string(uncompressed) +
                                      " does not match " + std::to_string(h.points) + " points of " + std::to_string(h.pointBytes) + " bytes");
        }
        const auto packed = cursor.take(compressed, "compressed point data");
        checkAllocation(total, "decompressing " + file.filename().string());
        unpacked.resize(static_cast<std::size_t>(total));
        if (total > 0 && !lzfDecompress(packed, unpacked)) throw FileError(file, "binary_compressed: the LZF data is corrupt");
        records = unpacked;
    }
    builder.reserve(h.points);
    const bool fieldMajor = h.data == PcdData::BinaryCompressed;
    // Address of element e of field f of point p.
    const auto address = [&](std::size_t f, unsigned e, std::uint64_t p) {
        const PcdField& field = h.fields[f];
        if (fieldMajor) return records.data() + field.offset * h.points + (p * field.count + e) * field.size;
        return records.data() + p * h.pointBytes + field.offset + static_cast<std::uint64_t>(e) * field.size;
    };
    for (std::uint64_t p = 0; p < h.points; ++p) {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            const PcdField& f = h.fields[columns[c].field];
            const char* a = address(columns[c].field, columns[c].element, p);
            values[c] = columns[c].colourShift >= 0 ? static_cast<double>((packedBits(a) >> columns[c].colourShift) & 0xFFu)
                                                    : elementValue(f, a);
        }
        builder.add({elementValue(h.fields[at(0)], address(at(0), 0, p)), elementValue(h.fields[at(1)], address(at(1), 0, p)),
                     elementValue(h.fields[at(2)], address(at(2), 0, p))},
                    values.data());
        reportEvery(options.progress, p + 1, h.points);
    }
    return builder.finish("pcd");
}

}  // namespace bauvox::importers::detail
