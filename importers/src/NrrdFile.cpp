#include "bauvox/importers/NrrdFile.hpp"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "Importers.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "io/Allocate.hpp"
#include "io/DataFiles.hpp"
#include "io/InputFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using namespace io;

namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

std::optional<SampleType> nrrdType(std::string_view name) {
    // Every spelling the NRRD specification allows, spaces normalised.
    std::string n;
    for (const auto w : splitWords(name)) {
        if (!n.empty()) n += ' ';
        n += delimited::lowerCase(w);
    }
    static const std::map<std::string, SampleType, std::less<>> types{
        {"signed char", SampleType::Int8},       {"int8", SampleType::Int8},       {"int8_t", SampleType::Int8},
        {"uchar", SampleType::UInt8},            {"unsigned char", SampleType::UInt8}, {"uint8", SampleType::UInt8},
        {"uint8_t", SampleType::UInt8},          {"short", SampleType::Int16},     {"short int", SampleType::Int16},
        {"signed short", SampleType::Int16},     {"signed short int", SampleType::Int16}, {"int16", SampleType::Int16},
        {"int16_t", SampleType::Int16},          {"ushort", SampleType::UInt16},   {"unsigned short", SampleType::UInt16},
        {"unsigned short int", SampleType::UInt16}, {"uint16", SampleType::UInt16}, {"uint16_t", SampleType::UInt16},
        {"int", SampleType::Int32},              {"signed int", SampleType::Int32}, {"int32", SampleType::Int32},
        {"int32_t", SampleType::Int32},          {"uint", SampleType::UInt32},     {"unsigned int", SampleType::UInt32},
        {"uint32", SampleType::UInt32},          {"uint32_t", SampleType::UInt32}, {"longlong", SampleType::Int64},
        {"long long", SampleType::Int64},        {"long long int", SampleType::Int64}, {"signed long long", SampleType::Int64},
        {"signed long long int", SampleType::Int64}, {"int64", SampleType::Int64}, {"int64_t", SampleType::Int64},
        {"ulonglong", SampleType::UInt64},       {"unsigned long long", SampleType::UInt64},
        {"unsigned long long int", SampleType::UInt64}, {"uint64", SampleType::UInt64}, {"uint64_t", SampleType::UInt64},
        {"float", SampleType::Float32},          {"double", SampleType::Float64},
    };
    const auto it = types.find(n);
    if (it == types.end()) return std::nullopt;
    return it->second;
}

/// The fields of a NRRD header (names lower-cased, "datafile" spelled "data file").
struct NrrdHeader {
    std::map<std::string, std::string> fields;
    /// File names after `data file: LIST`.
    std::vector<std::string> list;
    /// Offset of attached data (after the blank line); nullopt when the header has none.
    std::optional<std::uint64_t> dataOffset;
};

std::string canonicalField(std::string name) {
    name = delimited::lowerCase(name);
    static const std::map<std::string, std::string> aliases{
        {"datafile", "data file"}, {"byteskip", "byte skip"}, {"lineskip", "line skip"},
        {"spacedimension", "space dimension"}, {"spacedirections", "space directions"}, {"spaceorigin", "space origin"},
        {"spaceunits", "space units"}, {"axismins", "axis mins"}, {"axis mins", "axis mins"},
        {"centerings", "centers"}, {"sampleunits", "sample units"}};
    const auto it = aliases.find(name);
    return it == aliases.end() ? name : it->second;
}

NrrdHeader parseHeader(const fs::path& file, InputFile& in) {
    const std::string text = in.head(kMaxHeaderBytes);
    if (!text.starts_with("NRRD000") || text.size() < 8 || text[7] < '1' || text[7] > '9') {
        throw FileError(file, "not a NRRD file: it does not start with \"NRRD000\" and a version digit");
    }
    NrrdHeader header;
    TokenReader reader(text);
    reader.restOfLine();  // magic
    std::size_t lineNumber = 1;
    bool inList = false;
    while (true) {
        if (reader.position() >= text.size()) {
            if (text.size() == kMaxHeaderBytes && in.size() > kMaxHeaderBytes) {
                throw FileError(file, "header is longer than 1 MiB (no blank line ends it)");
            }
            break;
        }
        const std::string_view raw = reader.restOfLine();
        ++lineNumber;
        const std::string_view line = trim(raw);
        if (line.empty()) {
            header.dataOffset = reader.position();
            break;
        }
        if (inList) {
            header.list.emplace_back(line);
            continue;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string_view::npos) continue;  // key/value pairs carry no geometry
        const auto colon = line.find(": ");
        if (colon == std::string_view::npos) {
            throw FileError(file, "header line " + std::to_string(lineNumber) + " " + quoteForMessage(line) +
                                      " is not a \"field: value\" line");
        }
        const std::string name = canonicalField(std::string(trim(line.substr(0, colon))));
        const std::string value(trim(line.substr(colon + 2)));
        if (header.fields.count(name) != 0) throw FileError(file, "field " + quoteForMessage(name) + " appears twice");
        header.fields[name] = value;
        if (name == "data file" && splitWords(value).size() >= 1 && splitWords(value)[0] == "LIST") inList = true;
    }
    return header;
}

