// PLY (Greg Turk's polygon file format, 1994): a text header declaring elements and their
// properties, then the data in ascii or little/big-endian binary. Only the vertex element is
// kept; elements before it are skipped value by value, elements after it are not read.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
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

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> plyType(const std::string& name) {
    static const std::array<std::pair<const char*, PlyType>, 16> kNames{{
        {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64},
    }};
    for (const auto& [n, t] : kNames) {
        if (name == n) return t;
    }
    return std::nullopt;
}

std::size_t typeSize(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8: return 1;
        case PlyType::Int16:
        case PlyType::UInt16: return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 8;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool list = false;
    PlyType countType = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, LittleEndian, BigEndian };

/// Longest list a PLY row may declare (a face with a million corners is not a face).
constexpr std::uint64_t kMaxListLength = 1u << 20;

double decodeValue(PlyType t, const char* p, std::endian order) {
    switch (t) {
        case PlyType::Int8: return ByteCursor::decode<std::int8_t>(p, order);
        case PlyType::UInt8: return ByteCursor::decode<std::uint8_t>(p, order);
        case PlyType::Int16: return ByteCursor::decode<std::int16_t>(p, order);
        case PlyType::UInt16: return ByteCursor::decode<std::uint16_t>(p, order);
        case PlyType::Int32: return ByteCursor::decode<std::int32_t>(p, order);
        case PlyType::UInt32: return ByteCursor::decode<std::uint32_t>(p, order);
        case PlyType::Float32: return ByteCursor::decode<float>(p, order);
        case PlyType::Float64: return ByteCursor::decode<double>(p, order);
    }
    return 0.0;
}

/// Reads whitespace-separated ascii tokens across line breaks, counting lines for messages.
class TokenReader {
public:
    TokenReader(std::span<const char> data, std::size_t firstLine, const fs::path& file)
        : data_(data), line_(firstLine), file_(file) {}

    /// Names the value being read in messages: "<element> <row> property <name>".
    struct What {
        const std::string& element;
        std::uint64_t row;
        const std::string& property;
        std::string text() const { return element + " " + std::to_string(row) + " property " + property; }
    };

    std::string_view next(const What& what) {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
            if (data_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ >= data_.size()) throw FileError(file_, "truncated: the data ends before " + what.text());
        const std::size_t start = pos_;
        while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
        return {data_.data() + start, pos_ - start};
    }

    double number(const What& what) {
        const auto token = next(what);
        const std::string lower = delimited::lowerCase(token);
        if (lower == "nan" || lower == "-nan") return std::numeric_limits<double>::quiet_NaN();
        const auto v = delimited::parseNumber(token);
        if (!v) {
            throw FileError(file_, "line " + std::to_string(line_) + ": " + what.text() + ": " +
                                       quoteForMessage(token) + " is not a number");
        }
        return *v;
    }

    std::size_t remaining() const noexcept { return data_.size() - pos_; }

private:
    std::span<const char> data_;
    std::size_t pos_ = 0;
    std::size_t line_;
    const fs::path& file_;
};

std::uint64_t listLength(double v, const fs::path& file, const std::string& what) {
    if (!(v >= 0.0) || v > static_cast<double>(kMaxListLength) || v != std::floor(v)) {
        throw FileError(file, what + ": list length " + std::to_string(v) + " is invalid");
    }
    return static_cast<std::uint64_t>(v);
}

}  // namespace

PointCloudFile readPly(const fs::path& file, std::span<const char> bytes, const PointCloudReadOptions& options) {
    // ---- header
    std::vector<PlyElement> elements;
    std::optional<PlyFormat> format;
    LineCursor lines(bytes, file, std::size_t{1} << 16);
    bool ended = false;
    while (!ended) {
        std::string_view text;
        if (!lines.next(text)) throw FileError(file, "truncated header: no end_header line");
        const std::size_t line = lines.lineNumber();
        const auto words = delimited::splitFields(text, delimited::kWhitespace);
        const std::string where = "header line " + std::to_string(line) + ": ";
        if (line == 1) {
            if (text != "ply") throw FileError(file, "not a PLY file (the first line is not \"ply\")");
            continue;
        }
        if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
        if (words[0] == "format") {
            if (words.size() != 3) throw FileError(file, where + "expected \"format <kind> 1.0\"");
            if (words[1] == "ascii") format = PlyFormat::Ascii;
            else if (words[1] == "binary_little_endian") format = PlyFormat::LittleEndian;
            else if (words[1] == "binary_big_endian") format = PlyFormat::BigEndian;
            else throw FileError(file, where + "unknown format " + quoteForMessage(words[1]));
        } else if (words[0] == "element") {
            if (words.size() != 3) throw FileError(file, where + "expected \"element <name> <count>\"");
            PlyElement e;
            e.name = words[1];
            const auto [end, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
            if (ec != std::errc{} || end != words[2].data() + words[2].size()) {
                throw FileError(file, where + "element count " + quoteForMessage(words[2]) + " is not a count");
            }
            elements.push_back(std::move(e));
        } else if (words[0] == "property") {
            if (elements.empty()) throw FileError(file, where + "property before any element");
            PlyProperty p;
            if (words.size() == 5 && words[1] == "list") {
                const auto count = plyType(words[2]);
                const auto item = plyType(words[3]);
                if (!count || !item) throw FileError(file, where + "unknown list types " + quoteForMessage(std::string(words[2]) + " " + std::string(words[3])));
                p.list = true;
                p.countType = *count;
                p.type = *item;
                p.name = words[4];
            } else if (words.size() == 3) {
                const auto t = plyType(words[1]);
                if (!t) throw FileError(file, where + "unknown property type " + quoteForMessage(words[1]));
                p.type = *t;
                p.name = words[2];
            } else {
                throw FileError(file, where + "expected \"property <type> <name>\" or \"property list <count type> <item type> <name>\"");
            }
            elements.back().properties.push_back(std::move(p));
        } else if (words[0] == "end_header") {
            ended = true;
        } else {
            throw FileError(file, where + "unknown header keyword " + quoteForMessage(words[0]));
        }
    }
    if (!format) throw FileError(file, "the header has no format line");
    const auto vertexIt = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
    if (vertexIt == elements.end()) throw FileError(file, "has no vertex element");
    const PlyElement& vertex = *vertexIt;

    std::array<std::ptrdiff_t, 3> xyz{-1, -1, -1};
    std::vector<std::string> names;
    std::vector<std::size_t> fieldProperty;
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
        const PlyProperty& p = vertex.properties[i];
        if (p.list) continue;
        if (p.name == "x" || p.name == "y" || p.name == "z") {
            const auto axis = static_cast<std::size_t>(p.name[0] - 'x');
            if (xyz[axis] >= 0) throw FileError(file, "vertex property " + quoteForMessage(p.name) + " given twice");
            xyz[axis] = static_cast<std::ptrdiff_t>(i);
        } else {
            names.push_back(p.name);
            fieldProperty.push_back(i);
        }
    }
    if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) throw FileError(file, "the vertex element needs properties x, y and z");

    CloudBuilder builder(file, names);
    std::vector<double> row(vertex.properties.size());
    std::vector<double> values(names.size());
    const std::size_t pos = lines.position();
    const std::span<const char> data = bytes.subspan(pos);
    const auto emit = [&]() {
        for (std::size_t f = 0; f < fieldProperty.size(); ++f) values[f] = row[fieldProperty[f]];
        builder.add({row[static_cast<std::size_t>(xyz[0])], row[static_cast<std::size_t>(xyz[1])],
                     row[static_cast<std::size_t>(xyz[2])]},
                    values.data());
    };

    if (*format == PlyFormat::Ascii) {
        TokenReader tokens(data, lines.lineNumber() + 1, file);
        for (auto e = elements.begin(); e != elements.end(); ++e) {
            const bool isVertex = e == vertexIt;
            if (isVertex) builder.reserve(std::min<std::uint64_t>(e->count, tokens.remaining() / (2 * std::max<std::size_t>(1, e->properties.size())) + 1));
            for (std::uint64_t r = 0; r < e->count; ++r) {
                for (std::size_t i = 0; i < e->properties.size(); ++i) {
                    const PlyProperty& p = e->properties[i];
                    const TokenReader::What what{e->name, r, p.name};
                    if (p.list) {
                        const std::uint64_t n = listLength(tokens.number(what), file, what.text());
                        for (std::uint64_t k = 0; k < n; ++k) tokens.number(what);
                    } else {
                        const double v = tokens.number(what);
                        if (isVertex) row[i] = v;
                    }
                }
                if (isVertex) {
                    emit();
                    reportEvery(options.progress, r + 1, e->count);
                }
            }
            if (isVertex) break;
        }
        return builder.finish("ply");
    }

    const std::endian order = *format == PlyFormat::LittleEndian ? std::endian::little : std::endian::big;
    ByteCursor cursor(data, file);
    for (auto e = elements.begin(); e != elements.end(); ++e) {
        const bool isVertex = e == vertexIt;
        if (isVertex) {
            // Without lists every vertex has a fixed size: check the announced count against the file first.
            std::uint64_t fixed = 0;
            bool hasList = false;
            for (const PlyProperty& p : e->properties) {
                hasList = hasList || p.list;
                fixed += p.list ? typeSize(p.countType) : typeSize(p.type);
            }
            // Divided, not multiplied: an absurd count would overflow the product (a LimitError
            // that names no file).
            if (fixed != 0 && e->count > cursor.remaining() / fixed) {
                throw FileError(file, "truncated: " + std::to_string(e->count) + " vertices of at least " + std::to_string(fixed) +
                                          " bytes each need more than the " + std::to_string(cursor.remaining()) + " bytes that remain");
            }
            builder.reserve(hasList ? std::min<std::uint64_t>(e->count, cursor.remaining() / std::max<std::uint64_t>(1, fixed)) : e->count);
        }
        for (std::uint64_t r = 0; r < e->count; ++r) {
            for (std::size_t i = 0; i < e->properties.size(); ++i) {
                const PlyProperty& p = e->properties[i];
                if (p.list) {
                    const std::string what = e->name + " " + std::to_string(r) + " " + p.name;
                    const auto countBytes = cursor.take(typeSize(p.countType), what);
                    const std::uint64_t n = listLength(decodeValue(p.countType, countBytes.data(), order), file, what);
                    cursor.skip(n * typeSize(p.type), what);
                } else {
                    const auto raw = cursor.take(typeSize(p.type), e->name);
                    if (isVertex) row[i] = decodeValue(p.type, raw.data(), order);
                }
            }
            if (isVertex) {
                emit();
                reportEvery(options.progress, r + 1, e->count);
            }
        }
        if (isVertex) break;
    }
    return builder.finish("ply");
}

}  // namespace bauvox::importers::detail