const std::string* field(const NrrdHeader& h, const std::string& name) {
    const auto it = h.fields.find(name);
    return it == h.fields.end() ? nullptr : &it->second;
}

const std::string& requiredField(const fs::path& file, const NrrdHeader& h, const std::string& name) {
    const std::string* v = field(h, name);
    if (v == nullptr) throw FileError(file, "required field " + quoteForMessage(name) + " is missing");
    return *v;
}

/// "(1,0,0)" -> {1, 0, 0}; "none" -> nullopt.
std::optional<std::vector<double>> parseVector(const fs::path& file, std::string_view fieldName, std::string_view text,
                                               std::size_t components) {
    text = trim(text);
    if (text == "none") return std::nullopt;
    if (text.size() < 2 || text.front() != '(' || text.back() != ')') {
        throw FileError(file, std::string(fieldName) + ": " + quoteForMessage(text) + " is not a vector \"(x,y,z)\"");
    }
    std::string inner(text.substr(1, text.size() - 2));
    for (char& c : inner) {
        if (c == ',') c = ' ';
    }
    return parseFiniteList(file, fieldName, inner, components);
}

/// Splits "(1,0,0) (0,1,0) none" into its vectors and "none" words.
std::vector<std::string_view> splitVectors(std::string_view text) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        if (i >= text.size()) break;
        const std::size_t start = i;
        if (text[i] == '(') {
            while (i < text.size() && text[i] != ')') ++i;
            if (i < text.size()) ++i;
        } else {
            while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
        }
        out.push_back(text.substr(start, i - start));
    }
    return out;
}

std::size_t spaceDimension(const fs::path& file, const NrrdHeader& h) {
    if (const std::string* dim = field(h, "space dimension")) {
        const std::uint64_t d = parseCount(file, "space dimension", *dim);
        if (d < 2 || d > 3) throw FileError(file, "space dimension " + std::to_string(d) + " is not supported (2 or 3)");
        return static_cast<std::size_t>(d);
    }
    if (const std::string* space = field(h, "space")) {
        const std::string s = delimited::lowerCase(*space);
        if (s.find("time") != std::string::npos) throw FileError(file, "space " + quoteForMessage(*space) + " with time is not supported");
        return 3;
    }
    return 0;
}

std::shared_ptr<Volume> read(const fs::path& file, const NrrdReadOptions& options) {
    InputFile in(file);
    if (in.size() == 0) throw FileError(file, "file is empty");
    const NrrdHeader h = parseHeader(file, in);

    const std::uint64_t dimension = parseCount(file, "dimension", requiredField(file, h, "dimension"));
    if (dimension < 1 || dimension > 4) {
        throw FileError(file, "dimension " + std::to_string(dimension) + " is not supported (1 to 4)");
    }
    std::vector<std::uint64_t> sizes = parseCountList(file, "sizes", requiredField(file, h, "sizes"), dimension);
    for (std::size_t a = 0; a < sizes.size(); ++a) {
        if (sizes[a] == 0) throw FileError(file, "sizes: axis " + std::to_string(a) + " has size 0");
    }
    const std::string& typeName = requiredField(file, h, "type");
    const auto type = nrrdType(typeName);
    if (!type) throw FileError(file, "type: " + quoteForMessage(typeName) + " is not supported");

    const std::string encodingName = delimited::lowerCase(requiredField(file, h, "encoding"));
    Encoding encoding;
    if (encodingName == "raw") encoding = Encoding::Raw;
    else if (encodingName == "gzip" || encodingName == "gz") encoding = Encoding::Zlib;
    else if (encodingName == "ascii" || encodingName == "text" || encodingName == "txt") encoding = Encoding::Ascii;
    else throw FileError(file, "encoding: " + quoteForMessage(encodingName) + " is not supported (raw, gzip, ascii)");

    Endian order = kNativeEndian;
    if (const std::string* endian = field(h, "endian")) {
        const std::string e = delimited::lowerCase(*endian);
        if (e == "little") order = Endian::Little;
        else if (e == "big") order = Endian::Big;
        else throw FileError(file, "endian: " + quoteForMessage(*endian) + " is neither little nor big");
    } else if (sampleSize(*type) > 1 && encoding != Encoding::Ascii) {
        throw FileError(file, "required field \"endian\" is missing (needed for " + std::string(sampleTypeName(*type)) + " samples)");
    }

    // Axes: at most 3 kept; a 4-D file may have a first axis of size 1.
    std::size_t dropped = 0;
    if (dimension == 4) {
        if (sizes[0] != 1) {
            throw FileError(file, "4-D NRRD is supported only with a first axis of size 1 (sizes: " +
                                      requiredField(file, h, "sizes") + ")");
        }
        dropped = 1;
    }
    Dims3 dims{1, 1, 1};
    for (std::size_t a = dropped; a < dimension; ++a) dims[a - dropped] = sizes[a];

    // Geometry.
    glm::dvec3 spacing(1.0), origin(0.0);
    glm::dmat3 direction(1.0);
    const std::size_t spaceDim = spaceDimension(file, h);
    if (const std::string* directions = field(h, "space directions")) {
        if (spaceDim == 0) throw FileError(file, "space directions: needs a \"space\" or \"space dimension\" field");
        const auto vectors = splitVectors(*directions);
        if (vectors.size() != dimension) {
            throw FileError(file, "space directions: expected " + std::to_string(dimension) + " entries, got " +
                                      std::to_string(vectors.size()));
        }
        int spatial = 0;
        for (std::size_t a = dropped; a < dimension; ++a) {
            const auto v = parseVector(file, "space directions", vectors[a], spaceDim);
            if (!v) continue;
            const glm::dvec3 axis((*v)[0], (*v)[1], spaceDim == 3 ? (*v)[2] : 0.0);
            const double length = glm::length(axis);
            if (!(length > 0)) throw FileError(file, "space directions: axis " + std::to_string(a) + " has length 0");
            spacing[spatial] = length;
            direction[spatial] = axis / length;
            ++spatial;
        }
        if (spatial == 2) direction[2] = glm::normalize(glm::cross(direction[0], direction[1]));
        if (spatial < 2 && dims[1] > 1) throw FileError(file, "space directions: fewer than two spatial axes");
        if (std::abs(glm::determinant(direction)) < 1e-9) throw FileError(file, "space directions: the axes are not independent");
    } else if (const std::string* spacings = field(h, "spacings")) {
        const auto words = splitWords(*spacings);
        if (words.size() != dimension) {
            throw FileError(file, "spacings: expected " + std::to_string(dimension) + " values, got " + std::to_string(words.size()));
        }
        for (std::size_t a = dropped; a < dimension; ++a) {
            const double s = parseDouble(file, "spacings", words[a]);
            if (std::isnan(s)) continue;  // a non-spatial axis
            if (!std::isfinite(s) || s == 0) throw FileError(file, "spacings: " + quoteForMessage(words[a]) + " is not a usable spacing");
            spacing[a - dropped] = std::abs(s);
            if (s < 0) direction[a - dropped] = -direction[a - dropped];
        }
        if (const std::string* mins = field(h, "axis mins")) {
            const auto m = splitWords(*mins);
            if (m.size() != dimension) throw FileError(file, "axis mins: expected " + std::to_string(dimension) + " values");
            for (std::size_t a = dropped; a < dimension; ++a) {
                const double v = parseDouble(file, "axis mins", m[a]);
                if (std::isfinite(v)) origin[a - dropped] = v;
            }
        }
    }
    if (const std::string* spaceOrigin = field(h, "space origin")) {
        if (spaceDim == 0) throw FileError(file, "space origin: needs a \"space\" or \"space dimension\" field");
        const auto v = parseVector(file, "space origin", *spaceOrigin, spaceDim);
        if (!v) throw FileError(file, "space origin: must be a vector");
        origin = glm::dvec3((*v)[0], (*v)[1], spaceDim == 3 ? (*v)[2] : 0.0);
    }

    // Data files.
    const std::uint64_t count = checkedVoxelCount(dims);
    std::int64_t byteSkip = 0;
    std::uint64_t lineSkip = 0;
    if (const std::string* skip = field(h, "byte skip")) byteSkip = parseInteger(file, "byte skip", *skip);
    if (const std::string* skip = field(h, "line skip")) lineSkip = parseCount(file, "line skip", *skip);
    std::vector<DataPiece> pieces;
    if (const std::string* dataFile = field(h, "data file")) {
        const auto words = splitWords(*dataFile);
        const fs::path folder = folderOf(file);
        const auto filesNeeded = [&](std::size_t subdim) {
            if (subdim < 1 || subdim > dimension) {
                throw FileError(file, "data file: subdim " + std::to_string(subdim) + " must be 1 to " + std::to_string(dimension));
            }
            std::uint64_t n = 1;
            for (std::size_t a = subdim; a < dimension; ++a) n = checkedMultiply(n, sizes[a], "data file count");
            return n;
        };
        std::vector<std::string> names;
        if (words.size() >= 1 && words[0] == "LIST") {
            const std::size_t subdim = words.size() >= 2 ? static_cast<std::size_t>(parseCount(file, "data file subdim", words[1])) : dimension - 1;
            const std::uint64_t needed = filesNeeded(std::max<std::size_t>(subdim, 1));
            if (h.list.size() != needed) {
                throw FileError(file, "data file: LIST names " + std::to_string(h.list.size()) + " files but the sizes need " +
                                          std::to_string(needed));
            }
            names = h.list;
        } else if (words.size() == 4 || words.size() == 5) {
            const std::size_t subdim = words.size() == 5 ? static_cast<std::size_t>(parseCount(file, "data file subdim", words[4])) : dimension - 1;
            const std::uint64_t needed = filesNeeded(std::max<std::size_t>(subdim, 1));
            names = expandNumberedFiles(file, "data file", words[0], parseInteger(file, "data file min", words[1]),
                                        parseInteger(file, "data file max", words[2]),
                                        parseInteger(file, "data file step", words[3]), needed);
        } else if (!words.empty()) {
            names = {std::string(trim(*dataFile))};
        } else {
            throw FileError(file, "data file: no file named");
        }
        for (const std::string& n : names) {
            const fs::path p(n);
            pieces.push_back({p.is_absolute() ? p : folder / p, byteSkip, lineSkip});
        }
    } else {
        if (!h.dataOffset) throw FileError(file, "no data: the header has no \"data file\" field and no blank line before attached data");
        if (byteSkip < 0) throw FileError(file, "byte skip -1 is only allowed with detached data");
        // Attached data: line and byte skip count from the end of the header.
        pieces.push_back({file, static_cast<std::int64_t>(*h.dataOffset) + byteSkip, 0});
        if (lineSkip > 0) throw FileError(file, "line skip with attached data is not supported");
    }

    auto volume = allocateVolume(file, dims, volumeTypeFor(*type));
    setGeometry(file, *volume, spacing, origin, direction);
    volume->setName(file.stem().string());
    if (const std::string* units = field(h, "sample units")) {
        std::string u = *units;
        if (u.size() >= 2 && u.front() == '"' && u.back() == '"') u = u.substr(1, u.size() - 2);
        volume->setUnit(u);
    }
    readDataPieces(file, pieces, encoding, *type, order, volume->mutableBytes(), count, options.progress, 0.0, 1.0);
    return volume;
}

class NrrdImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "nrrd"; }
    std::string_view displayName() const noexcept override { return "NRRD"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    bool sniff(std::string_view head) const noexcept override { return head.starts_with("NRRD000"); }
    std::string_view signatureDescription() const noexcept override { return "does not start with \"NRRD000\""; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        detail::requireSingleVolume(file, displayName(), options);
        return readNrrd(file, {.progress = options.progress});
    }

private:
    static constexpr std::array<std::string_view, 2> kExtensions{".nrrd", ".nhdr"};
};

}  // namespace

std::shared_ptr<Volume> readNrrd(const fs::path& file, const NrrdReadOptions& options) {
    return io::namingLimits(file, [&] { return read(file, options); });
}

const VolumeImporter& detail::nrrdImporter() {
    static const NrrdImporter importer;
    return importer;
}

}  // namespace bauvox::importers
